// Rig parameters to ARKit weights: the 52 shapes that best reproduce a pose, so that any
// animation (speech, muscles, action units) can be exported for ARKit-driven engines.
#pragma once

#include <array>
#include <vector>

#include "facies/anim/timeline.h"
#include "facies/rig/rig.h"

namespace facies {

// Precomputes the ARKit shapes as vectors in rig-parameter space (the rig's arkit table).
// Keeps a pointer to the rig (FitPose and Apply use it): `rig` must outlive the retargeter and
// its copies.
class ArkitRetargeter {
 public:
  explicit ArkitRetargeter(const Rig& rig);
  // Weights w in [0, 1] minimising |sum_i w_i * shape_i - params|^2 + lambda |w|^2 (a bounded
  // least-squares problem, solved by projected coordinate descent; lambda = 1e-4 picks the
  // smallest weights among equal fits). Allocates nothing.
  void Fit(const RigParams& params, std::array<float, 52>* weights) const;
  // The same fit, with the lips' geometry too: the weights also minimise how far the 52
  // shapes' linear blend puts the lip vertices from where the rig puts them (`posed`, the rig's
  // positions for `params`), the inner-lip contact points weighted most, so that lips the rig
  // closes stay closed when an engine blends the exported shapes.
  void FitPose(const RigParams& params, const Positions& posed,
               std::array<float, 52>* weights) const;
  // The rig parameters the weights give (for measuring the fit).
  RigParams Apply(const std::array<float, 52>& weights) const;

 private:
  const Rig* rig_;
  // shapes . params, the parameter-space fit's right-hand side.
  std::array<double, 52> ParamRhs(const RigParams& params) const;
  // Shape i's change of inner-lip gap q (from the lip deltas of its two points).
  double GapDelta(size_t q, size_t i) const;
  void Solve(const std::array<double, 52>& rhs, const std::vector<double>& gram,
             std::array<float, 52>* weights) const;
  std::vector<std::vector<float>> shapes_;  // 52 x #params
  std::vector<double> gram_;                // 52 x 52, shapes . shapes + lambda I
  // The lips: their vertices, each one's weight, each shape's displacement of them at weight 1
  // (52 x 3 per vertex), and gram_ plus the geometric term.
  std::vector<int32_t> lip_vertices_;
  std::vector<float> lip_weights_;
  std::vector<float> lip_deltas_;  // [vertex][shape][xyz]
  // The inner lips' three vertical gaps (61-67, 62-66, 63-65), as indices into lip_vertices_
  // of the upper and the lower point, matched hard so that a closed mouth stays closed.
  std::vector<std::pair<size_t, size_t>> gap_pairs_;
  std::vector<double> pose_gram_;
};

// The timeline sampled at `fps` and refitted as "arkit:" tracks (linear keys per frame; tracks
// that stay at 0 are left out), for ARKit CSV and ARKit morph-target exports. The head's turn
// (head_yaw, head_pitch, head_roll) is no blendshape: the face is fitted without it.
Timeline RetargetToArkit(const Timeline& timeline, const Rig& rig, double fps);

}  // namespace facies
