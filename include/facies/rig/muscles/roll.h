// The roll muscle kind: a lip-rolling muscle (the orbicularis oris pars marginalis, which curls
// the red of the lip in or out about its own root, as in mouthRollUpper and the lips' press;
// Parke and Waters 2008 describe the fibres).
#pragma once

#include <string>

#include "facies/rig/muscles/muscle_kind.h"

namespace facies {

struct PlacedMuscle;

// The skin within an ellipsoidal zone around an axis through `centre` along unit `axis`
// (semi-axis a along it, b around it) turns about that axis by K * f * angle,
// f = cos^2(e * pi/2) of the ellipsoidal radius e, 0 outside. A positive angle turns by the
// right-hand rule about the axis.
struct RollMuscleGeometry {
  Vec3f centre = Vec3f::Zero();
  Vec3f axis = Vec3f::UnitX();  // unit
  float a = 1.0f;               // along the axis
  float b = 1.0f;               // around it
};

float RollFactor(const RollMuscleGeometry& muscle, const Vec3f& p);
// `angle` in radians at full contraction.
Vec3f RollDisplacement(const RollMuscleGeometry& muscle, const Vec3f& p, float contraction,
                       float angle);

// A roll muscle in a rig file (docs/formats.md): `centre` on the roll axis (the lip's root),
// `axis_u` its direction, semi_a along it and semi_b around it (face-scale units).
struct RollMuscleSpec {
  static constexpr const char* kType = "roll";
  RigPoint centre;
  Vec3f axis_u = Vec3f::UnitX();
  float semi_a = 0.3f, semi_b = 0.2f;
  float roll_deg = 0.0f;  // the turn at full contraction, degrees
  bool operator==(const RollMuscleSpec&) const = default;
};

// A roll muscle placed on a head (mesh units).
struct RollMuscle {
  RollMuscleGeometry geometry;
  float angle = 0.0f;  // the turn at full contraction, radians
};

// Throws facies::Error naming `where` for an unknown landmark.
PlacedMuscle Place(const RollMuscleSpec& spec, const MuscleFrame& frame, const std::string& where);
// Centre mirrored, the axis flipped as a sphincter's axis_u is.
RollMuscleSpec Mirror(const RollMuscleSpec& spec);
// Centre offset (3), semi_a, semi_b, roll_deg.
MuscleFitLayout FitLayout(const RollMuscleSpec& seed, float travel);
RollMuscleSpec FromFitValues(const RollMuscleSpec& seed, const double* x);

Vec3f Displacement(const RollMuscle& muscle, const Vec3f& p, const Vec3f& n, float k);
// The zone around the roll axis, seen from the front, and the axis.
MuscleSegments Outline(const RollMuscle& muscle);

}  // namespace facies
