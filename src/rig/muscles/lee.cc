#include "facies/rig/muscles/lee.h"

#include <cmath>

namespace facies {

Vec3f LeeDisplacement(const Vec3f& fixed_end, const Vec3f& attachment, const Vec3f& x, float spring,
                      float max_length, float membership, float contraction) {
  const float length = (attachment - fixed_end).norm();
  if (length == 0.0f || membership == 0.0f) return Vec3f::Zero();
  const float f = std::pow((fixed_end - x).norm() / length, spring);
  const Vec3f m = (fixed_end - attachment) / length;
  return contraction * f * max_length * membership * m;
}

Vec3f Displacement(const LeeMuscle& muscle, const Vec3f& p, const Vec3f& n, float k) {
  const float factor = WatersLinearFactor(muscle.geometry, p);
  if (factor == 0.0f) return Vec3f::Zero();
  const Vec3f pull = LeeDisplacement(muscle.geometry.bone, muscle.geometry.skin, p, muscle.spring,
                                     muscle.pull, 1.0f, k);
  return SlideAndBulge(pull, n, factor, k, muscle.slide, muscle.bulge);
}

MuscleSegments Outline(const LeeMuscle& muscle) { return LinearZoneOutline(muscle.geometry); }

}  // namespace facies
