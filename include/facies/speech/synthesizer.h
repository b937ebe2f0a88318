// Text to speech with espeak-ng (through its library): the voice's audio and the timed IPA
// phonemes that drive the face.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "facies/speech/utterance.h"

namespace facies {

struct SynthesisOptions {
  // An espeak-ng voice: a language ("en-us", "de"), a voice name ("German") or identifier
  // ("gmw/de"), optionally with a variant ("en-us+f3").
  std::string voice = "en-us";
  int rate = 175;     // words per minute, 80..450
  int pitch = 50;     // base pitch, 0..100
  bool ssml = false;  // the text is SSML (<speak>, <break>, <prosody>, ... as espeak-ng reads them)
  // Throws facies::Error naming the field (the voice is checked when synthesising).
  void Check() const;
};

// Speaks `text` (UTF-8). The audio is espeak-ng's (22,050 Hz); phonemes carry espeak's audio
// positions. Thread-safe (espeak-ng is one engine per process: calls are serialised). Throws
// facies::Error for empty text, text with nothing to say (only punctuation, symbols or
// emoji), or an unknown voice (with close matches).
Utterance Synthesize(std::string_view text, const SynthesisOptions& options = {});

struct VoiceInfo {
  std::string name;                    // "English (America)"
  std::string identifier;              // "gmw/en-US"
  std::vector<std::string> languages;  // "en-us", ...
  int gender = 0;                      // 0 unknown, 1 male, 2 female
};
// The voices espeak-ng has installed, by name.
std::vector<VoiceInfo> ListVoices();
// The variants ("f3", "klatt", ...) a voice may take after a '+'.
std::vector<std::string> ListVoiceVariants();

// True when the text has something to say: a letter or digit of any script (not only
// whitespace, punctuation, symbols or emoji).
bool HasSpeakableText(std::string_view text);

}  // namespace facies
