#include "facies/speech/speak.h"

#include <algorithm>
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

// The recognised speech as an utterance. In word mode the words are said as facies says text
// (espeak-ng's pronunciation, so that a recording alone, its transcript and the text itself
// give the same phonemes), each word's phonemes timed on the recogniser's aligned phones: one
// for one where their numbers agree, else spread over the word's span by espeak-ng's own
// durations. Phonetic mode (or words espeak-ng splits differently) keeps the recogniser's
// phones.
Utterance RecognizedUtterance(const Recognition& recognition, const Audio& recording,
                              const SynthesisOptions& synthesis, double min_confidence) {
  Utterance out;
  out.audio = recording;
  if (recognition.words.empty()) {  // phonetic mode: the recogniser's phones as they are
    for (const RecognizedSegment& p : recognition.phones)
      out.phonemes.push_back({ArpabetToIpa(p.label), p.start, p.end, -1});
    return out;
  }
  std::vector<const RecognizedSegment*> words;
  for (const RecognizedSegment& w : recognition.words) {
    if (w.label != "SIL") words.push_back(&w);
  }
  for (const RecognizedSegment* w : words) out.words.push_back({w->label, w->start});
  // The recogniser's phones of each word (by their centres), and the pauses between words.
  std::vector<std::vector<const RecognizedSegment*>> heard(words.size());
  size_t k = 0;
  for (const RecognizedSegment& p : recognition.phones) {
    if (p.label == "SIL") continue;
    const double centre = 0.5 * (p.start + p.end);
    while (k + 1 < words.size() && centre >= words[k]->end) ++k;
    if (!words.empty()) heard[k].push_back(&p);
  }
  std::vector<std::vector<Phoneme>> said(words.size());
  bool pronounced = false;
  if (!words.empty()) {
    std::string text;
    for (const RecognizedSegment* w : words) text += (text.empty() ? "" : " ") + w->label;
    Utterance synthetic;
    try {
      synthetic = Synthesize(text, synthesis);
    } catch (const Error&) {  // nothing espeak-ng can say: the recogniser's phones stand
    }
    if (synthetic.words.size() == words.size()) {
      pronounced = true;
      for (const Phoneme& p : synthetic.phonemes) {
        if (!p.IsPause() && p.word >= 0 && p.word < static_cast<int>(words.size()))
          said[p.word].push_back(p);
      }
    }
  }
  auto pause = [&](double start, double end) {
    if (end <= start) return;
    if (!out.phonemes.empty() && out.phonemes.back().IsPause()) {
      out.phonemes.back().end = end;
    } else {
      out.phonemes.push_back({"", start, end, -1});
    }
  };
  double t = 0.0;
  for (size_t i = 0; i < words.size(); ++i) {
    const std::vector<const RecognizedSegment*>& phones = heard[i];
    const double start = std::max(t, phones.empty() ? words[i]->start : phones.front()->start);
    const double end = phones.empty() ? words[i]->end : phones.back()->end;
    pause(t, start);
    const int word = static_cast<int>(i);
    if (words[i]->confidence < min_confidence) {
      // A word the recogniser doubts: an open, neutral vowel over it (the coarticulation opens
      // the jaw with its loudness) rather than consonants that may be wrong.
      out.phonemes.push_back({"ə", start, end, word});
    } else if (!pronounced || said[i].empty()) {
      for (const RecognizedSegment* p : phones)
        out.phonemes.push_back({ArpabetToIpa(p->label), p->start, p->end, word});
    } else if (said[i].size() == phones.size()) {
      for (size_t j = 0; j < phones.size(); ++j)
        out.phonemes.push_back({said[i][j].ipa, phones[j]->start, phones[j]->end, word});
    } else {
      const double from = said[i].front().start, to = said[i].back().end;
      const double scale = to > from ? (end - start) / (to - from) : 0.0;
      for (const Phoneme& p : said[i]) {
        out.phonemes.push_back(
            {p.ipa, start + (p.start - from) * scale, start + (p.end - from) * scale, word});
      }
    }
    t = std::max(t, out.phonemes.empty() ? start : out.phonemes.back().end);
  }
  pause(t, recording.Duration());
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
  SpeechTiming speech{utterance.phonemes, visemes, utterance.Duration(), {}};
  if (recognition)
    speech.recognized = recognition->words.empty() ? recognition->phones : recognition->words;
  animation.speech = std::make_shared<SpeechTiming>(std::move(speech));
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
  // Refuse a bad recording before the models take their second or two to load.
  if (recording.empty()) throw Error("the recording is empty: there is nothing to recognise");
  Recognizer recognizer(options.recognizer);
  return Speak(recording, recognizer, rig, options);
}

SpokenAnimation Speak(const Audio& recording, Recognizer& recognizer, const Rig& rig,
                      const SpeakOptions& options, std::string_view dialog) {
  options.Check();
  Recognition recognition = recognizer.Recognize(recording, dialog);
  Utterance utterance =
      RecognizedUtterance(recognition, recording, options.synthesis, options.min_word_confidence);
  CarvePauses(FindPauses(recording, options.pauses), &utterance);
  SpokenAnimation out = SpeakUtterance(std::move(utterance), rig, options);
  double confidence = 0.0;
  int words = 0;
  for (const RecognizedSegment& w : recognition.words) {
    if (w.label == "SIL") continue;
    confidence += w.confidence;
    ++words;
  }
  std::vector<std::string> notes;
  char line[200];
  if (!recognition.words.empty()) {
    std::snprintf(line, sizeof line,
                  "recognised %d words (mean confidence %.2f) and %zu phones in the %.2f s "
                  "recording (%.0f ms)",
                  words, words > 0 ? confidence / words : 0.0, recognition.phones.size(),
                  recognition.duration, recognition.seconds * 1000);
  } else {
    std::snprintf(line, sizeof line, "recognised %zu phones in the %.2f s recording (%.0f ms)",
                  recognition.phones.size(), recognition.duration, recognition.seconds * 1000);
  }
  notes.push_back(line);
  if (!recognition.unknown_dialog_words.empty()) {
    std::string list;
    for (const std::string& w : recognition.unknown_dialog_words)
      list += (list.empty() ? "" : ", ") + w;
    notes.push_back("the dialog's words not in the recogniser's dictionary (left out of it): " +
                    list);
  }
  out.notes.insert(out.notes.begin(), notes.begin(), notes.end());
  out.recognition = std::move(recognition);
  return out;
}

}  // namespace facies
