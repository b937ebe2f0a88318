// The sphincter muscle kind (Waters 1987; Parke and Waters, "Computer Facial Animation", 2nd
// ed., 2008): an elliptic zone that squeezes toward its centre and protrudes, as the
// orbicularis oris does in a pucker.
#pragma once

#include <string>

#include "facies/rig/muscles/muscle_kind.h"

namespace facies {

struct PlacedMuscle;

// An elliptic zone with centre c, in-plane unit axes u and v and semi-axes a (along u) and b
// (along v). For a point whose in-plane offset from c is (x, y), the elliptic radius is
// e = sqrt(x^2 / a^2 + y^2 / b^2); inside the ellipse (e < 1) the fall-off is
// f = cos^2(e * pi/2), outside 0. (Parke and Waters use f = 1 - e; its slope at the rim shows
// as a crease, cos^2 falls to the rim with zero slope.)
struct SphincterGeometry {
  Vec3f centre = Vec3f::Zero();
  Vec3f axis_u = Vec3f::UnitX();  // unit, direction of semi-axis a
  Vec3f axis_v = Vec3f::UnitY();  // unit, orthogonal to axis_u, direction of semi-axis b
  float a = 1.0f;
  float b = 1.0f;
};

float WatersSphincterFactor(const SphincterGeometry& muscle, const Vec3f& p);

// The displacement of p: K * f * (squeeze * (c - p) in the plane + protrusion * n), with n =
// u x v (the outward normal of the zone). squeeze in [0, 1] is the fraction of the way to the
// centre a point at f = 1 travels at full contraction; protrusion (mesh units) pushes the
// zone out along n, as the lips do in a pucker.
Vec3f WatersSphincterDisplacement(const SphincterGeometry& muscle, const Vec3f& p,
                                  float contraction, float squeeze, float protrusion);

// A sphincter in a rig file (docs/formats.md), lengths in face-scale units.
struct SphincterMuscleSpec {
  static constexpr const char* kType = "sphincter";
  RigPoint centre;
  Vec3f axis_u = Vec3f::UnitX();       // direction of semi-axis a (head frame, need not be unit)
  Vec3f axis_v = Vec3f::UnitY();       // direction of semi-axis b (made orthogonal to axis_u)
  float semi_a = 0.3f, semi_b = 0.2f;  // face-scale units
  float squeeze = 0.3f;     // fraction of the way to the centre at f = 1; negative pushes out
  float protrusion = 0.0f;  // face-scale units along axis_u x axis_v
  bool operator==(const SphincterMuscleSpec&) const = default;
};

// A sphincter placed on a head (mesh units).
struct SphincterMuscle {
  SphincterGeometry geometry;
  float squeeze = 0.0f, protrusion = 0.0f;
};

// Throws facies::Error naming `where` for an unknown landmark.
PlacedMuscle Place(const SphincterMuscleSpec& spec, const MuscleFrame& frame,
                   const std::string& where);
// Centre mirrored, axes flipped so that u x v still points out of the face.
SphincterMuscleSpec Mirror(const SphincterMuscleSpec& spec);
// Centre offset (3), semi_a, semi_b, squeeze, protrusion.
MuscleFitLayout FitLayout(const SphincterMuscleSpec& seed, float travel);
SphincterMuscleSpec FromFitValues(const SphincterMuscleSpec& seed, const double* x);

Vec3f Displacement(const SphincterMuscle& muscle, const Vec3f& p, const Vec3f& n, float k);
// The ellipse and its two semi-axes.
MuscleSegments Outline(const SphincterMuscle& muscle);

}  // namespace facies
