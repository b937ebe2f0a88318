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

// The recognised speech as an utterance. In word mode the words are said as facies says US
// English text (espeak-ng's pronunciation, so that a recording alone, its transcript and the
// text itself give the same phonemes), each word's phonemes timed on the recogniser's aligned
// phones within the word: one for one where their numbers agree, else spread over them by
// espeak-ng's own durations. Words espeak-ng counts differently keep the recogniser's phones.
// Phonetic mode keeps the recogniser's phones. The phonemes tile the recording.
Utterance RecognizedUtterance(const Recognition& recognition, const Audio& recording,
                              double min_confidence) {
  Utterance out;
  out.audio = recording;
  const double duration = recording.Duration();
  double t = 0.0;  // where the next phoneme starts
  auto pause = [&](double end) {
    end = std::min(end, duration);
    if (end <= t) return;
    if (!out.phonemes.empty() && out.phonemes.back().IsPause()) {
      out.phonemes.back().end = end;
    } else {
      out.phonemes.push_back({"", t, end, -1});
    }
    t = end;
  };
  // A phoneme from `start` (a gap before it: a pause between words, the word's last phoneme
  // held within one) to `end`, clipped to what is left of the recording.
  auto add = [&](const std::string& ipa, double start, double end, int word) {
    start = std::max(start, t), end = std::min(end, duration);
    if (end <= start) return;
    if (start > t) {
      if (!out.phonemes.empty() && word >= 0 && out.phonemes.back().word == word) {
        out.phonemes.back().end = start;
        t = start;
      } else {
        pause(start);
      }
    }
    out.phonemes.push_back({ipa, start, end, word});
    t = end;
  };
  if (recognition.words.empty()) {  // phonetic mode: the recogniser's phones as they are
    for (const RecognizedSegment& p : recognition.phones)
      add(ArpabetToIpa(p.label), p.start, p.end, -1);
    pause(duration);
    return out;
  }
  std::vector<const RecognizedSegment*> words;
  for (const RecognizedSegment& w : recognition.words) {
    if (w.label != "SIL") words.push_back(&w);
  }
  for (const RecognizedSegment* w : words) out.words.push_back({w->label, w->start});
  // Each word's aligned phones, by their centres.
  std::vector<std::vector<const RecognizedSegment*>> heard(words.size());
  size_t k = 0;
  for (const RecognizedSegment& p : recognition.phones) {
    if (p.label == "SIL" || words.empty()) continue;
    const double centre = 0.5 * (p.start + p.end);
    while (k + 1 < words.size() && centre >= words[k]->end) ++k;
    heard[k].push_back(&p);
  }
  // espeak-ng's phonemes of each word, a phrase (the words between two silences, at most 200)
  // at a time, so that a word it counts differently costs only its phrase.
  std::vector<std::vector<Phoneme>> said(words.size());
  for (size_t first = 0; first < words.size();) {
    size_t last = first + 1;
    while (last < words.size() && last - first < 200 &&
           words[last]->start <= words[last - 1]->end + 0.05)
      ++last;
    std::string text;
    for (size_t i = first; i < last; ++i) text += (text.empty() ? "" : " ") + words[i]->label;
    Utterance phrase;
    try {
      phrase = Synthesize(text);  // the recogniser's language, US English
    } catch (const Error&) {      // nothing espeak-ng can say: the recogniser's phones stand
    }
    if (phrase.words.size() == last - first) {
      for (const Phoneme& p : phrase.phonemes) {
        if (!p.IsPause() && p.word >= 0) said[first + p.word].push_back(p);
      }
    }
    first = last;
  }
  for (size_t i = 0; i < words.size(); ++i) {
    const std::vector<const RecognizedSegment*>& phones = heard[i];
    // The word's span: its aligned phones' (the forced alignment places them more exactly
    // than the word search: frames 0.77 -> 0.79 with a dialog in the test).
    const double start = phones.empty() ? words[i]->start : phones.front()->start;
    const double end = phones.empty() ? words[i]->end : phones.back()->end;
    if (end <= std::max(start, t)) continue;  // nothing left of it
    const int word = static_cast<int>(i);
    if (words[i]->confidence < min_confidence) {
      // A word the recogniser doubts: an open, neutral vowel over it (the coarticulation opens
      // the jaw with its loudness) rather than consonants that may be wrong.
      add("ə", start, end, word);
    } else if (said[i].empty()) {
      for (const RecognizedSegment* p : phones) add(ArpabetToIpa(p->label), p->start, p->end, word);
      if (phones.empty()) add("ə", start, end, word);
    } else if (said[i].size() == phones.size()) {
      for (size_t j = 0; j < phones.size(); ++j)
        add(said[i][j].ipa, phones[j]->start, phones[j]->end, word);
    } else {
      const double from = said[i].front().start, to = said[i].back().end;
      const double scale = to > from ? (end - start) / (to - from) : 0.0;
      for (const Phoneme& p : said[i])
        add(p.ipa, start + (p.start - from) * scale, start + (p.end - from) * scale, word);
    }
  }
  pause(duration);
  return out;
}

}  // namespace

void SpeakOptions::Check() const {
  synthesis.Check();
  alignment.Check();
  coarticulation.Check();
  pauses.Check();
  recognizer.Check();
  if (!(min_word_confidence >= 0.0 && min_word_confidence <= 1.0))
    throw Error("min_word_confidence: " + FormatNumber(min_word_confidence) + " is outside 0..1");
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
  Utterance utterance = RecognizedUtterance(recognition, recording, options.min_word_confidence);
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
