#include "facies/anim/key_states.h"

#include <algorithm>

#include "facies/core/error.h"
#include "facies/core/io/mesh_io.h"

namespace facies {

KeyStates::KeyStates(const Timeline& timeline, const std::filesystem::path& base_dir,
                     int vertex_count)
    : ease_(timeline.state_ease) {
  for (const KeyStateRef& ref : timeline.key_states) {
    const std::filesystem::path mesh_path(ref.mesh);
    const std::filesystem::path path = mesh_path.is_absolute() ? mesh_path : base_dir / mesh_path;
    Mesh mesh = ReadMesh(path);
    if (mesh.NumVertices() != vertex_count) {
      throw Error(path.string() + ": a key state needs the head's " + std::to_string(vertex_count) +
                  " vertices, this mesh has " + std::to_string(mesh.NumVertices()));
    }
    times_.push_back(ref.time);
    states_.push_back(std::move(mesh.positions));
  }
}

void KeyStates::Weights(double t, std::vector<float>* weights) const {
  weights->assign(states_.size(), 0.0f);
  if (states_.empty()) return;
  if (t <= times_.front()) {
    (*weights)[0] = 1.0f;
    return;
  }
  if (t >= times_.back()) {
    weights->back() = 1.0f;
    return;
  }
  const size_t i =
      static_cast<size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) - 1;
  float s = static_cast<float>((t - times_[i]) / (times_[i + 1] - times_[i]));
  if (ease_ == StateEase::kCubic) s = s * s * (3.0f - 2.0f * s);
  (*weights)[i] = 1.0f - s;
  (*weights)[i + 1] = s;
}

void KeyStates::Evaluate(double t, Positions* positions) const {
  if (states_.empty()) return;
  thread_local std::vector<float> weights;
  Weights(t, &weights);
  positions->resize(states_.front().rows(), 3);
  positions->setZero();
  for (size_t i = 0; i < states_.size(); ++i) {
    if (weights[i] != 0.0f) *positions += weights[i] * states_[i];
  }
}

}  // namespace facies
