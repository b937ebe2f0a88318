// The simplified Lee muscle (Y. Lee, D. Terzopoulos, K. Waters, "Realistic Modeling for Facial
// Animation", SIGGRAPH 1995, as simplified for direct deformation): a linear muscle's zone
// (muscles/linear.h) with Lee's pull. A rig file's linear muscles are placed as Lee muscles when
// its linear_model is "lee".
#pragma once

#include "facies/rig/muscles/linear.h"

namespace facies {

//   x' = x + f(x, k) * l * g(x) * m,   f = (|m_F - x| / |m_A - m_F|)^k,
// with m_F the fixed (bony) end, m_A the skin attachment, m the unit direction of the muscle's
// pull (from m_A toward m_F), l the muscle's maximum length change, k the spring coefficient
// and g(x) in [0, 1] the point's membership of the muscle. `contraction` K scales the result.
Vec3f LeeDisplacement(const Vec3f& fixed_end, const Vec3f& attachment, const Vec3f& x, float spring,
                      float max_length, float membership, float contraction);

// A Lee muscle placed on a head (mesh units): g = 1 inside the linear zone, 0 outside.
struct LeeMuscle {
  LinearMuscleGeometry geometry;
  float pull = 0.0f;    // l, the maximum length change
  float spring = 1.0f;  // k
  float slide = 0.0f, bulge = 0.0f;
};

// Lee's pull inside the zone, slid and bulged (SlideAndBulge) as a Waters pull is.
Vec3f Displacement(const LeeMuscle& muscle, const Vec3f& p, const Vec3f& n, float k);
// As a linear muscle's (LinearZoneOutline).
MuscleSegments Outline(const LeeMuscle& muscle);

}  // namespace facies
