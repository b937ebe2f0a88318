#include "facies/speech/speech_formats.h"

#include <cstdio>
#include <utility>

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
