#include "facies/anim/timeline_sampler.h"

#include <algorithm>
#include <cmath>

#include "facies/core/check.h"
#include "facies/core/error.h"
#include "facies/core/names.h"
#include "facies/rig/expressions.h"

namespace facies {

ParamSpace ParamSpace::ForRig(const Rig& rig) {
  ParamSpace space;
  space.params = rig.params();
  space.resolve = [&rig](std::string_view name) { return ResolveExpression(rig, name); };
  space.groups = rig.spec().groups;
  return space;
}

ParamSpace ParamSpace::Arkit() {
  ParamSpace space;
  const std::vector<std::string>& names = ArkitBlendshapeNames();
  for (const std::string& name : names) space.params.push_back({name, 0.0f, 1.0f});
  space.resolve = [&names](std::string_view track) -> std::vector<std::pair<int, float>> {
    if (track.starts_with("arkit:")) {
      const auto it = std::find(names.begin(), names.end(), track.substr(6));
      if (it != names.end()) return {{static_cast<int>(it - names.begin()), 1.0f}};
      throw Error(UnknownNameMessage("ARKit blendshape", track.substr(6), names));
    }
    throw Error("only arkit:<name> tracks can be given as ARKit weights");
  };
  return space;
}

TimelineSampler::TimelineSampler(const Timeline& timeline, const Rig& rig)
    : TimelineSampler(timeline, ParamSpace::ForRig(rig)) {}

TimelineSampler::TimelineSampler(const Timeline& timeline, ParamSpace space)
    : timeline_(timeline), space_(std::move(space)) {
  timeline_.Validate("timeline");
  const size_t num_params = space_.params.size();
  auto find_param = [this](const std::string& name) {
    for (size_t i = 0; i < space_.params.size(); ++i) {
      if (space_.params[i].name == name) return static_cast<int>(i);
    }
    return -1;
  };
  for (size_t l = 0; l < timeline_.layers.size(); ++l) {
    const Layer& layer = timeline_.layers[l];
    const std::string where = "timeline: layer " + std::to_string(l) +
                              (layer.name.empty() ? "" : " ('" + layer.name + "')");
    ResolvedLayer resolved{
        l, {}, std::vector<uint8_t>(num_params, layer.groups.empty() ? 1 : 0), {}};
    for (const std::string& group : layer.groups) {
      const auto& groups = space_.groups;
      const auto it = std::find_if(groups.begin(), groups.end(),
                                   [&](const auto& g) { return g.first == group; });
      if (it == groups.end()) {
        std::vector<std::string> names;
        for (const auto& g : groups) names.push_back(g.first);
        throw Error(where + ": " + UnknownNameMessage("group", group, names));
      }
      for (const std::string& param : it->second) {
        const int index = find_param(param);
        if (index >= 0) resolved.allowed[index] = 1;
      }
    }
    std::vector<uint8_t> touched(num_params, 0);
    for (size_t t = 0; t < layer.tracks.size(); ++t) {
      const Track& track = layer.tracks[t];
      ResolvedTrack rt{t, {}, 0};
      try {
        rt.params = space_.resolve(track.name);
      } catch (const Error& e) {
        throw Error(where + ": track '" + track.name + "': " + e.what());
      }
      // Parameters outside the layer's groups are dropped.
      rt.params.erase(std::remove_if(rt.params.begin(), rt.params.end(),
                                     [&](const auto& p) { return !resolved.allowed[p.first]; }),
                      rt.params.end());
      for (const auto& [index, weight] : rt.params) touched[index] = 1;
      resolved.tracks.push_back(std::move(rt));
    }
    for (size_t p = 0; p < num_params; ++p) {
      if (touched[p]) resolved.touched.push_back(static_cast<int>(p));
    }
    layers_.push_back(std::move(resolved));
  }
  scratch_.assign(num_params, 0.0f);
}

void TimelineSampler::Sample(double t, RigParams* params) const {
  const size_t n = space_.params.size();
  params->values.assign(n, 0.0f);  // no allocation once sized
  for (const ResolvedLayer& resolved : layers_) {
    const Layer& layer = timeline_.layers[resolved.layer];
    for (int p : resolved.touched) scratch_[p] = 0.0f;
    for (const ResolvedTrack& track : resolved.tracks) {
      const float value = layer.tracks[track.track].Evaluate(t, &track.segment);
      for (const auto& [index, weight] : track.params) scratch_[index] += value * weight;
    }
    const Track& weight_keys = layer.weight_keys;
    const float w =
        layer.weight *
        (weight_keys.keys.empty() ? 1.0f : weight_keys.Evaluate(t, &resolved.weight_segment));
    for (int p : resolved.touched) {
      float& out = params->values[p];
      switch (layer.mode) {
        case LayerMode::kOverride:
          out = (1.0f - w) * out + w * scratch_[p];
          break;
        case LayerMode::kAdditive:
          out += w * scratch_[p];
          break;
        case LayerMode::kMultiply:
          out *= (1.0f - w) + w * scratch_[p];
          break;
      }
    }
  }
  for (size_t p = 0; p < n; ++p) {
    params->values[p] = std::clamp(params->values[p], space_.params[p].min, space_.params[p].max);
  }
}

int TimelineSampler::NumFrames(double fps) const {
  FACIES_CHECK(fps > 0);
  return static_cast<int>(std::floor(timeline_.duration * fps + 1e-9)) + 1;
}

std::vector<RigParams> TimelineSampler::SampleFrames(double fps) const {
  std::vector<RigParams> frames(NumFrames(fps));
  for (size_t f = 0; f < frames.size(); ++f) Sample(static_cast<double>(f) / fps, &frames[f]);
  return frames;
}

}  // namespace facies
