#include "facies/rig/muscles/roll.h"

#include <Eigen/Geometry>
#include <algorithm>

#include "facies/rig/muscle_models.h"
#include "zone.h"

namespace facies {

float RollFactor(const RollMuscleGeometry& muscle, const Vec3f& p) {
  return internal::CosSquaredFalloff(
      internal::AxialRadius(p - muscle.centre, muscle.axis, muscle.a, muscle.b));
}

Vec3f RollDisplacement(const RollMuscleGeometry& muscle, const Vec3f& p, float contraction,
                       float angle) {
  const float f = RollFactor(muscle, p);
  if (f == 0.0f) return Vec3f::Zero();
  const Eigen::AngleAxisf turn(contraction * f * angle, muscle.axis);
  return muscle.centre + turn * (p - muscle.centre) - p;
}

PlacedMuscle Place(const RollMuscleSpec& spec, const MuscleFrame& frame, const std::string& where) {
  RollMuscle placed;
  RollMuscleGeometry& roll = placed.geometry;
  roll.centre = frame.Resolve(spec.centre, where + ": centre");
  roll.axis = spec.axis_u.normalized();
  roll.a = spec.semi_a * frame.face_scale;
  roll.b = spec.semi_b * frame.face_scale;
  placed.angle = spec.roll_deg * internal::kDegrees;
  return {placed};
}

RollMuscleSpec Mirror(const RollMuscleSpec& spec) {
  RollMuscleSpec out = spec;
  out.centre = MirrorPoint(spec.centre);
  out.axis_u = Vec3f(spec.axis_u.x(), -spec.axis_u.y(), -spec.axis_u.z());
  return out;
}

MuscleFitLayout FitLayout(const RollMuscleSpec& m, float travel) {
  MuscleFitLayout layout({m.centre.offset.x(), m.centre.offset.y(), m.centre.offset.z(), m.semi_a,
                          m.semi_b, m.roll_deg},
                         3);
  const std::vector<double>& x = layout.values;
  for (int i = 0; i < 3; ++i) layout.Around(i, travel);
  layout.Range(3, 0.6 * x[3], 1.6 * x[3]);
  layout.Range(4, 0.6 * x[4], 1.6 * x[4]);
  layout.Range(5, std::min(0.0, 2.0 * x[5]),
               std::max(0.0, 2.0 * x[5]));  // the seed's way, up to twice
  return layout;
}

RollMuscleSpec FromFitValues(const RollMuscleSpec& seed, const double* x) {
  RollMuscleSpec m = seed;
  auto f = [&](int i) { return static_cast<float>(x[i]); };
  m.centre.offset = Vec3f(f(0), f(1), f(2));
  m.semi_a = f(3);
  m.semi_b = f(4);
  m.roll_deg = f(5);
  return m;
}

Vec3f Displacement(const RollMuscle& muscle, const Vec3f& p, const Vec3f&, float k) {
  return RollDisplacement(muscle.geometry, p, k, muscle.angle);
}

MuscleSegments Outline(const RollMuscle& muscle) {
  const RollMuscleGeometry& g = muscle.geometry;
  MuscleSegments segments;
  internal::AddRing(g.centre, g.axis, internal::AcrossInFace(g.axis), g.a, g.b, &segments);
  segments.emplace_back(g.centre - g.a * g.axis, g.centre + g.a * g.axis);
  return segments;
}

}  // namespace facies
