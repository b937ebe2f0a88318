// The life of a face at rest: blinks, gaze saccades and an idle sway of the head in one additive
// layer. Scene scripts and spoken lines both lay it under their motion; this is its one recipe.
#pragma once

#include <optional>

#include "facies/anim/procedural.h"
#include "facies/anim/timeline.h"

namespace facies {

// Each part is optional: nullopt leaves it out.
struct LifeOptions {
  std::optional<BlinkOptions> blinks = BlinkOptions{};
  std::optional<SaccadeOptions> saccades = SaccadeOptions{};
  std::optional<IdleOptions> idle = IdleOptions{};

  // None of the parts: a still face.
  static LifeOptions Still() { return {std::nullopt, std::nullopt, std::nullopt}; }
};

// An additive layer named "life" over [0, duration]: the blink track ("au:45"), then the four
// eye tracks, then head_yaw/pitch/roll, as far as the options ask for them. Empty (no tracks)
// when they ask for none.
Layer MakeLifeLayer(double duration, const LifeOptions& options = {});

}  // namespace facies
