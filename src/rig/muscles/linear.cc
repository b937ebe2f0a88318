#include "facies/rig/muscles/linear.h"

#include <algorithm>
#include <cmath>

#include "facies/core/error.h"
#include "facies/rig/muscle_models.h"
#include "zone.h"

namespace facies {

using internal::kDegrees;
using internal::kHalfPi;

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

LinearMuscleGeometry PlaceLinearZone(const LinearMuscleSpec& spec, const MuscleFrame& frame,
                                     const std::string& where) {
  LinearMuscleGeometry linear;
  linear.bone = frame.Resolve(spec.bone, where + ": bone");
  linear.skin = frame.Resolve(spec.skin, where + ": skin");
  const float length = (linear.skin - linear.bone).norm();
  if (length < 1e-6f * frame.face_scale) throw Error(where + ": skin: the muscle has zero length");
  linear.omega = spec.zone_angle_deg * kDegrees;
  linear.rs = spec.rs * length;
  linear.rf = spec.rf * length;
  linear.angular_power = spec.angular_power;
  linear.radial_power = spec.radial_power;
  return linear;
}

PlacedMuscle Place(const LinearMuscleSpec& spec, const MuscleFrame& frame,
                   const std::string& where) {
  const LinearMuscleGeometry zone = PlaceLinearZone(spec, frame, where);
  const float pull = spec.max_pull * frame.face_scale;
  const float bulge = spec.bulge * frame.face_scale;
  if (frame.linear_model == LinearModel::kLee)
    return {LeeMuscle{zone, pull, spec.lee_spring, spec.slide, bulge}};
  return {LinearMuscle{zone, pull, spec.slide, bulge}};
}

LinearMuscleSpec Mirror(const LinearMuscleSpec& spec) {
  LinearMuscleSpec out = spec;
  out.bone = MirrorPoint(spec.bone);
  out.skin = MirrorPoint(spec.skin);
  return out;
}

MuscleFitLayout FitLayout(const LinearMuscleSpec& m, float travel) {
  MuscleFitLayout layout(
      {m.bone.offset.x(), m.bone.offset.y(), m.bone.offset.z(), m.skin.offset.x(),
       m.skin.offset.y(), m.skin.offset.z(), m.zone_angle_deg, m.rs, m.rf - m.rs, m.max_pull,
       m.slide, m.bulge, m.angular_power, m.radial_power},
      6);
  for (int i = 0; i < 3; ++i) layout.Around(i, travel);
  for (int i = 3; i < 6; ++i) layout.Around(i, 0.6 * travel);
  layout.Range(6, 10.0, 60.0);    // zone half-angle, degrees
  layout.Range(7, 0.6, 1.3);      // rs, in muscle lengths
  layout.Range(8, 0.08, 1.0);     // rf - rs
  layout.Range(9, 0.0, 0.3);      // max_pull, face-scale units (about 2.7 cm)
  layout.Range(10, 0.0, 1.0);     // slide
  layout.Range(11, -0.03, 0.08);  // bulge, face-scale units
  layout.Range(12, 1.2, 4.0);     // C1 fall-offs
  layout.Range(13, 1.2, 4.0);
  return layout;
}

LinearMuscleSpec FromFitValues(const LinearMuscleSpec& seed, const double* x) {
  LinearMuscleSpec m = seed;
  auto f = [&](int i) { return static_cast<float>(x[i]); };
  m.bone.offset = Vec3f(f(0), f(1), f(2));
  m.skin.offset = Vec3f(f(3), f(4), f(5));
  m.zone_angle_deg = f(6);
  m.rs = f(7);
  m.rf = f(7) + f(8);
  m.max_pull = f(9);
  m.slide = f(10);
  m.bulge = f(11);
  m.angular_power = f(12);
  m.radial_power = f(13);
  return m;
}

Vec3f Displacement(const LinearMuscle& muscle, const Vec3f& p, const Vec3f& n, float k) {
  const float factor = WatersLinearFactor(muscle.geometry, p);
  if (factor == 0.0f) return Vec3f::Zero();
  const Vec3f pull = WatersLinearPull(muscle.geometry, p, factor, k, muscle.pull);
  return SlideAndBulge(pull, n, factor, k, muscle.slide, muscle.bulge);
}

MuscleSegments LinearZoneOutline(const LinearMuscleGeometry& g) {
  MuscleSegments segments;
  segments.emplace_back(g.bone, g.skin);
  const Vec3f axis = (g.skin - g.bone).normalized();
  const Vec3f u = axis.unitOrthogonal(), v = axis.cross(u);
  const float radius = g.rs * std::sin(g.omega);
  internal::AddRing(g.bone + g.rs * std::cos(g.omega) * axis, u, v, radius, radius, &segments);
  return segments;
}

MuscleSegments Outline(const LinearMuscle& muscle) { return LinearZoneOutline(muscle.geometry); }

}  // namespace facies
