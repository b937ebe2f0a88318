#include "facies/rig/muscles/sheet.h"

#include "facies/core/error.h"
#include "facies/rig/muscle_models.h"
#include "zone.h"

namespace facies {

float WatersSheetFactor(const SheetMuscleGeometry& muscle, const Vec3f& p) {
  return internal::CosSquaredFalloff(
      internal::AxialRadius(p - muscle.centre, muscle.direction, muscle.b, muscle.a));
}

Vec3f WatersSheetDisplacement(const SheetMuscleGeometry& muscle, const Vec3f& p, float contraction,
                              float max_pull) {
  return contraction * WatersSheetFactor(muscle, p) * max_pull * muscle.direction;
}

PlacedMuscle Place(const SheetMuscleSpec& spec, const MuscleFrame& frame,
                   const std::string& where) {
  SheetMuscle placed;
  SheetMuscleGeometry& sheet = placed.geometry;
  sheet.centre = frame.Resolve(spec.skin, where + ": skin");
  const Vec3f toward = frame.Resolve(spec.bone, where + ": bone") - sheet.centre;
  if (toward.norm() < 1e-6f * frame.face_scale)
    throw Error(where + ": skin: the muscle has no direction");
  sheet.direction = toward.normalized();
  sheet.a = spec.semi_a * frame.face_scale;
  sheet.b = spec.semi_b * frame.face_scale;
  placed.pull = spec.max_pull * frame.face_scale;
  placed.slide = spec.slide;
  placed.bulge = spec.bulge * frame.face_scale;
  return {placed};
}

SheetMuscleSpec Mirror(const SheetMuscleSpec& spec) {
  SheetMuscleSpec out = spec;
  out.bone = MirrorPoint(spec.bone);
  out.skin = MirrorPoint(spec.skin);
  return out;
}

MuscleFitLayout FitLayout(const SheetMuscleSpec& m, float travel) {
  MuscleFitLayout layout(
      {m.bone.offset.x(), m.bone.offset.y(), m.bone.offset.z(), m.skin.offset.x(),
       m.skin.offset.y(), m.skin.offset.z(), m.semi_a, m.semi_b, m.max_pull, m.slide, m.bulge},
      6);
  const std::vector<double>& x = layout.values;
  for (int i = 0; i < 3; ++i) layout.Around(i, travel);  // the direction
  for (int i = 3; i < 6; ++i) layout.Around(i, travel);  // the zone's centre
  layout.Range(6, 0.6 * x[6], 1.6 * x[6]);
  layout.Range(7, 0.6 * x[7], 1.6 * x[7]);
  layout.Range(8, 0.0, 0.3);
  layout.Range(9, 0.0, 1.0);
  layout.Range(10, -0.03, 0.08);
  return layout;
}

SheetMuscleSpec FromFitValues(const SheetMuscleSpec& seed, const double* x) {
  SheetMuscleSpec m = seed;
  auto f = [&](int i) { return static_cast<float>(x[i]); };
  m.bone.offset = Vec3f(f(0), f(1), f(2));
  m.skin.offset = Vec3f(f(3), f(4), f(5));
  m.semi_a = f(6);
  m.semi_b = f(7);
  m.max_pull = f(8);
  m.slide = f(9);
  m.bulge = f(10);
  return m;
}

Vec3f Displacement(const SheetMuscle& muscle, const Vec3f& p, const Vec3f& n, float k) {
  const float factor = WatersSheetFactor(muscle.geometry, p);
  if (factor == 0.0f) return Vec3f::Zero();
  return SlideAndBulge(k * factor * muscle.pull * muscle.geometry.direction, n, factor, k,
                       muscle.slide, muscle.bulge);
}

MuscleSegments Outline(const SheetMuscle& muscle) {
  const SheetMuscleGeometry& g = muscle.geometry;
  MuscleSegments segments;
  internal::AddRing(g.centre, internal::AcrossInFace(g.direction), g.direction, g.a, g.b,
                    &segments);
  segments.emplace_back(g.centre, g.centre + muscle.pull * g.direction);
  return segments;
}

}  // namespace facies
