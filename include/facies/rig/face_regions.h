// Per-vertex regions of a head that the rig's masks are made of: which side of the mouth a
// skin vertex is on, and how much it follows the jaw. Computed once when a rig is built.
#pragma once

#include <vector>

#include "facies/core/mesh.h"

namespace facies {

struct FaceRegions {
  // For skin vertices, d_upper / (d_upper + d_lower): geodesic distances over the skin to the
  // upper and to the lower lip landmarks. The lips are split by the mouth opening, so the
  // upper lip is near 0, the lower lip near 1, and the cheeks blend smoothly between. -1 for
  // vertices that are not skin.
  std::vector<float> lip_side;
  // Soft masks in [0, 1]: exactly 0 on the other lip's side (lip_side on the far side of 0.5),
  // rising smoothly away from the mouth's split, so that no crease shows.
  std::vector<float> upper_lip;
  std::vector<float> lower_lip;
  // How far each vertex follows the jaw, in [0, 1]: the lower face, lower teeth, tongue and
  // lower gums; 0 for the upper teeth, the upper lip and the skull.
  std::vector<float> jaw;
  // How far each vertex of the tongue comes out with tongue_out, in [0, 1] (0 off the tongue).
  std::vector<float> tongue;
  // 1 for vertices nothing may move (the kit's rigid skull vertices, the upper teeth).
  std::vector<uint8_t> fixed;
};

// Needs the 68 landmarks by name (model/ict_head.h). Uses the parts by role (core/roles.h):
// the face (the skin; all vertices when absent), and the head and neck, mouth socket, upper
// and lower teeth, gums and tongue and skull when the mesh has them. `face_scale` sets the
// widths of the soft transitions; `jaw_pivot` is the midpoint of the temporomandibular joints.
FaceRegions ComputeFaceRegions(const Mesh& mesh, float face_scale, const Vec3f& jaw_pivot);

// 3t^2 - 2t^3 of t = (x - edge0) / (edge1 - edge0) clamped to [0, 1] (edge0 > edge1 allowed).
float SmoothStep(float edge0, float edge1, float x);

}  // namespace facies
