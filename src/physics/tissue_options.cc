#include "facies/physics/tissue_options.h"

namespace facies {

std::vector<ThicknessAnchor> DefaultThicknessTable() {
  // De Greef et al. 2006 (tissue_options.h), rounded; offsets place the points the table
  // measures that have no landmark of their own (the forehead above the nasion, the zygoma
  // below the eye, the chin's front above the menton).
  return {
      {"nose_bridge_top", {0.0f, 0.45f, 0.05f}, 0.35f, 4.5f},  // forehead (metopion)
      {"nose_bridge_top", {0.0f, 0.12f, 0.0f}, 0.12f, 5.5f},   // glabella
      {"nose_bridge_top", {0.0f, 0.0f, 0.0f}, 0.08f, 6.5f},    // nasion
      {"nose_bridge_2", {0.0f, 0.0f, 0.0f}, 0.12f, 3.0f},      // nasal dorsum
      {"nose_tip", {0.0f, 0.0f, 0.0f}, 0.1f, 4.0f},
      {"right_brow_center", {0.0f, 0.0f, 0.0f}, 0.15f, 6.5f},
      {"left_brow_center", {0.0f, 0.0f, 0.0f}, 0.15f, 6.5f},
      {"right_eye_lower_outer", {0.0f, -0.18f, 0.0f}, 0.12f, 7.0f},  // zygoma
      {"left_eye_lower_outer", {0.0f, -0.18f, 0.0f}, 0.12f, 7.0f},
      {"nose_base", {0.0f, -0.08f, 0.0f}, 0.1f, 11.0f},  // philtrum
      {"upper_lip_outer_center", {0.0f, 0.0f, 0.0f}, 0.15f, 12.0f},
      {"lower_lip_outer_center", {0.0f, 0.0f, 0.0f}, 0.15f, 13.0f},
      {"chin", {0.0f, 0.3f, 0.0f}, 0.1f, 11.0f},    // mentolabial sulcus
      {"chin", {0.0f, 0.12f, 0.0f}, 0.12f, 11.0f},  // pogonion
      {"jaw_right_4", {0.0f, 0.0f, 0.0f}, 0.2f, 9.0f},
      {"jaw_left_4", {0.0f, 0.0f, 0.0f}, 0.2f, 9.0f},
  };
}

}  // namespace facies
