// Helpers the muscle kinds share (private to the rig): the cos^2 zones and outline drawing.
#pragma once

#include <cmath>

#include "facies/rig/muscles/muscle_kind.h"

namespace facies::internal {

inline constexpr float kHalfPi = static_cast<float>(M_PI / 2);
inline constexpr float kDegrees = static_cast<float>(M_PI / 180.0);

// cos^2(e * pi/2) inside an ellipse or ellipsoid of radius e < 1, else 0: 1 at the centre, 0 at
// the rim with zero slope (the sphincter, sheet and roll zones).
inline float CosSquaredFalloff(float e) {
  if (e >= 1.0f) return 0.0f;
  const float c = std::cos(e * kHalfPi);
  return c * c;
}

// The ellipsoidal radius of `offset` about a unit axis: semi-axis `along` on it, `around` off it.
inline float AxialRadius(const Vec3f& offset, const Vec3f& axis, float along, float around) {
  const float a = offset.dot(axis);
  const float r = (offset - a * axis).norm();
  return std::sqrt(a * a / (along * along) + r * r / (around * around));
}

// An ellipse of semi-axes a (along u) and b (along v) around `centre`, as 24 segments.
inline void AddRing(const Vec3f& centre, const Vec3f& u, const Vec3f& v, float a, float b,
                    MuscleSegments* segments) {
  constexpr int kSteps = 24;
  for (int i = 0; i < kSteps; ++i) {
    const float t0 = 2.0f * static_cast<float>(M_PI) * i / kSteps,
                t1 = 2.0f * static_cast<float>(M_PI) * (i + 1) / kSteps;
    segments->emplace_back(centre + a * std::cos(t0) * u + b * std::sin(t0) * v,
                           centre + a * std::cos(t1) * u + b * std::sin(t1) * v);
  }
}

// A unit vector across `d` in the face's plane (the head looks along +z).
inline Vec3f AcrossInFace(const Vec3f& d) {
  const Vec3f c = d.cross(Vec3f::UnitZ());
  return c.squaredNorm() > 1e-6f ? Vec3f(c.normalized()) : d.unitOrthogonal();
}

}  // namespace facies::internal
