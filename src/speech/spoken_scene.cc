#include "facies/speech/spoken_scene.h"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "facies/anim/scene.h"
#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/json_text.h"
#include "facies/core/limits.h"
#include "facies/speech/speak.h"

namespace facies {
namespace {

using nlohmann::json;

constexpr double kRamp = 0.08;  // s: the speech layer's fade in and out around a line

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw Error(where + ": " + what);
}

}  // namespace

std::vector<SceneLine> ParseSceneLines(std::string_view text, std::string_view source_view) {
  const std::string source(source_view);
  CheckJsonNesting(text, source);
  const json root = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded() || !root.is_object() || !root.contains("say")) return {};
  const json& say = root["say"];
  if (!say.is_array()) Fail(source, "say: expected [{\"text\": ..., \"start\": seconds}, ...]");
  std::vector<SceneLine> lines;
  size_t total_text = 0;
  for (size_t i = 0; i < say.size(); ++i) {
    const json& j = say[i];
    const std::string where = source + ": say[" + std::to_string(i) + "]";
    if (!j.is_object()) Fail(where, "expected {\"text\": ..., \"start\": seconds}");
    SceneLine line;
    if (!j.contains("text") || !j["text"].is_string()) Fail(where, "text: expected a string");
    line.text = j["text"].get<std::string>();
    total_text += line.text.size();
    if (total_text > limits::kMaxSpeechTextBytes) {
      Fail(where, "text: the scene's lines add up to more than the " +
                      std::to_string(limits::kMaxSpeechTextBytes) + " bytes facies speaks at once");
    }
    if (j.contains("start")) {
      const json& start = j["start"];
      const double max = limits::kMaxDurationSeconds;
      line.start = start.is_number() ? start.get<double>() : -1.0;
      if (!(line.start >= 0 && line.start <= max)) {
        Fail(where, "start: expected seconds in 0.." + FormatNumber(max) + ", got " +
                        Excerpt(start.dump()));
      }
    }
    if (j.contains("voice")) {
      if (!j["voice"].is_string()) Fail(where, "voice: expected a name (facies voices)");
      line.synthesis.voice = j["voice"].get<std::string>();
    }
    for (const auto& [field, value] :
         {std::pair{"rate", &line.synthesis.rate}, std::pair{"pitch", &line.synthesis.pitch}}) {
      if (!j.contains(field)) continue;
      if (!j[field].is_number_integer()) Fail(where, std::string(field) + ": expected an integer");
      *value = j[field].get<int>();
    }
    try {
      line.synthesis.Check();
    } catch (const Error& e) {
      Fail(where, e.what());
    }
    lines.push_back(std::move(line));
  }
  return lines;
}

Audio SpeakLines(const std::vector<SceneLine>& lines, const Rig& rig, Timeline* timeline,
                 const CoarticulationOptions& options) {
  Audio sound;
  if (lines.empty()) return sound;
  std::vector<size_t> order(lines.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return lines[a].start < lines[b].start; });
  Layer speech;
  speech.name = "speech";
  speech.mode = LayerMode::kOverride;
  std::vector<Track>& tracks = speech.tracks;
  std::vector<Key>& weight = speech.weight_keys.keys;
  double previous_end = -1.0;
  size_t previous = 0;
  for (size_t k : order) {
    const SceneLine& line = lines[k];
    SpeakOptions speak;
    speak.synthesis = line.synthesis;
    speak.coarticulation = options;
    speak.life = LifeOptions::Still();  // the scene has its own life
    SpokenAnimation spoken;
    try {
      spoken = Speak(line.text, rig, speak);
    } catch (const Error& e) {
      throw Error("say[" + std::to_string(k) + "]: " + e.what());
    }
    const Utterance& u = spoken.utterance;
    const double end = line.start + u.Duration();
    if (end > limits::kMaxDurationSeconds) {
      throw Error("say[" + std::to_string(k) + "]: ends at " + FormatNumber(end) +
                  " s, after the " + FormatNumber(limits::kMaxDurationSeconds) +
                  " s a timeline may last");
    }
    if (line.start < previous_end) {
      char text[160];
      std::snprintf(text, sizeof text, "say[%zu]: starts at %.2f s, before say[%zu] ends (%.2f s)",
                    k, line.start, previous, previous_end);
      throw Error(text);
    }
    const Layer& layer = spoken.timeline.layers.back();  // the speech
    for (const Track& track : layer.tracks) {
      auto it = std::find_if(tracks.begin(), tracks.end(),
                             [&](const Track& t) { return t.name == track.name; });
      if (it == tracks.end()) {
        tracks.push_back({track.name, {}});
        it = tracks.end() - 1;
      }
      for (Key key : track.keys) {
        key.time += line.start;
        if (it->keys.empty() || key.time > it->keys.back().time) it->keys.push_back(key);
      }
    }
    // The layer owns the mouth from kRamp before the line to kRamp after it; lines closer
    // than two ramps share one plateau.
    const double in = std::max(0.0, line.start - kRamp);
    if (weight.empty() || in > weight.back().time + kRamp) {
      if (weight.empty() || in > weight.back().time) weight.push_back(MakeKey(in, 0.0f));
      if (line.start > weight.back().time)
        weight.push_back(MakeKey(line.start, 1.0f));
      else
        weight.back().value = 1.0f;
    } else {
      weight.pop_back();  // the previous line's fade-out
    }
    weight.push_back(MakeKey(end, 1.0f));
    weight.push_back(MakeKey(end + kRamp, 0.0f));
    // Mix the voice in.
    if (sound.samples.empty()) sound.sample_rate = u.audio.sample_rate;
    const size_t offset = static_cast<size_t>(std::lround(line.start * sound.sample_rate));
    if (sound.samples.size() < offset + u.audio.samples.size())
      sound.samples.resize(offset + u.audio.samples.size(), 0.0f);
    for (size_t i = 0; i < u.audio.samples.size(); ++i)
      sound.samples[offset + i] += u.audio.samples[i];
    previous_end = end;
    previous = k;
  }
  timeline->duration = std::max(timeline->duration, previous_end);
  sound.samples.resize(static_cast<size_t>(std::ceil(timeline->duration * sound.sample_rate)),
                       0.0f);
  timeline->layers.push_back(std::move(speech));
  timeline->Validate("speech");
  return sound;
}

}  // namespace facies
