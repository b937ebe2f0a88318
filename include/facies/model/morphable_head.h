// The morphable identity model of the built-in head: the ICT-FaceKit's 100 identity modes,
// per-vertex offsets from the neutral head. neutral + sum_k w_k * mode_k is a new face; the
// kit draws w_k from a standard normal distribution (Li et al. 2020, "Learning Formation of
// Physically-Based Face Attributes").
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>

#include "facies/core/mesh.h"

namespace facies {

class MorphableHead {
 public:
  // Reads the neutral head and identity_modes.f32 (+ .json) from `data_dir`. Throws
  // facies::Error naming the file when it is missing or its size disagrees with its shape.
  static MorphableHead Load(const std::filesystem::path& data_dir);
  // From DataDir().
  static MorphableHead Load();

  int NumModes() const { return static_cast<int>(modes_.cols()); }
  const Mesh& neutral() const { return neutral_; }

  // Weights drawn from N(0, scale^2), deterministic for a seed on every platform (a
  // mt19937_64 stream and the Box-Muller transform).
  Eigen::VectorXf SampleWeights(uint64_t seed, float scale = 1.0f) const;
  // The head with identity weights applied: a copy of the neutral mesh (parts, landmarks,
  // UVs) with new positions. Fewer weights than modes leave the rest at 0; more, or a
  // non-finite weight, throw facies::Error.
  Mesh Apply(const Eigen::VectorXf& weights) const;
  Mesh Sample(uint64_t seed, float scale = 1.0f) const { return Apply(SampleWeights(seed, scale)); }
  // Positions only, into `positions` (#V by 3); allocates nothing when it has that size.
  void ApplyTo(const Eigen::VectorXf& weights, Positions* positions) const;
  // 3#V by #modes: column k is mode k (cm per unit weight), xyz of vertex 0, then vertex 1...
  const Eigen::MatrixXf& modes() const { return modes_; }

 private:
  Mesh neutral_;
  // 3#V by #modes: column k is mode k, xyz of vertex 0, then vertex 1, ... (the file's order).
  Eigen::MatrixXf modes_;
};

}  // namespace facies
