// Speech as facies animates it: the sound and its phonemes in time.
#pragma once

#include <string>
#include <vector>

#include "facies/speech/audio.h"

namespace facies {

// One phoneme (or a pause) in an utterance.
struct Phoneme {
  std::string ipa;     // IPA, as espeak-ng writes it ("oʊ", "tʃ"); empty for a pause
  double start = 0.0;  // seconds from the start of the audio
  double end = 0.0;    // seconds; the next phoneme's start, the audio's end for the last
  int word = -1;       // index into Utterance::words, -1 for pauses
  bool IsPause() const { return ipa.empty(); }
};

struct Word {
  std::string text;    // as written in the input
  double start = 0.0;  // seconds
};

struct Utterance {
  Audio audio;
  std::vector<Phoneme> phonemes;  // in time order, covering [0, audio duration]
  std::vector<Word> words;
  double Duration() const { return audio.Duration(); }
};

}  // namespace facies
