#include "facies/anim/arkit_retarget.h"

#include <algorithm>

#include "facies/anim/timeline_sampler.h"
#include "facies/rig/expressions.h"

namespace facies {
namespace {
constexpr double kLambda = 1e-4;
constexpr int kSweeps = 60;
}  // namespace

ArkitRetargeter::ArkitRetargeter(const Rig& rig) : rig_(&rig) {
  for (const std::string& name : ArkitBlendshapeNames()) {
    ExpressionBuilder builder(rig);
    builder.AddArkit(name, 1.0f);
    shapes_.push_back(builder.raw().values);
  }
  const size_t n = shapes_.size();
  gram_.assign(n * n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      double dot = 0.0;
      for (size_t p = 0; p < shapes_[i].size(); ++p) dot += shapes_[i][p] * shapes_[j][p];
      gram_[i * n + j] = dot + (i == j ? kLambda : 0.0);
    }
  }
}

void ArkitRetargeter::Fit(const RigParams& params, std::array<float, 52>* weights) const {
  constexpr size_t n = 52;
  std::array<double, n> rhs{}, w{};
  for (size_t i = 0; i < n; ++i) {
    double dot = 0.0;
    for (size_t p = 0; p < params.values.size(); ++p) dot += shapes_[i][p] * params.values[p];
    rhs[i] = dot;
  }
  for (int sweep = 0; sweep < kSweeps; ++sweep) {
    double change = 0.0;
    for (size_t i = 0; i < n; ++i) {
      double gradient = -rhs[i];
      for (size_t j = 0; j < n; ++j) gradient += gram_[i * n + j] * w[j];
      const double next = std::clamp(w[i] - gradient / gram_[i * n + i], 0.0, 1.0);
      change = std::max(change, std::abs(next - w[i]));
      w[i] = next;
    }
    if (change < 1e-6) break;
  }
  for (size_t i = 0; i < n; ++i) (*weights)[i] = static_cast<float>(w[i]);
}

RigParams ArkitRetargeter::Apply(const std::array<float, 52>& weights) const {
  RigParams out = rig_->Neutral();
  for (size_t i = 0; i < shapes_.size(); ++i) {
    for (size_t p = 0; p < out.values.size(); ++p) out.values[p] += weights[i] * shapes_[i][p];
  }
  return out;
}

Timeline RetargetToArkit(const Timeline& timeline, const Rig& rig, double fps) {
  const TimelineSampler sampler(timeline, rig);
  const ArkitRetargeter retargeter(rig);
  const std::vector<std::string>& names = ArkitBlendshapeNames();
  std::vector<Track> tracks(names.size());
  for (size_t i = 0; i < names.size(); ++i) tracks[i].name = "arkit:" + names[i];
  RigParams params;
  std::array<float, 52> weights{};
  const int frames = sampler.NumFrames(fps);
  for (int f = 0; f < frames; ++f) {
    const double t = std::min(timeline.duration, f / fps);
    if (!tracks[0].keys.empty() && t <= tracks[0].keys.back().time) break;
    sampler.Sample(t, &params);
    retargeter.Fit(params, &weights);
    for (size_t i = 0; i < names.size(); ++i) tracks[i].keys.push_back(MakeKey(t, weights[i]));
  }
  Timeline out;
  out.duration = timeline.duration;
  out.fps = fps;
  Layer layer{"arkit", LayerMode::kAdditive, 1.0f, {}, {}, {}};
  for (Track& track : tracks) {
    const bool moves = std::any_of(track.keys.begin(), track.keys.end(),
                                   [](const Key& k) { return k.value > 1e-4f; });
    if (moves) layer.tracks.push_back(std::move(track));
  }
  out.layers.push_back(std::move(layer));
  return out;
}

}  // namespace facies
