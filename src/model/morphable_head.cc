#include "facies/model/morphable_head.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "facies/core/data_dir.h"
#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/model/ict_head.h"

namespace facies {
namespace fs = std::filesystem;

MorphableHead MorphableHead::Load(const fs::path& data_dir) {
  const fs::path kit = data_dir / "ict-facekit";
  const fs::path shape_path = kit / "identity_modes.json";
  const nlohmann::json shape =
      nlohmann::json::parse(ReadFileToString(shape_path), nullptr, /*allow_exceptions=*/false);
  if (shape.is_discarded() || !shape.contains("shape") || !shape["shape"].is_array() ||
      shape["shape"].size() != 3 || !shape["shape"][0].is_number_unsigned()) {
    throw Error(shape_path.string() + ": expected {\"shape\": [modes, vertices, 3], ...}");
  }
  const int64_t num_modes = shape["shape"][0].get<int64_t>();
  const int64_t num_vertices = shape["shape"][1].get<int64_t>();

  MorphableHead head;
  head.neutral_ = LoadBuiltinHead(data_dir);
  if (num_vertices != head.neutral_.NumVertices() || shape["shape"][2] != 3) {
    throw Error(shape_path.string() + ": the modes are for " + std::to_string(num_vertices) +
                " vertices, the head has " + std::to_string(head.neutral_.NumVertices()));
  }
  const fs::path modes_path = kit / "identity_modes.f32";
  const std::string bytes = ReadFileToString(modes_path);
  const size_t expected = static_cast<size_t>(num_modes * num_vertices * 3) * sizeof(float);
  if (bytes.size() != expected) {
    throw Error(modes_path.string() + ": " + std::to_string(bytes.size()) + " bytes, expected " +
                std::to_string(expected) + " (" + std::to_string(num_modes) + " modes of " +
                std::to_string(num_vertices) + " vertices, float32)");
  }
  head.modes_.resize(num_vertices * 3, num_modes);
  std::memcpy(head.modes_.data(), bytes.data(), bytes.size());
  if (!head.modes_.allFinite())
    throw Error(modes_path.string() + ": a mode has a non-finite value");
  return head;
}

MorphableHead MorphableHead::Load() { return Load(DataDir()); }

Eigen::VectorXf MorphableHead::SampleWeights(uint64_t seed, float scale) const {
  std::mt19937_64 engine(seed);
  // mt19937_64's output is fixed by the standard; std::normal_distribution's is not, so the
  // normal deviates come from Box-Muller on 53-bit uniforms.
  auto uniform = [&engine] { return (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53; };
  Eigen::VectorXf weights(NumModes());
  for (int k = 0; k < NumModes(); k += 2) {
    const double radius = std::sqrt(-2.0 * std::log(uniform()));
    const double angle = 2.0 * M_PI * uniform();
    weights[k] = static_cast<float>(scale * radius * std::cos(angle));
    if (k + 1 < NumModes()) weights[k + 1] = static_cast<float>(scale * radius * std::sin(angle));
  }
  return weights;
}

void MorphableHead::ApplyTo(const Eigen::VectorXf& weights, Positions* positions) const {
  if (weights.size() > NumModes()) {
    throw Error("got " + std::to_string(weights.size()) + " identity weights; the model has " +
                std::to_string(NumModes()) + " modes");
  }
  if (!weights.allFinite()) throw Error("an identity weight is not finite");
  positions->resize(neutral_.NumVertices(), 3);
  Eigen::Map<Eigen::VectorXf> flat(positions->data(), positions->size());
  flat = Eigen::Map<const Eigen::VectorXf>(neutral_.positions.data(), neutral_.positions.size());
  flat.noalias() += modes_.leftCols(weights.size()) * weights;
}

Mesh MorphableHead::Apply(const Eigen::VectorXf& weights) const {
  Mesh mesh = neutral_;
  ApplyTo(weights, &mesh.positions);
  return mesh;
}

}  // namespace facies
