// The eyes of a rig (private to the rig): lids that rotate about the eyeball's centre, so they
// slide over it, and eyeballs that rotate rigidly for gaze.
#pragma once

#include <vector>

#include "facies/core/mesh.h"

namespace facies::internal {

// How far the controls turn at 1 (radians) and how the lids follow: the rig sets them from its
// spec (EyesSpec; the slides here in mesh units).
struct EyeLimits {
  float max_yaw = 0.0f, max_pitch = 0.0f;  // the gaze
  float wide = 0.0f;                       // the upper lid's lift
  float upper_follow_up = 0.0f, upper_follow_down = 0.0f, lower_follow = 0.0f, yaw_follow = 0.0f;
  float blink_upper_share = 0.0f, blink_medial = 0.0f;
  float squint_upper = 0.0f, squint_lower = 0.0f, squint_medial = 0.0f;
};

struct EyeRig {
  EyeLimits limits;
  Vec3f centre = Vec3f::Zero();  // of the eyeball sphere
  float radius = 0.0f;
  Vec3f medial = Vec3f::Zero();  // unit, toward the inner corner (across the face)
  // Per lid vertex: how many radians it turns for a full blink (down for the upper lid, up for
  // the lower), from its weight and the lid opening above it.
  std::vector<int32_t> upper, lower;
  std::vector<float> upper_blink, lower_blink;
  std::vector<float> upper_weight, lower_weight;  // 0..1, for wide, squint and gaze following
  std::vector<int32_t> eyeball;                   // rotates rigidly with gaze
};

struct EyeControls {
  float blink = 0, wide = 0, squint = 0;
  float yaw = 0, pitch = 0;  // -1..1: toward the subject's left, up
};

// `left`: the subject's left eye. Needs the eye landmarks and, by role and side (core/roles.h),
// the eyeball, the sclera (else the eyeball gives the sphere) and the face (else every vertex
// is lid skin); the lashes, eye blend, eye occlusion and tear film of that side follow the
// nearest lid skin. Throws facies::Error when there is no eyeball of that side.
EyeRig BuildEyeRig(const Mesh& mesh, bool left, float face_scale);

// Applies lids then gaze to the vertices in [begin, end) of `positions` (the rest pose plus
// what came before). The vertex lists are sorted, so ranges are found by binary search.
void ApplyEye(const EyeRig& eye, const EyeControls& controls, int begin, int end,
              Positions* positions);

}  // namespace facies::internal
