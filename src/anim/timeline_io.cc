#include "facies/anim/timeline_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/io/gltf.h"
#include "facies/core/limits.h"
#include "facies/rig/expressions.h"
#include "key_states_json.h"

namespace facies {

namespace {

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw Error(where + ": " + what);
}

}  // namespace

namespace {

using nlohmann::json;

// Exactly ARKit's 52 names in Live Link Face's column order (note JawRight before JawLeft and
// MouthRight before MouthLeft), PascalCase as the app writes them.
constexpr const char* kCsvShapes[52] = {"EyeBlinkLeft",
                                        "EyeLookDownLeft",
                                        "EyeLookInLeft",
                                        "EyeLookOutLeft",
                                        "EyeLookUpLeft",
                                        "EyeSquintLeft",
                                        "EyeWideLeft",
                                        "EyeBlinkRight",
                                        "EyeLookDownRight",
                                        "EyeLookInRight",
                                        "EyeLookOutRight",
                                        "EyeLookUpRight",
                                        "EyeSquintRight",
                                        "EyeWideRight",
                                        "JawForward",
                                        "JawRight",
                                        "JawLeft",
                                        "JawOpen",
                                        "MouthClose",
                                        "MouthFunnel",
                                        "MouthPucker",
                                        "MouthRight",
                                        "MouthLeft",
                                        "MouthSmileLeft",
                                        "MouthSmileRight",
                                        "MouthFrownLeft",
                                        "MouthFrownRight",
                                        "MouthDimpleLeft",
                                        "MouthDimpleRight",
                                        "MouthStretchLeft",
                                        "MouthStretchRight",
                                        "MouthRollLower",
                                        "MouthRollUpper",
                                        "MouthShrugLower",
                                        "MouthShrugUpper",
                                        "MouthPressLeft",
                                        "MouthPressRight",
                                        "MouthLowerDownLeft",
                                        "MouthLowerDownRight",
                                        "MouthUpperUpLeft",
                                        "MouthUpperUpRight",
                                        "BrowDownLeft",
                                        "BrowDownRight",
                                        "BrowInnerUp",
                                        "BrowOuterUpLeft",
                                        "BrowOuterUpRight",
                                        "CheekPuff",
                                        "CheekSquintLeft",
                                        "CheekSquintRight",
                                        "NoseSneerLeft",
                                        "NoseSneerRight",
                                        "TongueOut"};
constexpr const char* kCsvRotations[9] = {"HeadYaw",     "HeadPitch",     "HeadRoll",
                                          "LeftEyeYaw",  "LeftEyePitch",  "LeftEyeRoll",
                                          "RightEyeYaw", "RightEyePitch", "RightEyeRoll"};

// ARKit's order (facies::ArkitBlendshapeNames) index of the CSV's column s.
size_t CsvColumnToArkit(size_t s);

std::string ArkitName(const char* csv_name) {  // "EyeBlinkLeft" -> "eyeBlinkLeft"
  std::string name = csv_name;
  name[0] = static_cast<char>(std::tolower(name[0]));
  return name;
}

size_t CsvColumnToArkit(size_t s) {
  static const std::vector<size_t> map = [] {
    std::vector<size_t> m(52);
    const std::vector<std::string>& names = ArkitBlendshapeNames();
    for (size_t c = 0; c < 52; ++c) {
      m[c] = static_cast<size_t>(std::find(names.begin(), names.end(), ArkitName(kCsvShapes[c])) -
                                 names.begin());
    }
    return m;
  }();
  return map[s];
}

json KeyToJson(const Key& key) {
  json out = {{"t", key.time}, {"v", key.value}};
  if (key.interpolation != KeyInterpolation::kLinear) out["interp"] = ToString(key.interpolation);
  if (!std::isnan(key.out_tangent)) out["out_tangent"] = key.out_tangent;
  if (!std::isnan(key.in_tangent)) out["in_tangent"] = key.in_tangent;
  if (key.interpolation == KeyInterpolation::kBezier)
    out["bezier"] = {key.bezier[0], key.bezier[1], key.bezier[2], key.bezier[3]};
  return out;
}

Key KeyFromJson(const internal::Field& j) {
  j.Object("{\"t\": seconds, \"v\": value, ...}");
  Key key;
  key.time = j.Number("t");
  key.value = j.Float("v");
  if (const auto interp = j.Find("interp")) {
    const std::string name = interp->AsString();
    try {
      key.interpolation = KeyInterpolationFromString(name);
    } catch (const Error& e) {
      interp->Fail(e.what());
    }
  }
  if (j.Has("out_tangent")) key.out_tangent = j.Float("out_tangent");
  if (j.Has("in_tangent")) key.in_tangent = j.Float("in_tangent");
  if (const auto b = j.Find("bezier")) {
    const std::vector<internal::Field> handles = b->Elements("[x1, y1, x2, y2]", 4);
    for (int i = 0; i < 4; ++i) key.bezier[i] = handles[i].AsFloat();
  }
  return key;
}

}  // namespace

void internal::ReadKeyStates(const Field& root, Timeline* timeline) {
  const std::optional<Field> states = root.Find("key_states");
  if (!states) return;
  states->Object(
      "{\"ease\": \"linear\" | \"cubic\", \"keys\": [{\"t\": seconds, \"mesh\": file}, ...]}");
  timeline->state_ease = StateEase::kLinear;
  if (const auto ease = states->Find("ease")) {
    timeline->state_ease =
        ease->AsEnum<StateEase>({{"linear", StateEase::kLinear}, {"cubic", StateEase::kCubic}});
  }
  const Field keys = states->Get("keys", "[{\"t\": seconds, \"mesh\": file}, ...]");
  for (const Field& key : keys.Elements("[{\"t\": seconds, \"mesh\": file}, ...]")) {
    key.Object("{\"t\": seconds, \"mesh\": file}");
    const double time = key.Number("t");
    timeline->key_states.push_back({time, key.String("mesh", std::nullopt, "a file name")});
  }
}

std::string TimelineToJson(const Timeline& timeline) {
  json root = {{"facies_timeline", kTimelineVersion},
               {"duration", timeline.duration},
               {"fps", timeline.fps}};
  json layers = json::array();
  for (const Layer& layer : timeline.layers) {
    json tracks = json::array();
    for (const Track& track : layer.tracks) {
      json keys = json::array();
      for (const Key& key : track.keys) keys.push_back(KeyToJson(key));
      tracks.push_back({{"name", track.name}, {"keys", std::move(keys)}});
    }
    json out = {{"name", layer.name},
                {"mode", ToString(layer.mode)},
                {"weight", layer.weight},
                {"tracks", std::move(tracks)}};
    if (!layer.groups.empty()) out["groups"] = layer.groups;
    if (!layer.weight_keys.keys.empty()) {
      json keys = json::array();
      for (const Key& key : layer.weight_keys.keys) keys.push_back(KeyToJson(key));
      out["weight_keys"] = std::move(keys);
    }
    layers.push_back(std::move(out));
  }
  root["layers"] = std::move(layers);
  if (!timeline.key_states.empty()) {
    json states = json::array();
    for (const KeyStateRef& ref : timeline.key_states)
      states.push_back({{"t", ref.time}, {"mesh", ref.mesh}});
    root["key_states"] = {{"ease", timeline.state_ease == StateEase::kCubic ? "cubic" : "linear"},
                          {"keys", states}};
  }
  return root.dump(1) + "\n";
}

Timeline TimelineFromJson(std::string_view text, std::string_view source_view) {
  using internal::Field;
  using internal::Range;
  const std::string source(source_view);
  const json document = internal::ParseJson(text, source);
  const Field root(document, source);
  if (!root.Has("facies_timeline"))
    Fail(source, "expected a facies timeline ({\"facies_timeline\": 1, ...})");
  root.Get("facies_timeline").AsVersion(kTimelineVersion);
  Timeline timeline;
  timeline.duration =
      root.Number("duration", Range::Closed(0.0, limits::kMaxDurationSeconds), {}, "seconds");
  if (root.Has("fps"))
    timeline.fps = root.Number("fps", Range::Closed(limits::kMinFps, limits::kMaxFps));
  const Field layers = root.Get("layers", "an array of layers");
  for (const Field& j : layers.Elements("an array of layers")) {
    j.Object();
    Layer layer;
    if (j.Has("name")) layer.name = j.String("name");
    if (const auto mode = j.Find("mode")) {
      const std::string name = mode->AsString();
      try {
        layer.mode = LayerModeFromString(name);
      } catch (const Error& e) {
        mode->Fail(e.what());
      }
    }
    if (j.Has("weight")) layer.weight = j.Float("weight");
    if (const auto keys = j.Find("weight_keys")) {
      for (const Field& key : keys->Elements("an array of keys"))
        layer.weight_keys.keys.push_back(KeyFromJson(key));
    }
    if (const auto groups = j.Find("groups"))
      layer.groups = groups->AsStrings("an array of group names");
    const Field tracks = j.Get("tracks", "an array of tracks");
    for (const Field& jt : tracks.Elements("an array of tracks")) {
      Track track;
      track.name = jt.Object().String("name");
      const Field named = jt.Noted("'" + Excerpt(track.name) + "'");
      for (const Field& key : named.Get("keys", "an array of keys").Elements("an array of keys"))
        track.keys.push_back(KeyFromJson(key));
      layer.tracks.push_back(std::move(track));
    }
    timeline.layers.push_back(std::move(layer));
  }
  internal::ReadKeyStates(root, &timeline);
  timeline.Validate(source);
  return timeline;
}

void WriteTimeline(const Timeline& timeline, const std::filesystem::path& path) {
  timeline.Validate(path.string());
  WriteFileAtomically(path, TimelineToJson(timeline));
}

Timeline ReadTimeline(const std::filesystem::path& path) {
  return TimelineFromJson(ReadFileToString(path), path.string());
}

std::string ArkitCsvToString(const std::vector<std::array<float, 52>>& frames, double fps) {
  std::string out = ArkitCsvHeader() + "\n";
  char buffer[64];
  for (size_t f = 0; f < frames.size(); ++f) {
    const double t = static_cast<double>(f) / fps;
    const long whole = static_cast<long>(std::floor(t + 1e-9));
    const double frame60 = (t - static_cast<double>(whole)) * 60.0;  // the app's 60 fps frames
    std::snprintf(buffer, sizeof(buffer), "%02ld:%02ld:%02ld:%06.3f,52", whole / 3600,
                  (whole / 60) % 60, whole % 60, std::max(0.0, frame60));
    out += buffer;
    for (size_t s = 0; s < 52; ++s) {
      // The index in ARKit's order of the CSV's s-th column.
      out += ',';
      const auto result =
          std::to_chars(buffer, buffer + sizeof(buffer), frames[f][CsvColumnToArkit(s)]);
      out.append(buffer, result.ptr);
    }
    for (int r = 0; r < 9; ++r) out += ",0";
    out += '\n';
  }
  return out;
}

Timeline TimelineFromGltf(const std::filesystem::path& path) {
  const GltfScene scene = ReadGltf(path);
  if (scene.animations.empty()) Fail(path.string(), "the file has no morph-weight animation");
  const MorphAnimation& animation = scene.animations.front();
  const std::vector<std::string>& arkit = ArkitBlendshapeNames();
  Layer layer{
      animation.name.empty() ? "gltf" : animation.name, LayerMode::kAdditive, 1.0f, {}, {}, {}};
  for (size_t t = 0; t < scene.mesh.morph_targets.size(); ++t) {
    std::string name = scene.mesh.morph_targets[t].name;
    float sign = 1.0f;
    if (std::find(arkit.begin(), arkit.end(), name) != arkit.end()) {
      name = "arkit:" + name;
    } else if (name.size() > 4 && name.ends_with("_min")) {
      name = name.substr(0, name.size() - 4);
      sign = -1.0f;
    }
    auto track = std::find_if(layer.tracks.begin(), layer.tracks.end(),
                              [&](const Track& tr) { return tr.name == name; });
    const bool merge = track != layer.tracks.end();
    std::vector<Key> keys;
    for (size_t k = 0; k < animation.times.size(); ++k) {
      Key key;
      key.time = animation.times[k];
      key.value =
          sign * animation.weights(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(t));
      key.interpolation = animation.interpolation == Interpolation::kStep ? KeyInterpolation::kStep
                          : animation.interpolation == Interpolation::kLinear
                              ? KeyInterpolation::kLinear
                              : KeyInterpolation::kCubic;
      if (animation.interpolation == Interpolation::kCubicSpline) {
        key.in_tangent = sign * animation.in_tangents(static_cast<Eigen::Index>(k),
                                                      static_cast<Eigen::Index>(t));
        key.out_tangent = sign * animation.out_tangents(static_cast<Eigen::Index>(k),
                                                        static_cast<Eigen::Index>(t));
      }
      keys.push_back(key);
    }
    if (merge) {
      // A parameter's positive and negative targets: their weights are never both non-zero.
      for (size_t k = 0; k < keys.size(); ++k) track->keys[k].value += keys[k].value;
    } else {
      layer.tracks.push_back({name, std::move(keys)});
    }
  }
  Timeline timeline;
  timeline.duration = animation.times.empty() ? 0.0 : animation.times.back();
  if (animation.times.size() > 1)
    timeline.fps = std::round(1.0 / (animation.times[1] - animation.times[0]));
  timeline.layers.push_back(std::move(layer));
  timeline.Validate(path.string());
  return timeline;
}

const std::string& ArkitCsvHeader() {
  static const std::string header = [] {
    std::string h = "Timecode,BlendShapeCount";
    for (const char* name : kCsvShapes) h += std::string(",") + name;
    for (const char* name : kCsvRotations) h += std::string(",") + name;
    return h;
  }();
  return header;
}

Timeline ArkitCsvFromString(std::string_view text, std::string_view source_view) {
  const std::string source(source_view);
  if (text.empty()) Fail(source, "the file is empty");
  // Counted before anything is reserved: each row becomes 52 keys.
  const auto rows = std::count(text.begin(), text.end(), '\n');
  if (rows > limits::kMaxTakeRows) {
    Fail(source, "has " + std::to_string(rows) + " rows, more than the " +
                     std::to_string(limits::kMaxTakeRows) +
                     " facies reads in one take (an hour at 60 fps); split the take");
  }
  std::vector<std::string_view> lines;
  for (size_t start = 0; start < text.size();) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = end + 1;
  }
  auto split = [](std::string_view line) {
    std::vector<std::string_view> cells;
    size_t start = 0;
    for (;;) {
      const size_t comma = line.find(',', start);
      cells.push_back(line.substr(
          start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
      if (comma == std::string_view::npos) return cells;
      start = comma + 1;
    }
  };
  const std::vector<std::string_view> header = split(lines[0]);
  // The header must be Live Link Face's, in its order ("BlendshapeCount" is accepted too).
  const std::vector<std::string_view> expected = split(ArkitCsvHeader());
  for (size_t c = 0; c < expected.size(); ++c) {
    const std::string_view got = c < header.size() ? header[c] : std::string_view();
    const bool ok = got == expected[c] || (c == 1 && got == "BlendshapeCount");
    if (!ok) {
      Fail(source + ":1", "column " + std::to_string(c + 1) + " is '" + Excerpt(got) +
                              "', expected '" + std::string(expected[c]) +
                              "' (Live Link Face's header)");
    }
  }
  Timeline timeline;
  Layer layer;
  layer.name = "arkit";
  layer.mode = LayerMode::kAdditive;
  for (const char* name : kCsvShapes) layer.tracks.push_back({"arkit:" + ArkitName(name), {}});
  double first_time = -1.0;
  for (size_t row = 1; row < lines.size(); ++row) {
    if (lines[row].empty()) continue;
    const std::string where = source + ":" + std::to_string(row + 1);
    const std::vector<std::string_view> cells = split(lines[row]);
    if (cells.size() != expected.size()) {
      Fail(where,
           std::to_string(cells.size()) + " columns, expected " + std::to_string(expected.size()));
    }
    // Timecode HH:MM:SS:FF.mmm: frame FF and its fraction at the take's rate, which the file
    // does not state; Live Link Face records at 60 fps.
    int hh = 0, mm = 0, ss = 0;
    double ff = 0.0;
    const std::string timecode(cells[0]);
    if (timecode.size() > 32 ||
        std::sscanf(timecode.c_str(), "%3d:%2d:%2d:%lf", &hh, &mm, &ss, &ff) != 4 || hh < 0 ||
        mm < 0 || mm > 59 || ss < 0 || ss > 59 || !(ff >= 0 && ff < 1000)) {
      Fail(where, "timecode '" + Excerpt(timecode) + "': expected HH:MM:SS:FF.mmm");
    }
    const double time = hh * 3600.0 + mm * 60.0 + ss + ff / 60.0;
    if (first_time >= 0) CheckTime(time - first_time, where + ": timecode");
    if (first_time < 0) first_time = time;
    for (size_t s = 0; s < 52; ++s) {
      float value = 0.0f;
      const std::string_view cell = cells[2 + s];
      const auto result = std::from_chars(cell.data(), cell.data() + cell.size(), value);
      if (result.ec != std::errc() || result.ptr != cell.data() + cell.size() ||
          !std::isfinite(value)) {
        Fail(where,
             std::string(kCsvShapes[s]) + ": expected a number, got '" + Excerpt(cell) + "'");
      }
      if (value < -1e-6f || value > 1.0f + 1e-6f) {
        Fail(where, std::string(kCsvShapes[s]) + ": " + Excerpt(cell) + " is outside [0, 1]");
      }
      Track& track = layer.tracks[s];
      const double t = time - first_time;
      if (!track.keys.empty() && !(t > track.keys.back().time)) {
        Fail(where, "timecode " + timecode + " is not after the previous row's");
      }
      Key key;
      key.time = t;
      key.value = value;
      track.keys.push_back(key);
    }
    for (size_t r = 0; r < 9; ++r) {
      float value = 0.0f;
      const std::string_view cell = cells[54 + r];
      const auto result = std::from_chars(cell.data(), cell.data() + cell.size(), value);
      if (result.ec != std::errc() || result.ptr != cell.data() + cell.size() ||
          !std::isfinite(value)) {
        Fail(where,
             std::string(kCsvRotations[r]) + ": expected a number, got '" + Excerpt(cell) + "'");
      }
    }
  }
  if (layer.tracks[0].keys.empty()) Fail(source, "no rows after the header");
  timeline.duration = layer.tracks[0].keys.back().time;
  timeline.fps = 60.0;
  timeline.layers.push_back(std::move(layer));
  return timeline;
}

Timeline ReadArkitCsv(const std::filesystem::path& path) {
  return ArkitCsvFromString(ReadFileToString(path), path.string());
}

}  // namespace facies
