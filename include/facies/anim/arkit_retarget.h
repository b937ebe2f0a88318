// Rig parameters to ARKit weights: the 52 shapes that best reproduce a pose, so that any
// animation (speech, muscles, action units) can be exported for ARKit-driven engines.
#pragma once

#include <array>
#include <vector>

#include "facies/anim/timeline.h"
#include "facies/rig/rig.h"

namespace facies {

// Precomputes the ARKit shapes as vectors in rig-parameter space (the rig's arkit table).
class ArkitRetargeter {
 public:
  explicit ArkitRetargeter(const Rig& rig);
  // Weights w in [0, 1] minimising |sum_i w_i * shape_i - params|^2 + lambda |w|^2 (a bounded
  // least-squares problem, solved by projected coordinate descent; lambda = 1e-4 picks the
  // smallest weights among equal fits). Allocates nothing.
  void Fit(const RigParams& params, std::array<float, 52>* weights) const;
  // The rig parameters the weights give (for measuring the fit).
  RigParams Apply(const std::array<float, 52>& weights) const;

 private:
  const Rig* rig_;
  std::vector<std::vector<float>> shapes_;  // 52 x #params
  std::vector<double> gram_;                // 52 x 52, shapes . shapes + lambda I
};

// The timeline sampled at `fps` and refitted as "arkit:" tracks (linear keys per frame; tracks
// that stay at 0 are left out), for ARKit CSV and ARKit morph-target exports.
Timeline RetargetToArkit(const Timeline& timeline, const Rig& rig, double fps);

}  // namespace facies
