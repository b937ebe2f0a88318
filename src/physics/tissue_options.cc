#include "facies/physics/tissue_options.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "facies/core/error.h"

namespace facies {
namespace {

[[noreturn]] void Bad(const std::string& field, const std::string& expected, double value) {
  char got[32];
  std::snprintf(got, sizeof(got), "%g", value);
  throw Error("tissue physics: " + field + ": expected " + expected + ", got " + got);
}
void Positive(const std::string& field, double value) {
  if (!(value > 0) || !std::isfinite(value)) Bad(field, "a number > 0", value);
}
void NotNegative(const std::string& field, double value) {
  if (!(value >= 0) || !std::isfinite(value)) Bad(field, "a number >= 0", value);
}

void CheckLayer(const std::string& name, const LayerMaterial& layer) {
  Positive(name + ".young_pa", layer.young_pa);
  NotNegative(name + ".bulk_ratio", layer.bulk_ratio);
  NotNegative(name + ".damping_ratio", layer.damping_ratio);
  Positive(name + ".knee_strain", layer.knee_strain);
  if (!(layer.high_ratio >= 1) || !std::isfinite(layer.high_ratio))
    Bad(name + ".high_ratio", "a number >= 1", layer.high_ratio);
}

}  // namespace

void TissueOptions::Check() const {
  CheckLayer("dermis", dermis);
  CheckLayer("fat", fat);
  CheckLayer("muscle", muscle);
  Positive("density", density);
  Positive("dermis_mm", dermis_mm);
  if (!(muscle_fraction > 0 && muscle_fraction < 1))
    Bad("muscle_fraction", "a fraction in (0, 1)", muscle_fraction);
  Positive("default_mm", default_mm);
  Positive("default_weight", default_weight);
  for (size_t i = 0; i < thickness.size(); ++i) {
    const ThicknessAnchor& anchor = thickness[i];
    const std::string where =
        "thickness[" + std::to_string(i) + "] (landmark '" + anchor.landmark + "')";
    if (!anchor.offset.allFinite()) throw Error("tissue physics: " + where + ".offset: not finite");
    Positive(where + ".radius", anchor.radius);
    Positive(where + ".mm", anchor.millimetres);
  }
  Positive("spacing_mm", spacing_mm);
  if (normal_smoothing < 0) Bad("normal_smoothing", "a count >= 0", normal_smoothing);
  NotNegative("muscle_gain", muscle_gain);
  Positive("tether_ratio", tether_ratio);
}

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
