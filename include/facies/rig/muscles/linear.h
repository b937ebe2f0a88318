// The linear muscle kind: Waters' linear muscle (K. Waters, "A Muscle Model for Animating
// Three-Dimensional Facial Expression", SIGGRAPH 1987) with C1 fall-offs, skin that slides and
// bulges, and its rig-file spec. With the rig's linear_model "lee" it is placed as a LeeMuscle
// (muscles/lee.h) on the same zone.
#pragma once

#include <string>

#include "facies/rig/muscles/muscle_kind.h"

namespace facies {

struct PlacedMuscle;

// The bony attachment `bone` is fixed and is the origin of all measures; the zone of influence
// is the cone of half-angle `omega` (radians, in (0, pi/2]) around the axis from `bone` to
// `skin`, cut off at distance `rf` from `bone`.
struct LinearMuscleGeometry {
  Vec3f bone = Vec3f::Zero();
  Vec3f skin = Vec3f::UnitX();
  float omega = 0.5f;  // zone half-angle, radians
  float rs = 1.0f;     // fall-off start radius (mesh units)
  float rf = 2.0f;     // fall-off finish radius (mesh units), rf > rs
  // Exponents of the angular and radial fall-offs: 1 is Waters' 1987 formula, whose cosines
  // reach 0 at the cone edge and at rf with a non-zero slope (a crease in the shading); any
  // power above 1 makes the factor C1 there, 2 is the rig files' default.
  float angular_power = 1.0f;
  float radial_power = 1.0f;
};

// A^pa * R^pr for a point p at distance D from the bony end and angle mu from the axis:
//   A = cos(mu / omega * pi/2),
//   R = cos((1 - D / rs) * pi/2)           for D < rs,
//   R = cos((D - rs) / (rf - rs) * pi/2)   for rs <= D <= rf,
// and 0 outside the cone (mu > omega) or beyond rf; pa and pr are the geometry's powers (1 and
// 1: Waters 1987).
float WatersLinearFactor(const LinearMuscleGeometry& muscle, const Vec3f& p);

// The displacement of p: toward the bony end by K * A * R * max_pull, where K in [0, 1] is the
// contraction and max_pull (mesh units) the displacement at full contraction where A = R = 1
// (with max_pull = 1 this is Waters' K * A * R).
Vec3f WatersLinearDisplacement(const LinearMuscleGeometry& muscle, const Vec3f& p,
                               float contraction, float max_pull);
// The same with p's factor already known (WatersLinearFactor), as the rig has it for the skin's
// bulge too.
Vec3f WatersLinearPull(const LinearMuscleGeometry& muscle, const Vec3f& p, float factor,
                       float contraction, float max_pull);

// Skin that slides and bulges (facies' extension of the linear muscle, after the bulging
// muscles of K. Kähler, J. Haber, H.-P. Seidel, "Geometry-based Muscle Modeling for Facial
// Animation", Graphics Interface 2001): a pull toward a bony point deeper in the head would
// sink the skin into the face, while real skin slides over the fat and the contracting belly
// thickens and pushes it out (the cheeks in a smile). From a muscle's pull `pull` at a skin
// point with unit normal n and fall-off factor f: the fraction `slide` in [0, 1] of the pull's
// normal part is removed, and `bulge` * f (mesh units at full contraction, negative sinks) is
// added along n, both scaled by the contraction k.
Vec3f SlideAndBulge(const Vec3f& pull, const Vec3f& normal, float factor, float contraction,
                    float slide, float bulge);

// A linear muscle in a rig file (docs/formats.md), lengths in face-scale units.
struct LinearMuscleSpec {
  static constexpr const char* kType = "linear";
  RigPoint bone, skin;
  float zone_angle_deg = 30.0f;  // Omega, in (0, 90]
  float rs = 1.0f;               // fall-off start, in muscle lengths (|skin - bone|) from bone
  float rf = 1.4f;               // fall-off finish, in muscle lengths, > rs
  float max_pull = 0.05f;        // displacement at full contraction
  float lee_spring = 1.0f;       // k of Lee's f(x, k) (linear_model "lee")
  // Fall-off exponents: 1 and 1 is Waters' 1987 formula, the default 2 and 2 is C1 at the cone
  // edge and at rf. In [1, 8].
  float angular_power = 2.0f, radial_power = 2.0f;
  float slide = 0.0f;  // fraction of the pull's normal part the skin slides off, in [0, 1]
  float bulge = 0.0f;  // motion along the skin normal at full contraction
  bool operator==(const LinearMuscleSpec&) const = default;
};

// A Waters linear muscle placed on a head (mesh units).
struct LinearMuscle {
  LinearMuscleGeometry geometry;
  float pull = 0.0f;  // displacement at full contraction where the factor is 1
  float slide = 0.0f, bulge = 0.0f;
};

// The zone of a linear spec on a head (shared with the Lee muscle). Throws facies::Error naming
// `where` for an unknown landmark or a zero-length muscle.
LinearMuscleGeometry PlaceLinearZone(const LinearMuscleSpec& spec, const MuscleFrame& frame,
                                     const std::string& where);
// A LinearMuscle, or a LeeMuscle when the frame's linear model is Lee.
PlacedMuscle Place(const LinearMuscleSpec& spec, const MuscleFrame& frame,
                   const std::string& where);
// Bone and skin mirrored (x flipped, left and right swapped in landmark names).
LinearMuscleSpec Mirror(const LinearMuscleSpec& spec);
// Bone offset (3), skin offset (3), zone angle, rs, rf - rs, max_pull, slide, bulge, the two
// fall-off powers.
MuscleFitLayout FitLayout(const LinearMuscleSpec& seed, float travel);
LinearMuscleSpec FromFitValues(const LinearMuscleSpec& seed, const double* x);

// The pull, slid and bulged, of p with rest normal n at contraction k.
Vec3f Displacement(const LinearMuscle& muscle, const Vec3f& p, const Vec3f& n, float k);
// The axis from bone to skin and the circle where the zone meets the fall-off start rs.
MuscleSegments Outline(const LinearMuscle& muscle);
// The same drawing for any linear zone.
MuscleSegments LinearZoneOutline(const LinearMuscleGeometry& g);

}  // namespace facies
