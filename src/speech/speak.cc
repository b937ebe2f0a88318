#include "facies/speech/speak.h"

#include <cstdio>
#include <memory>

#include "facies/core/error.h"
#include "facies/core/limits.h"
#include "facies/rig/expressions.h"

namespace facies {
namespace {

SpokenAnimation SpeakUtterance(Utterance utterance, const Rig& rig, const SpeakOptions& options) {
  SpokenAnimation out;
  out.utterance = std::move(utterance);
  out.visemes = ToVisemes(out.utterance.phonemes);
  for (const std::string& unknown : out.visemes.unknown) {
    out.notes.push_back("phoneme '" + unknown + "' is not in the viseme table; shown as a " +
                        "neutral shape");
  }
  Timeline& timeline = out.timeline;
  timeline.duration = out.utterance.Duration();
  timeline.fps = options.fps;
  // Below the speech: the expression the line is said with, and the life of a face.
  if (!options.emotions.empty()) {
    Layer layer{"expression", LayerMode::kAdditive, 1.0f, {}, {}, {}};
    for (const auto& [name, value] : options.emotions)
      layer.tracks.push_back({"emotion:" + name, {MakeKey(0.0, value)}});
    timeline.layers.push_back(std::move(layer));
  }
  Layer life = MakeLifeLayer(timeline.duration, options.life);
  if (!life.tracks.empty()) timeline.layers.push_back(std::move(life));
  timeline.layers.push_back(
      Coarticulate(out.visemes, out.utterance.audio, rig, options.coarticulation));
  return out;
}

}  // namespace

void SpeakOptions::Check() const {
  synthesis.Check();
  alignment.Check();
  coarticulation.Check();
  pauses.Check();
  recognizer.Check();
  for (const auto& [name, value] : emotions) {
    EmotionFromString(name);  // a clear error for a wrong name
    if (!(value >= 0.0f && value <= 1.0f)) {
      throw Error("emotions: " + name + "=" + FormatNumber(value) + " is outside 0..1");
    }
  }
  if (!(fps >= 1.0 && fps <= 240.0))
    throw Error("fps: " + FormatNumber(fps) + " is outside 1..240");
}

Animation SpokenAnimation::ToAnimation(const std::filesystem::path& sound_file) const {
  Animation animation;
  animation.timeline = timeline;
  animation.sound = utterance.audio;
  animation.sound_file = sound_file;
  animation.speech = std::make_shared<SpeechTiming>(
      SpeechTiming{utterance.phonemes, visemes, utterance.Duration()});
  return animation;
}

SpokenAnimation Speak(std::string_view text, const Rig& rig, const SpeakOptions& options) {
  options.Check();
  return SpeakUtterance(Synthesize(std::string(text), options.synthesis), rig, options);
}

SpokenAnimation Speak(std::string_view text, const Audio& recording, const Rig& rig,
                      const SpeakOptions& options) {
  options.Check();
  const Utterance synthetic = Synthesize(std::string(text), options.synthesis);
  AlignmentSummary summary;
  Utterance aligned = AlignUtterance(synthetic, recording, options.alignment, &summary);
  // The warp spreads the transcript over the whole recording: its pauses are made rest.
  CarvePauses(FindPauses(recording, options.pauses), &aligned);
  SpokenAnimation out = SpeakUtterance(std::move(aligned), rig, options);
  char line[160];
  std::snprintf(line, sizeof line,
                "aligned the transcript's %.2f s of synthetic speech to the %.2f s recording "
                "(%d path steps, %.0f ms)",
                summary.reference_duration, summary.recording_duration, summary.path_length,
                summary.seconds * 1000);
  out.notes.insert(out.notes.begin(), line);
  for (size_t i = 0; i < summary.warnings.size(); ++i)
    out.notes.insert(out.notes.begin() + 1 + i, "warning: " + summary.warnings[i]);
  out.alignment = std::move(summary);
  return out;
}

SpokenAnimation Speak(const Audio& recording, const Rig& rig, const SpeakOptions& options) {
  options.Check();
  Recognition recognition = Recognize(recording, options.recognizer);
  Utterance utterance;
  utterance.audio = recording;
  for (const RecognizedSegment& word : recognition.words) {
    if (word.label != "SIL") utterance.words.push_back({word.label, word.start});
  }
  size_t word = 0;
  for (const RecognizedSegment& phone : recognition.phones) {
    Phoneme phoneme{ArpabetToIpa(phone.label), phone.start, phone.end, -1};
    if (!phoneme.IsPause() && !utterance.words.empty()) {
      while (word + 1 < utterance.words.size() && utterance.words[word + 1].start <= phone.start)
        ++word;
      if (utterance.words[word].start <= phone.start) phoneme.word = static_cast<int>(word);
    }
    utterance.phonemes.push_back(std::move(phoneme));
  }
  CarvePauses(FindPauses(recording, options.pauses), &utterance);
  SpokenAnimation out = SpeakUtterance(std::move(utterance), rig, options);
  double confidence = 0.0;
  int words = 0;
  for (const RecognizedSegment& w : recognition.words) {
    if (w.label == "SIL") continue;
    confidence += w.confidence;
    ++words;
  }
  char line[200];
  if (options.recognizer.mode == RecognizerMode::kWords) {
    std::snprintf(line, sizeof line,
                  "recognised %d words (mean confidence %.2f) and %zu phones in the %.2f s "
                  "recording (%.0f ms)",
                  words, words > 0 ? confidence / words : 0.0, recognition.phones.size(),
                  recognition.duration, recognition.seconds * 1000);
  } else {
    std::snprintf(line, sizeof line, "recognised %zu phones in the %.2f s recording (%.0f ms)",
                  recognition.phones.size(), recognition.duration, recognition.seconds * 1000);
  }
  out.notes.insert(out.notes.begin(), line);
  out.recognition = std::move(recognition);
  return out;
}

}  // namespace facies
