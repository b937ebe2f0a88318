#include "facies/anim/scene.h"

#include <nlohmann/json.hpp>

#include "facies/anim/procedural.h"
#include "facies/anim/timeline_io.h"
#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/json_text.h"
#include "json_fields.h"

namespace facies {
namespace {

using nlohmann::json;

using internal::Fail;
using internal::Number;
using internal::NumberIn;

// A seed: a whole number >= 0 as written (a negative or fractional one would be undefined as an
// unsigned integer).
uint64_t Seed(const json& object, const std::string& where, uint64_t fallback) {
  const auto it = object.find("seed");
  if (it == object.end()) return fallback;
  if (!it->is_number_unsigned()) {
    Fail(where, "seed: expected a whole number >= 0, got " + Excerpt(it->dump()));
  }
  return it->get<uint64_t>();
}

}  // namespace

Timeline SceneFromJson(std::string_view text, std::string_view source_view) {
  const std::string source(source_view);
  CheckJsonNesting(text, source);
  const json root = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded()) Fail(source, "not valid JSON");
  if (!root.is_object() || !root.contains("facies_scene"))
    Fail(source, "expected a scene ({\"facies_scene\": 1, ...})");
  if (!root["facies_scene"].is_number_integer() ||
      root["facies_scene"].get<int>() != kSceneVersion) {
    Fail(source, "facies_scene: version " + root["facies_scene"].dump() +
                     " is not one this facies reads (1)");
  }
  Timeline timeline;
  // Checked before anything is made per frame.
  timeline.duration = NumberIn(root, "duration", source, 0.0, limits::kMaxDurationSeconds);
  timeline.fps = NumberIn(root, "fps", source, limits::kMinFps, limits::kMaxFps, 30.0);
  if (!(timeline.duration > 0)) Fail(source, "duration: must be positive");

  // "keys": {"track": [[t, v], [t, v, "interpolation"], ...]}
  if (root.contains("keys")) {
    const json& keys = root["keys"];
    if (!keys.is_object()) Fail(source, "keys: expected {track: [[time, value], ...]}");
    Layer layer{"keys", LayerMode::kAdditive, 1.0f, {}, {}, {}};
    for (const auto& [name, list] : keys.items()) {
      const std::string where = source + ": keys." + name;
      if (!list.is_array()) Fail(where, "expected [[time, value], ...]");
      Track track{name, {}};
      for (size_t k = 0; k < list.size(); ++k) {
        const json& entry = list[k];
        const std::string at = where + "[" + std::to_string(k) + "]";
        if (!entry.is_array() || entry.size() < 2 || entry.size() > 3 || !entry[0].is_number() ||
            !entry[1].is_number()) {
          Fail(at, "expected [time, value] or [time, value, interpolation]");
        }
        KeyInterpolation interpolation = KeyInterpolation::kCubic;
        if (entry.size() == 3) {
          if (!entry[2].is_string()) Fail(at, "the interpolation must be a string");
          try {
            interpolation = KeyInterpolationFromString(entry[2].get<std::string>());
          } catch (const Error& e) {
            Fail(at, e.what());
          }
        }
        track.keys.push_back(MakeKey(entry[0].get<double>(), entry[1].get<float>(), interpolation));
      }
      layer.tracks.push_back(std::move(track));
    }
    timeline.layers.push_back(std::move(layer));
  }

  // "emotions": [{"emotion": "surprise", "start": 1, "end": 2.5, "intensity": 1, "ramp": 0.3}]:
  // eased in over `ramp` seconds from start, held, eased out to end.
  if (root.contains("emotions")) {
    const json& emotions = root["emotions"];
    if (!emotions.is_array()) Fail(source, "emotions: expected an array");
    Layer layer{"emotions", LayerMode::kAdditive, 1.0f, {}, {}, {}};
    for (size_t i = 0; i < emotions.size(); ++i) {
      const json& e = emotions[i];
      const std::string where = source + ": emotions[" + std::to_string(i) + "]";
      if (!e.is_object() || !e.contains("emotion") || !e["emotion"].is_string())
        Fail(where, "emotion: expected a name");
      const std::string name = "emotion:" + e["emotion"].get<std::string>();
      const double start = Number(e, "start", where), end = Number(e, "end", where);
      const double ramp = Number(e, "ramp", where, 0.3);
      const float intensity = static_cast<float>(Number(e, "intensity", where, 1.0));
      CheckTime(start, where + ": start");
      CheckTime(end, where + ": end");
      if (!(end > start)) Fail(where, "end: must be after start");
      const double r = std::min(ramp, 0.5 * (end - start));
      auto it = std::find_if(layer.tracks.begin(), layer.tracks.end(),
                             [&](const Track& t) { return t.name == name; });
      if (it == layer.tracks.end()) {
        layer.tracks.push_back({name, {}});
        it = layer.tracks.end() - 1;
      }
      if (!it->keys.empty() && !(start > it->keys.back().time))
        Fail(where, "start: overlaps the previous " + name);
      it->keys.push_back(MakeKey(start, 0.0f, KeyInterpolation::kBezier));
      it->keys.push_back(MakeKey(start + r, intensity, KeyInterpolation::kLinear));
      // A segment shorter than two ramps peaks once instead of holding.
      if (end - r > start + r)
        it->keys.push_back(MakeKey(end - r, intensity, KeyInterpolation::kBezier));
      else
        it->keys.back().interpolation = KeyInterpolation::kBezier;
      it->keys.push_back(MakeKey(end, 0.0f, KeyInterpolation::kLinear));
    }
    timeline.layers.push_back(std::move(layer));
  }

  // "blinks": true | {"seed": 7, "mean_interval": 3.5}; "saccades": true | {"seed": 3}.
  Layer life{"life", LayerMode::kAdditive, 1.0f, {}, {}, {}};
  if (root.contains("blinks") && !(root["blinks"].is_boolean() && !root["blinks"].get<bool>())) {
    const json& b = root["blinks"];
    BlinkOptions options;
    if (b.is_object()) {
      options.seed = Seed(b, source + ": blinks", 1);
      options.mean_interval =
          Number(b, "mean_interval", source + ": blinks", options.mean_interval);
    } else if (!b.is_boolean()) {
      Fail(source, "blinks: expected true, false or {\"seed\": N, \"mean_interval\": seconds}");
    }
    life.tracks.push_back(MakeBlinkTrack(timeline.duration, options));
  }
  if (root.contains("saccades") &&
      !(root["saccades"].is_boolean() && !root["saccades"].get<bool>())) {
    const json& s = root["saccades"];
    SaccadeOptions options;
    if (s.is_object())
      options.seed = Seed(s, source + ": saccades", 2);
    else if (!s.is_boolean())
      Fail(source, "saccades: expected true, false or {\"seed\": N}");
    for (Track& track : MakeSaccadeTracks(timeline.duration, options))
      life.tracks.push_back(std::move(track));
  }
  if (root.contains("idle") && !(root["idle"].is_boolean() && !root["idle"].get<bool>())) {
    const json& i = root["idle"];
    IdleOptions options;
    if (i.is_object()) {
      options.seed = Seed(i, source + ": idle", 3);
      options.amplitude =
          static_cast<float>(Number(i, "amplitude", source + ": idle", options.amplitude));
    } else if (!i.is_boolean()) {
      Fail(source, "idle: expected true, false or {\"seed\": N, \"amplitude\": 0..1}");
    }
    for (Track& track : MakeIdleHeadTracks(timeline.duration, options))
      life.tracks.push_back(std::move(track));
  }
  if (!life.tracks.empty()) timeline.layers.push_back(std::move(life));
  ReadKeyStates(root, source, &timeline);
  timeline.Validate(source);
  return timeline;
}

Timeline ReadScene(const std::filesystem::path& path) {
  return SceneFromJson(ReadFileToString(path), path.string());
}

Timeline ReadSceneOrTimeline(const std::filesystem::path& path) {
  const std::string text = ReadFileToString(path);
  CheckJsonNesting(text, path.string());
  const json root = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (root.is_object() && root.contains("facies_timeline"))
    return TimelineFromJson(text, path.string());
  return SceneFromJson(text, path.string());
}

std::filesystem::path AnimationFolder(const std::filesystem::path& path) {
  return path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
}

}  // namespace facies
