// The muscle models of facies, as pure functions of one skin point, so that each formula can
// be checked by hand. The Rig (rig.h) evaluates them once per vertex at build time.
#pragma once

#include "facies/core/types.h"

namespace facies {

// Waters' linear muscle (K. Waters, "A Muscle Model for Animating Three-Dimensional Facial
// Expression", SIGGRAPH 1987). The bony attachment `bone` is fixed and is the origin of all
// measures; the zone of influence is the cone of half-angle `omega` (radians, in (0, pi/2])
// around the axis from `bone` to `skin`, cut off at distance `rf` from `bone`.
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

// Waters' sphincter muscle (Waters 1987; Parke and Waters, "Computer Facial Animation", 2nd
// ed., 2008): an elliptic zone with centre c, in-plane unit axes u and v and semi-axes a
// (along u) and b (along v). For a point whose in-plane offset from c is (x, y), the elliptic
// radius is e = sqrt(x^2 / a^2 + y^2 / b^2); inside the ellipse (e < 1) the fall-off is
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

// Waters' sheet muscle (Waters 1987: a sheet of parallel fibres, as the frontalis or the
// platysma, pulls its skin one way): the skin within an ellipsoid around the insertion centre
// c (semi-axes a across the fibres, b along them, a in depth) moves along the fibres' unit
// direction m (toward the bony end) by K * f * max_pull, f = cos^2(e * pi/2) of the ellipsoidal
// radius e (0 outside): C1 at the zone's edge, and the same direction everywhere, so a sheet
// carries a whole region (a lip, the chin) where a linear muscle would converge on its bone.
struct SheetMuscleGeometry {
  Vec3f centre = Vec3f::Zero();
  Vec3f direction = Vec3f::UnitY();  // unit, toward the bony end
  float a = 1.0f;                    // across the fibres and in depth
  float b = 1.0f;                    // along the fibres
};

float WatersSheetFactor(const SheetMuscleGeometry& muscle, const Vec3f& p);
Vec3f WatersSheetDisplacement(const SheetMuscleGeometry& muscle, const Vec3f& p, float contraction,
                              float max_pull);

// A lip-rolling muscle (the orbicularis oris pars marginalis, which curls the red of the lip in
// or out about its own root, as in mouthRollUpper and the lips' press; Parke and Waters 2008
// describe the fibres): the skin within an ellipsoidal zone around an axis through `centre`
// along unit `axis` (semi-axis a along it, b around it) turns about that axis by
// K * f * angle, f = cos^2(e * pi/2) of the ellipsoidal radius e, 0 outside. A positive angle
// turns by the right-hand rule about the axis.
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

// The simplified Lee model (Y. Lee, D. Terzopoulos, K. Waters, "Realistic Modeling for Facial
// Animation", SIGGRAPH 1995, as simplified for direct deformation):
//   x' = x + f(x, k) * l * g(x) * m,   f = (|m_F - x| / |m_A - m_F|)^k,
// with m_F the fixed (bony) end, m_A the skin attachment, m the unit direction of the muscle's
// pull (from m_A toward m_F), l the muscle's maximum length change, k the spring coefficient
// and g(x) in [0, 1] the point's membership of the muscle. `contraction` K scales the result.
Vec3f LeeDisplacement(const Vec3f& fixed_end, const Vec3f& attachment, const Vec3f& x, float spring,
                      float max_length, float membership, float contraction);

}  // namespace facies
