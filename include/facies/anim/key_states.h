// Interpolation between key states (F. I. Parke, "Computer Generated Animation of Faces",
// 1972): key meshes of one topology, blended over time. The blend is a convex combination of
// at most two neighbouring states, so it is exact as glTF morph targets too.
#pragma once

#include <filesystem>
#include <vector>

#include "facies/anim/timeline.h"
#include "facies/core/mesh.h"

namespace facies {

// Keeps its own copies of the key meshes' positions (the timeline need not outlive it).
class KeyStates {
 public:
  KeyStates() = default;
  // Loads the timeline's key-state meshes (paths relative to `base_dir`). Every mesh must
  // have `vertex_count` vertices: facies::Error names the file otherwise.
  KeyStates(const Timeline& timeline, const std::filesystem::path& base_dir, int vertex_count);

  bool empty() const { return states_.empty(); }
  size_t size() const { return states_.size(); }
  const Positions& state(size_t i) const { return states_[i]; }
  // The weight of each state at t (at most two non-zero, summing to 1): linear, or eased with
  // 3s^2 - 2s^3 between consecutive states; the first state before, the last after.
  void Weights(double t, std::vector<float>* weights) const;
  // The blended positions at t. Allocates nothing once `positions` has the size.
  void Evaluate(double t, Positions* positions) const;

 private:
  StateEase ease_ = StateEase::kLinear;
  std::vector<double> times_;
  std::vector<Positions> states_;
};

}  // namespace facies
