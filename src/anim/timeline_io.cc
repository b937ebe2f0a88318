#include "facies/anim/timeline_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/io/gltf.h"
#include "facies/core/json_text.h"
#include "facies/core/limits.h"
#include "facies/rig/expressions.h"
#include "json_fields.h"

namespace facies {

using internal::Fail;
using internal::Number;
using internal::NumberIn;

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

Key KeyFromJson(const json& j, const std::string& where) {
  if (!j.is_object()) Fail(where, "expected {\"t\": seconds, \"v\": value, ...}");
  Key key;
  key.time = Number(j, "t", where);
  key.value = static_cast<float>(Number(j, "v", where));
  if (j.contains("interp")) {
    if (!j["interp"].is_string()) Fail(where, "interp: expected a string");
    try {
      key.interpolation = KeyInterpolationFromString(j["interp"].get<std::string>());
    } catch (const Error& e) {
      Fail(where, std::string("interp: ") + e.what());
    }
  }
  if (j.contains("out_tangent"))
    key.out_tangent = static_cast<float>(Number(j, "out_tangent", where));
  if (j.contains("in_tangent")) key.in_tangent = static_cast<float>(Number(j, "in_tangent", where));
  if (j.contains("bezier")) {
    const json& b = j["bezier"];
    if (!b.is_array() || b.size() != 4) Fail(where, "bezier: expected [x1, y1, x2, y2]");
    for (int i = 0; i < 4; ++i) {
      if (!b[i].is_number()) Fail(where, "bezier: expected [x1, y1, x2, y2]");
      key.bezier[i] = b[i].get<float>();
    }
  }
  return key;
}

}  // namespace

void ReadKeyStates(const json& root, const std::string& source, Timeline* timeline) {
  if (!root.contains("key_states")) return;
  const json& states = root["key_states"];
  const std::string where = source + ": key_states";
  if (!states.is_object() || !states.contains("keys") || !states["keys"].is_array()) {
    Fail(where,
         "expected {\"ease\": \"linear\" | \"cubic\", \"keys\": [{\"t\": seconds, \"mesh\": file}, "
         "...]}");
  }
  const std::string ease = states.value("ease", "linear");
  if (ease != "linear" && ease != "cubic")
    Fail(where, "ease: expected linear or cubic, got '" + ease + "'");
  timeline->state_ease = ease == "cubic" ? StateEase::kCubic : StateEase::kLinear;
  for (size_t k = 0; k < states["keys"].size(); ++k) {
    const json& key = states["keys"][k];
    const std::string at = where + ".keys[" + std::to_string(k) + "]";
    if (!key.is_object() || !key.contains("mesh") || !key["mesh"].is_string())
      Fail(at, "mesh: expected a file name");
    timeline->key_states.push_back({Number(key, "t", at), key["mesh"].get<std::string>()});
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
  const std::string source(source_view);
  json::parser_callback_t no_callback = nullptr;
  CheckJsonNesting(text, source);
  json root = json::parse(text.begin(), text.end(), no_callback, /*allow_exceptions=*/false);
  if (root.is_discarded()) Fail(source, "not valid JSON");
  if (!root.is_object() || !root.contains("facies_timeline"))
    Fail(source, "expected a facies timeline ({\"facies_timeline\": 1, ...})");
  const json& version = root["facies_timeline"];
  if (!version.is_number_integer() || version.get<int>() > kTimelineVersion ||
      version.get<int>() < 1) {
    Fail(source,
         "facies_timeline: version " + version.dump() + " is not one this facies reads (1)");
  }
  Timeline timeline;
  timeline.duration = NumberIn(root, "duration", source, 0.0, limits::kMaxDurationSeconds);
  if (root.contains("fps"))
    timeline.fps = NumberIn(root, "fps", source, limits::kMinFps, limits::kMaxFps);
  const auto layers = root.find("layers");
  if (layers == root.end() || !layers->is_array()) Fail(source, "layers: expected an array");
  for (size_t l = 0; l < layers->size(); ++l) {
    const json& j = (*layers)[l];
    const std::string where = source + ": layers[" + std::to_string(l) + "]";
    if (!j.is_object()) Fail(where, "expected an object");
    Layer layer;
    if (j.contains("name")) {
      if (!j["name"].is_string()) Fail(where, "name: expected a string");
      layer.name = j["name"].get<std::string>();
    }
    if (j.contains("mode")) {
      if (!j["mode"].is_string()) Fail(where, "mode: expected a string");
      try {
        layer.mode = LayerModeFromString(j["mode"].get<std::string>());
      } catch (const Error& e) {
        Fail(where, std::string("mode: ") + e.what());
      }
    }
    if (j.contains("weight")) layer.weight = static_cast<float>(Number(j, "weight", where));
    if (j.contains("weight_keys")) {
      const json& keys = j["weight_keys"];
      if (!keys.is_array()) Fail(where, "weight_keys: expected an array of keys");
      for (size_t k = 0; k < keys.size(); ++k) {
        layer.weight_keys.keys.push_back(
            KeyFromJson(keys[k], where + ".weight_keys[" + std::to_string(k) + "]"));
      }
    }
    if (j.contains("groups")) {
      if (!j["groups"].is_array()) Fail(where, "groups: expected an array of group names");
      for (const json& g : j["groups"]) {
        if (!g.is_string()) Fail(where, "groups: expected an array of group names");
        layer.groups.push_back(g.get<std::string>());
      }
    }
    const auto tracks = j.find("tracks");
    if (tracks == j.end() || !tracks->is_array()) Fail(where, "tracks: expected an array");
    for (size_t t = 0; t < tracks->size(); ++t) {
      const json& jt = (*tracks)[t];
      const std::string track_where = where + ".tracks[" + std::to_string(t) + "]";
      if (!jt.is_object() || !jt.contains("name") || !jt["name"].is_string())
        Fail(track_where, "name: expected a string");
      Track track;
      track.name = jt["name"].get<std::string>();
      const auto keys = jt.find("keys");
      if (keys == jt.end() || !keys->is_array())
        Fail(track_where + " ('" + track.name + "')", "keys: expected an array");
      for (size_t k = 0; k < keys->size(); ++k) {
        track.keys.push_back(KeyFromJson(
            (*keys)[k], track_where + " ('" + track.name + "').keys[" + std::to_string(k) + "]"));
      }
      layer.tracks.push_back(std::move(track));
    }
    timeline.layers.push_back(std::move(layer));
  }
  ReadKeyStates(root, source, &timeline);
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
