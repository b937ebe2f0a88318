#include "facies/rig/muscle_models.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace facies {
namespace {
constexpr float kHalfPi = static_cast<float>(M_PI / 2);

// cos^2(e * pi/2) inside an ellipse or ellipsoid of radius e < 1, else 0: 1 at the centre, 0 at
// the rim with zero slope (the sphincter, sheet and roll zones).
float CosSquaredFalloff(float e) {
  if (e >= 1.0f) return 0.0f;
  const float c = std::cos(e * kHalfPi);
  return c * c;
}

// The ellipsoidal radius of `offset` about a unit axis: semi-axis `along` on it, `around` off it.
float AxialRadius(const Vec3f& offset, const Vec3f& axis, float along, float around) {
  const float a = offset.dot(axis);
  const float r = (offset - a * axis).norm();
  return std::sqrt(a * a / (along * along) + r * r / (around * around));
}
}  // namespace

float WatersLinearFactor(const LinearMuscleGeometry& muscle, const Vec3f& p) {
  const Vec3f axis = muscle.skin - muscle.bone;
  const Vec3f offset = p - muscle.bone;
  const float distance = offset.norm();
  if (distance > muscle.rf || distance == 0.0f) return 0.0f;
  const float cos_mu = std::clamp(axis.dot(offset) / (axis.norm() * distance), -1.0f, 1.0f);
  const float mu = std::acos(cos_mu);
  if (mu > muscle.omega) return 0.0f;
  const float angular = std::cos(mu / muscle.omega * kHalfPi);
  const float radial = distance < muscle.rs
                           ? std::cos((1.0f - distance / muscle.rs) * kHalfPi)
                           : std::cos((distance - muscle.rs) / (muscle.rf - muscle.rs) * kHalfPi);
  if (angular <= 0.0f || radial <= 0.0f) return 0.0f;
  const float a = muscle.angular_power == 1.0f ? angular : std::pow(angular, muscle.angular_power);
  const float r = muscle.radial_power == 1.0f ? radial : std::pow(radial, muscle.radial_power);
  return a * r;
}

Vec3f SlideAndBulge(const Vec3f& pull, const Vec3f& normal, float factor, float contraction,
                    float slide, float bulge) {
  return pull - slide * pull.dot(normal) * normal + contraction * factor * bulge * normal;
}

Vec3f WatersLinearDisplacement(const LinearMuscleGeometry& muscle, const Vec3f& p,
                               float contraction, float max_pull) {
  return WatersLinearPull(muscle, p, WatersLinearFactor(muscle, p), contraction, max_pull);
}

Vec3f WatersLinearPull(const LinearMuscleGeometry& muscle, const Vec3f& p, float factor,
                       float contraction, float max_pull) {
  if (factor == 0.0f) return Vec3f::Zero();
  return contraction * factor * max_pull * (muscle.bone - p).normalized();
}

float WatersSphincterFactor(const SphincterGeometry& muscle, const Vec3f& p) {
  const Vec3f offset = p - muscle.centre;
  const float x = offset.dot(muscle.axis_u) / muscle.a;
  const float y = offset.dot(muscle.axis_v) / muscle.b;
  return CosSquaredFalloff(std::sqrt(x * x + y * y));
}

Vec3f WatersSphincterDisplacement(const SphincterGeometry& muscle, const Vec3f& p,
                                  float contraction, float squeeze, float protrusion) {
  const float f = WatersSphincterFactor(muscle, p);
  if (f == 0.0f) return Vec3f::Zero();
  const Vec3f offset = p - muscle.centre;
  const Vec3f in_plane =
      offset.dot(muscle.axis_u) * muscle.axis_u + offset.dot(muscle.axis_v) * muscle.axis_v;
  const Vec3f normal = muscle.axis_u.cross(muscle.axis_v);
  return contraction * f * (-squeeze * in_plane + protrusion * normal);
}

float WatersSheetFactor(const SheetMuscleGeometry& muscle, const Vec3f& p) {
  return CosSquaredFalloff(AxialRadius(p - muscle.centre, muscle.direction, muscle.b, muscle.a));
}

Vec3f WatersSheetDisplacement(const SheetMuscleGeometry& muscle, const Vec3f& p, float contraction,
                              float max_pull) {
  return contraction * WatersSheetFactor(muscle, p) * max_pull * muscle.direction;
}

float RollFactor(const RollMuscleGeometry& muscle, const Vec3f& p) {
  return CosSquaredFalloff(AxialRadius(p - muscle.centre, muscle.axis, muscle.a, muscle.b));
}

Vec3f RollDisplacement(const RollMuscleGeometry& muscle, const Vec3f& p, float contraction,
                       float angle) {
  const float f = RollFactor(muscle, p);
  if (f == 0.0f) return Vec3f::Zero();
  const Eigen::AngleAxisf turn(contraction * f * angle, muscle.axis);
  return muscle.centre + turn * (p - muscle.centre) - p;
}

Vec3f LeeDisplacement(const Vec3f& fixed_end, const Vec3f& attachment, const Vec3f& x, float spring,
                      float max_length, float membership, float contraction) {
  const float length = (attachment - fixed_end).norm();
  if (length == 0.0f || membership == 0.0f) return Vec3f::Zero();
  const float f = std::pow((fixed_end - x).norm() / length, spring);
  const Vec3f m = (fixed_end - attachment) / length;
  return contraction * f * max_length * membership * m;
}

}  // namespace facies
