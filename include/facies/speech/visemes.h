// Phonemes to visemes: the mouth shapes a listener sees. One table from IPA phonemes to the
// 15 visemes of the Meta/Oculus set serves every espeak-ng language (docs/speech.md).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "facies/speech/utterance.h"

namespace facies {

// In the order of VisemeNames() (rig/expressions.h).
enum class Viseme { kSil, kPP, kFF, kTH, kDD, kKk, kCH, kSS, kNn, kRR, kAa, kE, kIh, kOh, kOu };
inline constexpr int kNumVisemes = 15;
const char* ToString(Viseme viseme);  // "sil", "PP", ... as in VisemeNames()
// Throws facies::Error with close matches.
Viseme VisemeFromString(std::string_view name);

// The visemes of one IPA phoneme: one, or two for a diphthong or an affricate whose parts
// look different ("aɪ" is aa then ih), with the fraction of the phoneme's time each takes.
// Length, stress and other diacritics are ignored. *known is false when the phoneme is not
// in the table; it then falls back to a sensible class (a vowel-like symbol to E, anything
// else to DD, a neutral consonant).
struct VisemePart {
  Viseme viseme = Viseme::kSil;
  float fraction = 1.0f;
};
std::vector<VisemePart> VisemesOfPhoneme(std::string_view ipa, bool* known = nullptr);

// A viseme over an interval of the utterance.
struct VisemeSegment {
  Viseme viseme = Viseme::kSil;
  double start = 0.0, end = 0.0;  // seconds
  int phoneme = -1;               // index into the utterance's phonemes
  double Centre() const { return 0.5 * (start + end); }
};

struct VisemeSequence {
  std::vector<VisemeSegment> segments;  // in time order, covering the utterance
  std::vector<std::string> unknown;     // each phoneme not in the table, once
};
VisemeSequence ToVisemes(const std::vector<Phoneme>& phonemes);

}  // namespace facies
