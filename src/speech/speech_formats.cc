#include "facies/speech/speech_formats.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <utility>

#include "facies/anim/timeline_io.h"
#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/speech/audio.h"
#include "facies/speech/mouth_cues.h"
#include "facies/speech/speak.h"
#include "facies/speech/spoken_scene.h"

namespace facies {
namespace {

namespace fs = std::filesystem;

std::string WriteSound(const Animation& animation, const Rig&, const fs::path& path,
                       const AnimationWriteOptions&) {
  if (animation.sound.empty()) throw Error(path.string() + ": the animation has no sound to write");
  WriteWav(animation.sound, path);
  char text[96];
  std::snprintf(text, sizeof text, "%.2f s at %d Hz", animation.sound.Duration(),
                animation.sound.sample_rate);
  return text;
}

std::vector<MouthCue> CuesOf(const Animation& animation, const fs::path& path,
                             const AnimationWriteOptions& options, double* duration) {
  if (!animation.speech) {
    throw Error(path.string() +
                ": mouth cues are made from spoken phonemes (facies say); this animation has none");
  }
  MouthCueOptions cue_options;
  cue_options.extended = options.extended_mouth_shapes;
  *duration = animation.speech->duration;
  return MouthCues(animation.speech->visemes, animation.speech->phonemes, *duration, cue_options);
}

std::string Described(size_t cues, double duration) {
  char text[96];
  std::snprintf(text, sizeof text, "%zu Rhubarb mouth cues, %.2f s", cues, duration);
  return text;
}

std::string WriteCuesTsv(const Animation& animation, const Rig&, const fs::path& path,
                         const AnimationWriteOptions& options) {
  double duration = 0.0;
  const std::vector<MouthCue> cues = CuesOf(animation, path, options, &duration);
  WriteFileAtomically(path, MouthCuesTsv(cues, duration));
  return Described(cues.size(), duration);
}

std::string WriteCuesJson(const Animation& animation, const Rig&, const fs::path& path,
                          const AnimationWriteOptions& options) {
  double duration = 0.0;
  const std::vector<MouthCue> cues = CuesOf(animation, path, options, &duration);
  WriteFileAtomically(path, MouthCuesJson(cues, duration, animation.sound_file.string()));
  return Described(cues.size(), duration);
}

// The timeline, and when it was spoken its phonemes and what the recogniser heard with its
// confidence (a member the timeline reader ignores: docs/formats.md, "Reading rules").
std::string WriteSpokenTimeline(const Animation& animation, const Rig& rig, const fs::path& path,
                                const AnimationWriteOptions& options,
                                const AnimationFormat::Writer& plain) {
  if (!animation.speech) return plain(animation, rig, path, options);
  animation.timeline.Validate(path.string());
  nlohmann::ordered_json json = nlohmann::ordered_json::parse(TimelineToJson(animation.timeline));
  // Times to 0.1 ms, confidences to 4 digits: what they mean, without binary noise.
  auto rounded = [](double x) { return std::round(x * 1e4) / 1e4; };
  nlohmann::ordered_json phonemes = nlohmann::ordered_json::array();
  for (const Phoneme& p : animation.speech->phonemes)
    phonemes.push_back({{"ipa", p.ipa}, {"start", rounded(p.start)}, {"end", rounded(p.end)}});
  nlohmann::ordered_json speech = {{"phonemes", std::move(phonemes)}};
  if (!animation.speech->recognized.empty()) {
    nlohmann::ordered_json heard = nlohmann::ordered_json::array();
    for (const RecognizedSegment& s : animation.speech->recognized) {
      heard.push_back({{"label", s.label},
                       {"start", rounded(s.start)},
                       {"end", rounded(s.end)},
                       {"confidence", rounded(s.confidence)}});
    }
    speech["recognized"] = std::move(heard);
  }
  json["speech"] = std::move(speech);
  WriteFileAtomically(path, json.dump(1) + "\n");
  char text[128];
  std::snprintf(text, sizeof text, "timeline, %zu layers, %.2f s, with %zu phonemes",
                animation.timeline.layers.size(), animation.timeline.duration,
                animation.speech->phonemes.size());
  return text;
}

}  // namespace

void AddSpeechFormats(AnimationFormats* formats) {
  formats->Add({{"wav"}, {".wav"}, "no motion: the sound only", false, true, WriteSound, {}, {}});
  formats->Add({{"tsv", "rhubarb"},
                {".tsv"},
                "mouth shapes A-H, X over time (Rhubarb Lip Sync)",
                false,
                false,
                WriteCuesTsv,
                {},
                {}});
  formats->Add(
      {{"rhubarb-json"}, {}, "as tsv, in Rhubarb's JSON", false, false, WriteCuesJson, {}, {}});
  // Scenes speak their lines when read.
  AnimationFormat json = formats->Named("json");
  json.write = [plain = json.write](const Animation& animation, const Rig& rig,
                                    const fs::path& path, const AnimationWriteOptions& options) {
    return WriteSpokenTimeline(animation, rig, path, options, plain);
  };
  json.read = [read = json.read](const fs::path& path, const Rig& rig) {
    Animation animation = read(path, rig);
    const std::vector<SceneLine> lines = ParseSceneLines(ReadFileToString(path), path.string());
    if (!lines.empty()) animation.sound = SpeakLines(lines, rig, &animation.timeline);
    return animation;
  };
  formats->Add(std::move(json));
}

AnimationFormats SpeechAnimationFormats() {
  AnimationFormats formats = AnimationFormats::Builtin();
  AddSpeechFormats(&formats);
  return formats;
}

}  // namespace facies
