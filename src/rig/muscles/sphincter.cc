#include "facies/rig/muscles/sphincter.h"

#include <cmath>

#include "facies/rig/muscle_models.h"
#include "zone.h"

namespace facies {

float WatersSphincterFactor(const SphincterGeometry& muscle, const Vec3f& p) {
  const Vec3f offset = p - muscle.centre;
  const float x = offset.dot(muscle.axis_u) / muscle.a;
  const float y = offset.dot(muscle.axis_v) / muscle.b;
  return internal::CosSquaredFalloff(std::sqrt(x * x + y * y));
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

PlacedMuscle Place(const SphincterMuscleSpec& spec, const MuscleFrame& frame,
                   const std::string& where) {
  SphincterMuscle placed;
  SphincterGeometry& sphincter = placed.geometry;
  sphincter.centre = frame.Resolve(spec.centre, where + ": centre");
  sphincter.axis_u = spec.axis_u.normalized();
  sphincter.axis_v =
      (spec.axis_v - spec.axis_v.dot(sphincter.axis_u) * sphincter.axis_u).normalized();
  sphincter.a = spec.semi_a * frame.face_scale;
  sphincter.b = spec.semi_b * frame.face_scale;
  placed.squeeze = spec.squeeze;
  placed.protrusion = spec.protrusion * frame.face_scale;
  return {placed};
}

SphincterMuscleSpec Mirror(const SphincterMuscleSpec& spec) {
  SphincterMuscleSpec out = spec;
  out.centre = MirrorPoint(spec.centre);
  // A mirror flips handedness: flipping u keeps u x v pointing the same way out of the face.
  out.axis_u = Vec3f(spec.axis_u.x(), -spec.axis_u.y(), -spec.axis_u.z());
  out.axis_v = Vec3f(-spec.axis_v.x(), spec.axis_v.y(), spec.axis_v.z());
  return out;
}

MuscleFitLayout FitLayout(const SphincterMuscleSpec& m, float travel) {
  MuscleFitLayout layout({m.centre.offset.x(), m.centre.offset.y(), m.centre.offset.z(), m.semi_a,
                          m.semi_b, m.squeeze, m.protrusion},
                         3);
  const std::vector<double>& x = layout.values;
  for (int i = 0; i < 3; ++i) layout.Around(i, travel);
  layout.Range(3, 0.6 * x[3], 2.5 * x[3]);
  layout.Range(4, 0.6 * x[4], 2.5 * x[4]);
  layout.Range(5, -0.3, 0.8);
  layout.Range(6, -0.15, 0.25);
  return layout;
}

SphincterMuscleSpec FromFitValues(const SphincterMuscleSpec& seed, const double* x) {
  SphincterMuscleSpec m = seed;
  auto f = [&](int i) { return static_cast<float>(x[i]); };
  m.centre.offset = Vec3f(f(0), f(1), f(2));
  m.semi_a = f(3);
  m.semi_b = f(4);
  m.squeeze = f(5);
  m.protrusion = f(6);
  return m;
}

Vec3f Displacement(const SphincterMuscle& muscle, const Vec3f& p, const Vec3f&, float k) {
  return WatersSphincterDisplacement(muscle.geometry, p, k, muscle.squeeze, muscle.protrusion);
}

MuscleSegments Outline(const SphincterMuscle& muscle) {
  const SphincterGeometry& g = muscle.geometry;
  MuscleSegments segments;
  internal::AddRing(g.centre, g.axis_u, g.axis_v, g.a, g.b, &segments);
  segments.emplace_back(g.centre - g.a * g.axis_u, g.centre + g.a * g.axis_u);
  segments.emplace_back(g.centre - g.b * g.axis_v, g.centre + g.b * g.axis_v);
  return segments;
}

}  // namespace facies
