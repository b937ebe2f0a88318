#include "facies/anim/animation_export.h"

#include <cstring>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/rig/expressions.h"

namespace facies {
namespace {

std::vector<float> FrameTimes(int frames, double fps) {
  std::vector<float> times(frames);
  for (int f = 0; f < frames; ++f) times[f] = static_cast<float>(f / fps);
  return times;
}

}  // namespace

void PoseAt(const Rig& rig, const TimelineSampler& sampler, const KeyStates* states, double t,
            RigParams* params, Positions* positions) {
  sampler.Sample(t, params);
  rig.Deform(*params, positions);
  if (states != nullptr && !states->empty()) {
    thread_local Positions base;
    states->Evaluate(t, &base);
    *positions += base - rig.rest().positions;
  }
}

GltfScene MakeParamsAnimation(const Rig& rig, const TimelineSampler& sampler, double fps,
                              const KeyStates* states) {
  const Mesh all = MakeBlendshapes(rig, BlendshapeSet::kParams);
  const int frames = sampler.NumFrames(fps);
  // Weights of every target of the set, per frame.
  Eigen::MatrixXf weights =
      Eigen::MatrixXf::Zero(frames, static_cast<Eigen::Index>(all.morph_targets.size()));
  RigParams params;
  for (int f = 0; f < frames; ++f) {
    sampler.Sample(f / fps, &params);
    int target = 0;
    for (size_t i = 0; i < rig.params().size(); ++i) {
      const RigParam& param = rig.params()[i];
      const float v = params.values[i];
      if (v > 0.0f) weights(f, target) = v / param.max;
      ++target;
      if (param.min < 0.0f) {
        if (v < 0.0f) weights(f, target) = v / param.min;
        ++target;
      }
    }
  }
  // Only the targets the animation uses are kept: each costs #glTF vertices x 12 bytes.
  GltfScene scene{all, {}};
  scene.mesh.morph_targets.clear();
  std::vector<Eigen::Index> used;
  for (Eigen::Index t = 0; t < weights.cols(); ++t) {
    if (weights.col(t).cwiseAbs().maxCoeff() > 0.0f) {
      used.push_back(t);
      scene.mesh.morph_targets.push_back(all.morph_targets[t]);
    }
  }
  const size_t num_states = states ? states->size() : 0;
  for (size_t i = 0; i < num_states; ++i) {
    scene.mesh.morph_targets.push_back(
        {"state_" + std::to_string(i), states->state(i) - rig.rest().positions});
  }
  MorphAnimation animation;
  animation.name = "facies";
  animation.interpolation = Interpolation::kLinear;
  animation.times = FrameTimes(frames, fps);
  animation.weights.resize(frames, static_cast<Eigen::Index>(used.size() + num_states));
  for (size_t k = 0; k < used.size(); ++k) {
    animation.weights.col(static_cast<Eigen::Index>(k)) = weights.col(used[k]);
  }
  std::vector<float> state_weights;
  for (int f = 0; f < frames && num_states > 0; ++f) {
    states->Weights(f / fps, &state_weights);
    for (size_t i = 0; i < num_states; ++i) {
      animation.weights(f, static_cast<Eigen::Index>(used.size() + i)) = state_weights[i];
    }
  }
  if (animation.weights.cols() > 0) scene.animations.push_back(std::move(animation));
  return scene;
}

int KeepMovedTargets(GltfScene* scene) {
  std::vector<MorphTarget>& targets = scene->mesh.morph_targets;
  std::vector<Eigen::Index> kept;
  for (Eigen::Index t = 0; t < static_cast<Eigen::Index>(targets.size()); ++t) {
    bool moved = false;
    for (const MorphAnimation& animation : scene->animations) {
      for (const Eigen::MatrixXf* m :
           {&animation.weights, &animation.in_tangents, &animation.out_tangents}) {
        moved = moved || (t < m->cols() && m->rows() > 0 && m->col(t).cwiseAbs().maxCoeff() > 0);
      }
    }
    if (moved) kept.push_back(t);
  }
  const int dropped = static_cast<int>(targets.size() - kept.size());
  if (dropped == 0) return 0;
  std::vector<MorphTarget> moved_targets;
  for (const Eigen::Index t : kept) moved_targets.push_back(std::move(targets[t]));
  targets = std::move(moved_targets);
  auto keep_columns = [&kept](Eigen::MatrixXf* m) {
    if (m->cols() == 0) return;  // no tangents
    Eigen::MatrixXf out(m->rows(), static_cast<Eigen::Index>(kept.size()));
    for (size_t k = 0; k < kept.size(); ++k)
      out.col(static_cast<Eigen::Index>(k)) = m->col(kept[k]);
    *m = std::move(out);
  };
  for (MorphAnimation& animation : scene->animations) {
    keep_columns(&animation.weights);
    keep_columns(&animation.in_tangents);
    keep_columns(&animation.out_tangents);
  }
  if (kept.empty()) scene->animations.clear();
  return dropped;
}

std::vector<std::array<float, 52>> SampleArkitWeights(const Timeline& timeline, double fps) {
  const TimelineSampler sampler(timeline, ParamSpace::Arkit());
  std::vector<std::array<float, 52>> frames(sampler.NumFrames(fps));
  RigParams weights;
  for (size_t f = 0; f < frames.size(); ++f) {
    sampler.Sample(static_cast<double>(f) / fps, &weights);
    std::copy(weights.values.begin(), weights.values.end(), frames[f].begin());
  }
  return frames;
}

GltfScene MakeArkitAnimation(const Rig& rig, const Timeline& timeline, double fps) {
  GltfScene scene{MakeBlendshapes(rig, BlendshapeSet::kArkit), {}};
  const std::vector<std::array<float, 52>> frames = SampleArkitWeights(timeline, fps);
  MorphAnimation animation;
  animation.name = "facies";
  animation.times = FrameTimes(static_cast<int>(frames.size()), fps);
  animation.weights.resize(static_cast<Eigen::Index>(frames.size()), 52);
  for (size_t f = 0; f < frames.size(); ++f) {
    for (int s = 0; s < 52; ++s) animation.weights(static_cast<Eigen::Index>(f), s) = frames[f][s];
  }
  scene.animations.push_back(std::move(animation));
  return scene;
}

GltfScene MakeBakedAnimation(const Rig& rig, const TimelineSampler& sampler, double fps,
                             const KeyStates* states) {
  GltfScene scene{rig.rest(), {}};
  scene.mesh.morph_targets.clear();
  const int frames = sampler.NumFrames(fps);
  RigParams params;
  Positions posed;
  const SkinSequence sequence(rig, fps);
  for (int f = 0; f < frames; ++f) {
    PoseAt(rig, sampler, states, f / fps, &params, &posed);
    scene.mesh.morph_targets.push_back(
        {"frame_" + std::to_string(f), posed - rig.rest().positions});
  }
  MorphAnimation animation;
  animation.name = "facies_baked";
  animation.interpolation = Interpolation::kStep;
  animation.times = FrameTimes(frames, fps);
  animation.weights = Eigen::MatrixXf::Identity(frames, frames);
  scene.animations.push_back(std::move(animation));
  return scene;
}

void WritePointCache(const std::vector<Positions>& frames, double fps,
                     const std::filesystem::path& path) {
  if (frames.empty()) throw Error(path.string() + ": a point cache needs at least one frame");
  const int32_t points = static_cast<int32_t>(frames.front().rows());
  std::string out("POINTCACHE2", 11);
  out.push_back('\0');
  auto put = [&out](const auto& value) {
    out.append(reinterpret_cast<const char*>(&value), sizeof(value));
  };
  put(int32_t{1});
  put(points);
  put(0.0f);                     // start frame
  put(static_cast<float>(1.0));  // sample rate: one sample per frame
  put(static_cast<int32_t>(frames.size()));
  for (const Positions& frame : frames) {
    if (frame.rows() != points)
      throw Error(path.string() + ": every frame needs the same vertex count");
    out.append(reinterpret_cast<const char*>(frame.data()),
               sizeof(float) * 3 * static_cast<size_t>(points));
  }
  (void)fps;  // PC2 counts in frames; the scene's frame rate is set in the DCC tool
  WriteFileAtomically(path, out);
}

std::vector<Positions> ReadPointCache(const std::filesystem::path& path, double* fps) {
  const std::string bytes = ReadFileToString(path);
  constexpr size_t kHeader = 12 + 4 + 4 + 4 + 4 + 4;
  if (bytes.size() < kHeader || std::memcmp(bytes.data(), "POINTCACHE2\0", 12) != 0) {
    throw Error(path.string() + ": not a PC2 point cache (expected 'POINTCACHE2')");
  }
  int32_t version, points, samples;
  float start, rate;
  std::memcpy(&version, bytes.data() + 12, 4);
  std::memcpy(&points, bytes.data() + 16, 4);
  std::memcpy(&start, bytes.data() + 20, 4);
  std::memcpy(&rate, bytes.data() + 24, 4);
  std::memcpy(&samples, bytes.data() + 28, 4);
  if (points < 0 || samples < 0 ||
      bytes.size() != kHeader + static_cast<size_t>(points) * static_cast<size_t>(samples) * 12) {
    throw Error(path.string() + ": the size does not match " + std::to_string(samples) +
                " samples of " + std::to_string(points) + " points (truncated?)");
  }
  if (fps) *fps = rate;
  std::vector<Positions> frames(samples, Positions(points, 3));
  for (int32_t s = 0; s < samples; ++s) {
    std::memcpy(frames[s].data(), bytes.data() + kHeader + static_cast<size_t>(s) * points * 12,
                static_cast<size_t>(points) * 12);
  }
  return frames;
}

}  // namespace facies
