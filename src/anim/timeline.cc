#include "facies/anim/timeline.h"

#include <cmath>
#include <set>

#include "facies/core/error.h"
#include "facies/core/limits.h"

namespace facies {

const char* ToString(LayerMode mode) {
  switch (mode) {
    case LayerMode::kOverride:
      return "override";
    case LayerMode::kAdditive:
      return "additive";
    case LayerMode::kMultiply:
      return "multiply";
  }
  return "additive";
}

LayerMode LayerModeFromString(const std::string& name) {
  for (LayerMode mode : {LayerMode::kOverride, LayerMode::kAdditive, LayerMode::kMultiply}) {
    if (name == ToString(mode)) return mode;
  }
  throw Error("unknown layer mode '" + Excerpt(name) +
              "' (expected override, additive or multiply)");
}

void Timeline::Validate(const std::string& where) const {
  CheckTiming(duration, fps, where);
  for (size_t k = 0; k < key_states.size(); ++k) {
    const std::string at = where + ": key_states[" + std::to_string(k) + "]";
    if (!std::isfinite(key_states[k].time)) throw Error(at + ": the time is not finite");
    if (k > 0 && !(key_states[k].time > key_states[k - 1].time))
      throw Error(at + ": times must increase");
    if (key_states[k].mesh.empty()) throw Error(at + ": mesh: missing");
  }
  for (size_t l = 0; l < layers.size(); ++l) {
    const Layer& layer = layers[l];
    const std::string at = where + ": layer " + std::to_string(l) +
                           (layer.name.empty() ? "" : " ('" + layer.name + "')");
    if (!std::isfinite(layer.weight)) throw Error(at + ": weight is not finite");
    if (!layer.weight_keys.keys.empty()) layer.weight_keys.Validate(at + ": weight_keys");
    std::set<std::string> names;
    for (const Track& track : layer.tracks) {
      if (!names.insert(track.name).second)
        throw Error(at + ": track '" + track.name + "' appears twice");
      track.Validate(at);
    }
  }
}

void CheckTiming(double duration, double fps, const std::string& where) {
  const double max = limits::kMaxDurationSeconds;
  if (!(duration >= 0 && duration <= max)) {
    throw Error(where + ": duration " + FormatNumber(duration) + " s is outside 0.." +
                FormatNumber(max) + " s");
  }
  if (!(fps >= limits::kMinFps && fps <= limits::kMaxFps)) {
    throw Error(where + ": fps " + FormatNumber(fps) + " is outside " +
                FormatNumber(limits::kMinFps) + ".." + FormatNumber(limits::kMaxFps));
  }
}

void CheckTime(double time, const std::string& where) {
  if (!(std::abs(time) <= limits::kMaxDurationSeconds)) {
    throw Error(where + ": time " + FormatNumber(time) + " s is outside -" +
                FormatNumber(limits::kMaxDurationSeconds) + ".." +
                FormatNumber(limits::kMaxDurationSeconds) + " s");
  }
}

double Timeline::LastKeyTime() const {
  double last = 0.0;
  for (const Layer& layer : layers) {
    for (const Track& track : layer.tracks) {
      if (!track.keys.empty()) last = std::max(last, track.keys.back().time);
    }
  }
  return last;
}

}  // namespace facies
