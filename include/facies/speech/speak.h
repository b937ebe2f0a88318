// Speech as one library call: a text (or a recording and its transcript) -> timed phonemes ->
// visemes -> coarticulated rig motion, said with an expression and with the life of a face
// under it. What `facies say`, scene scripts' "say" lines and every front end call.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "facies/anim/animation.h"
#include "facies/anim/life.h"
#include "facies/anim/timeline.h"
#include "facies/rig/rig.h"
#include "facies/speech/alignment.h"
#include "facies/speech/coarticulation.h"
#include "facies/speech/pauses.h"
#include "facies/speech/recognizer.h"
#include "facies/speech/synthesizer.h"
#include "facies/speech/utterance.h"
#include "facies/speech/visemes.h"

namespace facies {

struct SpeakOptions {
  SynthesisOptions synthesis;
  AlignmentOptions alignment;    // with a recording and its transcript
  RecognizerOptions recognizer;  // with a recording alone
  PauseOptions pauses;           // with a recording: its pauses are rest
  CoarticulationOptions coarticulation;
  // The expression the line is said with: emotion names and intensities ({"happiness", 0.5}),
  // held over the whole line in an additive layer below the speech.
  std::vector<std::pair<std::string, float>> emotions;
  LifeOptions life;   // blinks, saccades, head sway; LifeOptions::Still() for none
  double fps = 30.0;  // the timeline's frame rate
  // A recording alone, word mode: a word recognised with less confidence (its posterior
  // probability) is said as an open neutral vowel driven by the recording's loudness, not as
  // its phonemes, which are likely wrong. 0 keeps every word.
  double min_word_confidence = 0.0;
  // Throws facies::Error naming the field (an unknown emotion lists the known ones).
  void Check() const;
};

// The phonemes and visemes behind a spoken animation's motion (what mouth cues are made of).
struct SpeechTiming {
  std::vector<Phoneme> phonemes;
  VisemeSequence visemes;
  double duration = 0.0;  // s
  // A recording alone: what the recogniser heard (its words, or its phones in phonetic mode),
  // each with its confidence; written into the JSON timeline's "speech" member.
  std::vector<RecognizedSegment> recognized;
};

struct SpokenAnimation {
  Utterance utterance;  // phonemes, words and the sound (the recording when one was given)
  VisemeSequence visemes;
  // Layers, lowest first: "expression" (with emotions), "life" (unless still), "speech".
  Timeline timeline;
  std::optional<AlignmentSummary> alignment;  // with a recording and its transcript
  std::optional<Recognition> recognition;     // with a recording alone
  // What a caller should tell the user: how the recording aligned, its warnings, phonemes the
  // viseme table does not know.
  std::vector<std::string> notes;

  // For WriteAnimation(): the timeline, the sound and the speech timing. `sound_file` names the
  // recording the sound came from (muxed and cited as is), empty for synthetic speech.
  Animation ToAnimation(const std::filesystem::path& sound_file = {}) const;
};

// Synthesises the text (espeak-ng) and animates the rig saying it. Throws facies::Error for bad
// options, an unknown voice, or a rig without the visemes table.
SpokenAnimation Speak(std::string_view text, const Rig& rig, const SpeakOptions& options = {});
// The same, timed on a recording of the text: the transcript's synthetic phonemes are aligned to
// the recording (DTW on MFCCs), and the recording is the sound.
SpokenAnimation Speak(std::string_view text, const Audio& recording, const Rig& rig,
                      const SpeakOptions& options = {});
// A recording alone: its phones recognised (recognizer.h, options.recognizer), the recording
// the sound. Throws facies::Error as Recognize does.
SpokenAnimation Speak(const Audio& recording, const Rig& rig, const SpeakOptions& options = {});
// The same with a recogniser already loaded (for many recordings: the models load once);
// `dialog` is the recording's approximate transcript, if any. options.recognizer is not used.
SpokenAnimation Speak(const Audio& recording, Recognizer& recognizer, const Rig& rig,
                      const SpeakOptions& options = {}, std::string_view dialog = {});

}  // namespace facies
