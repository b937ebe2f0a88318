// anim::Timeline, the one animation type of facies: layers of tracks over time. Every source
// (keyframes, scene scripts, speech, motion capture) produces one, and the sampler turns it
// into rig parameters per frame.
#pragma once

#include <string>
#include <vector>

#include "facies/anim/track.h"

namespace facies {

// How a layer combines with the layers below it (layers apply in order, first at the bottom).
enum class LayerMode {
  kOverride,  // its parameters replace what is below, blended by the layer's weight
  kAdditive,  // its parameters are added, times the weight
  kMultiply,  // what is below is scaled by (1 - weight) + weight * value
};
const char* ToString(LayerMode mode);  // "override", "additive", "multiply"
LayerMode LayerModeFromString(const std::string& name);

struct Layer {
  std::string name;
  LayerMode mode = LayerMode::kAdditive;
  float weight = 1.0f;
  // Rig parameter groups the layer may touch ("mouth", "brows", ...: the rig file's groups);
  // empty means all.
  std::vector<std::string> groups;
  // Track names: a rig parameter ("jaw_open"), "au:12" (also "au:L12"), "emotion:happiness"
  // or "arkit:jawOpen"; the value scales that expression.
  std::vector<Track> tracks;
  // Keys that scale the weight over time (a layer fading in and out, speech that owns the
  // mouth only while it speaks); no keys: the weight is constant.
  Track weight_keys;

  bool operator==(const Layer&) const = default;
};

// Parke's "interpolation between key states": whole meshes of the head's topology at given
// times, blended into the base shape that the rig then deforms (key_states.h).
enum class StateEase { kLinear, kCubic };  // cubic: a smoothstep ease between consecutive states
struct KeyStateRef {
  double time = 0.0;
  std::string mesh;  // a mesh file, relative to the timeline or scene file's folder

  bool operator==(const KeyStateRef&) const = default;
};

struct Timeline {
  double duration = 0.0;  // seconds; sampling covers [0, duration]
  double fps = 30.0;      // the rate exports use unless told otherwise
  std::vector<Layer> layers;
  StateEase state_ease = StateEase::kLinear;
  std::vector<KeyStateRef> key_states;  // strictly increasing times; none: the rest mesh

  // Throws facies::Error naming the layer, track and key when a track is invalid, a weight is
  // not finite, the timing is outside CheckTiming's limits, or a track name repeats in a layer.
  void Validate(const std::string& where) const;
  // The latest key time of any track.
  double LastKeyTime() const;

  bool operator==(const Timeline&) const = default;
};

// Throws facies::Error naming `where` unless 0 <= duration <= limits::kMaxDurationSeconds and
// limits::kMinFps <= fps <= limits::kMaxFps: call it before making anything per frame.
void CheckTiming(double duration, double fps, const std::string& where);
// Throws facies::Error naming `where` unless |time| <= limits::kMaxDurationSeconds.
void CheckTime(double time, const std::string& where);

}  // namespace facies
