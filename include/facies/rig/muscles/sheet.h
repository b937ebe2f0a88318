// The sheet muscle kind (Waters 1987: a sheet of parallel fibres, as the frontalis or the
// platysma, pulls its skin one way): a whole region moves the same way, where a linear muscle
// would converge on its bone.
#pragma once

#include <string>

#include "facies/rig/muscles/muscle_kind.h"

namespace facies {

struct PlacedMuscle;

// The skin within an ellipsoid around the insertion centre c (semi-axes a across the fibres,
// b along them, a in depth) moves along the fibres' unit direction m (toward the bony end) by
// K * f * max_pull, f = cos^2(e * pi/2) of the ellipsoidal radius e (0 outside): C1 at the
// zone's edge.
struct SheetMuscleGeometry {
  Vec3f centre = Vec3f::Zero();
  Vec3f direction = Vec3f::UnitY();  // unit, toward the bony end
  float a = 1.0f;                    // across the fibres and in depth
  float b = 1.0f;                    // along the fibres
};

float WatersSheetFactor(const SheetMuscleGeometry& muscle, const Vec3f& p);
Vec3f WatersSheetDisplacement(const SheetMuscleGeometry& muscle, const Vec3f& p, float contraction,
                              float max_pull);

// A sheet in a rig file (docs/formats.md): `skin` is the zone's centre, `bone` gives the
// fibres' direction (from skin toward bone); lengths in face-scale units.
struct SheetMuscleSpec {
  static constexpr const char* kType = "sheet";
  RigPoint bone, skin;
  float semi_a = 0.3f, semi_b = 0.2f;  // across the fibres and in depth, along them
  float max_pull = 0.05f;              // displacement at full contraction where f = 1
  float slide = 0.0f, bulge = 0.0f;    // as a linear muscle's (SlideAndBulge)
  bool operator==(const SheetMuscleSpec&) const = default;
};

// A sheet placed on a head (mesh units).
struct SheetMuscle {
  SheetMuscleGeometry geometry;
  float pull = 0.0f;
  float slide = 0.0f, bulge = 0.0f;
};

// Throws facies::Error naming `where` for an unknown landmark or a sheet with no direction.
PlacedMuscle Place(const SheetMuscleSpec& spec, const MuscleFrame& frame, const std::string& where);
SheetMuscleSpec Mirror(const SheetMuscleSpec& spec);
// Bone offset (3), skin offset (3), semi_a, semi_b, max_pull, slide, bulge.
MuscleFitLayout FitLayout(const SheetMuscleSpec& seed, float travel);
SheetMuscleSpec FromFitValues(const SheetMuscleSpec& seed, const double* x);

Vec3f Displacement(const SheetMuscle& muscle, const Vec3f& p, const Vec3f& n, float k);
// The zone's outline in the face's plane and the pull from its centre.
MuscleSegments Outline(const SheetMuscle& muscle);

}  // namespace facies
