#include "facies/anim/scene.h"

#include <nlohmann/json.hpp>

#include "facies/anim/life.h"
#include "facies/anim/timeline_io.h"
#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/limits.h"
#include "key_states_json.h"

namespace facies {
namespace {

using nlohmann::json;

using internal::Field;
using internal::Range;

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw Error(where + ": " + what);
}

// A seed: a whole number >= 0 as written (a negative or fractional one would be undefined as an
// unsigned integer).
uint64_t Seed(const Field& object, uint64_t fallback) {
  const std::optional<Field> seed = object.Find("seed");
  return seed ? seed->AsUnsigned() : fallback;
}

// A procedural layer's setting: absent or false is off; true or an object is on.
std::optional<Field> Switched(const Field& root, const char* key) {
  std::optional<Field> value = root.Find(key);
  if (!value || (value->IsBool() && !value->AsBool())) return std::nullopt;
  return value;
}

}  // namespace

Timeline SceneFromJson(std::string_view text, std::string_view source_view) {
  const std::string source(source_view);
  const json document = internal::ParseJson(text, source);
  const Field root(document, source);
  if (!root.Has("facies_scene")) Fail(source, "expected a scene ({\"facies_scene\": 1, ...})");
  root.Get("facies_scene").AsVersion(kSceneVersion);
  Timeline timeline;
  // Checked before anything is made per frame.
  timeline.duration =
      root.Number("duration", Range::OpenClosed(0.0, limits::kMaxDurationSeconds), {}, "seconds");
  timeline.fps = root.Number("fps", Range::Closed(limits::kMinFps, limits::kMaxFps), 30.0);

  // "keys": {"track": [[t, v], [t, v, "interpolation"], ...]}
  if (const auto keys = root.Find("keys")) {
    Layer layer{"keys", LayerMode::kAdditive, 1.0f, {}, {}, {}};
    for (const auto& [name, list] : keys->Members("{track: [[time, value], ...]}")) {
      Track track{name, {}};
      for (const Field& entry : list.Elements("[[time, value], ...]")) {
        if (!entry.IsArray() || entry.Size() < 2 || entry.Size() > 3)
          entry.Expected("[time, value] or [time, value, interpolation]");
        const double time = entry.At(0).AsNumber();
        const float value = entry.At(1).AsFloat();
        KeyInterpolation interpolation = KeyInterpolation::kCubic;
        if (entry.Size() == 3) {
          const Field how = entry.At(2);
          const std::string name = how.AsString("an interpolation name");
          try {
            interpolation = KeyInterpolationFromString(name);
          } catch (const Error& e) {
            how.Fail(e.what());
          }
        }
        track.keys.push_back(MakeKey(time, value, interpolation));
      }
      layer.tracks.push_back(std::move(track));
    }
    timeline.layers.push_back(std::move(layer));
  }

  // "emotions": [{"emotion": "surprise", "start": 1, "end": 2.5, "intensity": 1, "ramp": 0.3}]:
  // eased in over `ramp` seconds from start, held, eased out to end.
  if (const auto emotions = root.Find("emotions")) {
    Layer layer{"emotions", LayerMode::kAdditive, 1.0f, {}, {}, {}};
    for (const Field& e : emotions->Elements()) {
      e.Object();
      const std::string name = "emotion:" + e.String("emotion", std::nullopt, "an emotion's name");
      const double start = e.Number("start", Range::Any(), {}, "seconds");
      const double end = e.Number("end", Range::Any(), {}, "seconds");
      const double ramp = e.Number("ramp", Range::Any(), 0.3, "seconds");
      const float intensity = static_cast<float>(e.Number("intensity", Range::Any(), 1.0));
      CheckTime(start, e.Where() + ": start");
      CheckTime(end, e.Where() + ": end");
      if (!(end > start)) e.Get("end").Fail("must be after start");
      const double r = std::min(ramp, 0.5 * (end - start));
      auto it = std::find_if(layer.tracks.begin(), layer.tracks.end(),
                             [&](const Track& t) { return t.name == name; });
      if (it == layer.tracks.end()) {
        layer.tracks.push_back({name, {}});
        it = layer.tracks.end() - 1;
      }
      if (!it->keys.empty() && !(start > it->keys.back().time))
        e.Get("start").Fail("overlaps the previous " + name);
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
  LifeOptions life = LifeOptions::Still();
  if (const auto b = Switched(root, "blinks")) {
    BlinkOptions& options = life.blinks.emplace();
    if (b->IsObject()) {
      options.seed = Seed(*b, 1);
      options.mean_interval = b->Number("mean_interval", Range::Any(), options.mean_interval);
    } else if (!b->IsBool()) {
      b->Expected("true, false or {\"seed\": N, \"mean_interval\": seconds}");
    }
  }
  if (const auto s = Switched(root, "saccades")) {
    SaccadeOptions& options = life.saccades.emplace();
    if (s->IsObject())
      options.seed = Seed(*s, 2);
    else if (!s->IsBool())
      s->Expected("true, false or {\"seed\": N}");
  }
  if (const auto i = Switched(root, "idle")) {
    IdleOptions& options = life.idle.emplace();
    if (i->IsObject()) {
      options.seed = Seed(*i, 3);
      options.amplitude =
          static_cast<float>(i->Number("amplitude", Range::Any(), options.amplitude));
    } else if (!i->IsBool()) {
      i->Expected("true, false or {\"seed\": N, \"amplitude\": 0..1}");
    }
  }
  Layer layer = MakeLifeLayer(timeline.duration, life);
  if (!layer.tracks.empty()) timeline.layers.push_back(std::move(layer));
  internal::ReadKeyStates(root, &timeline);
  timeline.Validate(source);
  return timeline;
}

Timeline ReadScene(const std::filesystem::path& path) {
  return SceneFromJson(ReadFileToString(path), path.string());
}

Timeline ReadSceneOrTimeline(const std::filesystem::path& path) {
  const std::string text = ReadFileToString(path);
  const json root = internal::ParseJson(text, path.string());
  if (root.is_object() && root.contains("facies_timeline"))
    return TimelineFromJson(text, path.string());
  return SceneFromJson(text, path.string());
}

std::filesystem::path AnimationFolder(const std::filesystem::path& path) {
  return path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
}

}  // namespace facies
