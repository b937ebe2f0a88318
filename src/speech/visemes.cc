#include "facies/speech/visemes.h"

#include <algorithm>
#include <array>

#include "facies/core/error.h"
#include "facies/core/names.h"
#include "facies/rig/expressions.h"

namespace facies {
namespace {

struct Entry {
  std::string_view ipa;
  Viseme viseme;
};

// IPA symbols (after diacritics are stripped) and their viseme; longest symbols first where
// one begins another. The classes follow the Meta/Oculus set: PP bilabials, FF labiodentals,
// TH dentals, DD alveolar stops and taps, kk velars, uvulars and glottals, CH postalveolars
// and palatals, SS sibilants, nn nasals and laterals, RR rhotics, then the vowels by height,
// backness and rounding.
constexpr std::array kTable = {
    // affricates first: they begin with a stop
    Entry{"tʃ", Viseme::kCH},
    Entry{"dʒ", Viseme::kCH},
    Entry{"tɕ", Viseme::kCH},
    Entry{"dʑ", Viseme::kCH},
    Entry{"ts", Viseme::kSS},
    Entry{"dz", Viseme::kSS},
    Entry{"pf", Viseme::kFF},
    // consonants
    Entry{"p", Viseme::kPP},
    Entry{"b", Viseme::kPP},
    Entry{"m", Viseme::kPP},
    Entry{"ɓ", Viseme::kPP},
    Entry{"ʙ", Viseme::kPP},
    Entry{"f", Viseme::kFF},
    Entry{"v", Viseme::kFF},
    Entry{"ɱ", Viseme::kFF},
    Entry{"ʋ", Viseme::kFF},
    Entry{"ɸ", Viseme::kFF},
    Entry{"β", Viseme::kFF},
    Entry{"θ", Viseme::kTH},
    Entry{"ð", Viseme::kTH},
    Entry{"t", Viseme::kDD},
    Entry{"d", Viseme::kDD},
    Entry{"ɾ", Viseme::kDD},
    Entry{"ʈ", Viseme::kDD},
    Entry{"ɖ", Viseme::kDD},
    Entry{"ɗ", Viseme::kDD},
    Entry{"k", Viseme::kKk},
    Entry{"g", Viseme::kKk},
    Entry{"ɡ", Viseme::kKk},
    Entry{"ŋ", Viseme::kKk},
    Entry{"x", Viseme::kKk},
    Entry{"ɣ", Viseme::kKk},
    Entry{"q", Viseme::kKk},
    Entry{"ɢ", Viseme::kKk},
    Entry{"χ", Viseme::kKk},
    Entry{"ħ", Viseme::kKk},
    Entry{"ʕ", Viseme::kKk},
    Entry{"h", Viseme::kKk},
    Entry{"ɦ", Viseme::kKk},
    Entry{"ʔ", Viseme::kKk},
    Entry{"ɰ", Viseme::kKk},
    Entry{"ʃ", Viseme::kCH},
    Entry{"ʒ", Viseme::kCH},
    Entry{"ɕ", Viseme::kCH},
    Entry{"ʑ", Viseme::kCH},
    Entry{"c", Viseme::kCH},
    Entry{"ɟ", Viseme::kCH},
    Entry{"ç", Viseme::kCH},
    Entry{"ʝ", Viseme::kCH},
    Entry{"ʂ", Viseme::kCH},
    Entry{"ʐ", Viseme::kCH},
    Entry{"s", Viseme::kSS},
    Entry{"z", Viseme::kSS},
    Entry{"n", Viseme::kNn},
    Entry{"ɲ", Viseme::kNn},
    Entry{"ɳ", Viseme::kNn},
    Entry{"ɴ", Viseme::kNn},
    Entry{"l", Viseme::kNn},
    Entry{"ɫ", Viseme::kNn},
    Entry{"ʎ", Viseme::kNn},
    Entry{"ɬ", Viseme::kNn},
    Entry{"ɮ", Viseme::kNn},
    Entry{"ɭ", Viseme::kNn},
    Entry{"ʟ", Viseme::kNn},
    Entry{"r", Viseme::kRR},
    Entry{"ɹ", Viseme::kRR},
    Entry{"ɻ", Viseme::kRR},
    Entry{"ʁ", Viseme::kRR},
    Entry{"ʀ", Viseme::kRR},
    Entry{"ɽ", Viseme::kRR},
    Entry{"ɚ", Viseme::kRR},
    Entry{"ɝ", Viseme::kRR},
    // glides
    Entry{"j", Viseme::kIh},
    Entry{"w", Viseme::kOu},
    Entry{"ɥ", Viseme::kOu},
    // vowels
    Entry{"a", Viseme::kAa},
    Entry{"ɑ", Viseme::kAa},
    Entry{"ɐ", Viseme::kAa},
    Entry{"æ", Viseme::kAa},
    Entry{"ʌ", Viseme::kAa},
    Entry{"ɶ", Viseme::kAa},
    Entry{"e", Viseme::kE},
    Entry{"ɛ", Viseme::kE},
    Entry{"ə", Viseme::kE},
    Entry{"ɜ", Viseme::kE},
    Entry{"ɘ", Viseme::kE},
    Entry{"ɞ", Viseme::kE},
    Entry{"i", Viseme::kIh},
    Entry{"ɪ", Viseme::kIh},
    Entry{"ɨ", Viseme::kIh},
    Entry{"y", Viseme::kIh},
    Entry{"ʏ", Viseme::kIh},
    Entry{"ɯ", Viseme::kIh},
    Entry{"o", Viseme::kOh},
    Entry{"ɔ", Viseme::kOh},
    Entry{"ɒ", Viseme::kOh},
    Entry{"ø", Viseme::kOh},
    Entry{"œ", Viseme::kOh},
    Entry{"ɤ", Viseme::kOh},
    Entry{"ɵ", Viseme::kOh},
    Entry{"u", Viseme::kOu},
    Entry{"ʊ", Viseme::kOu},
    Entry{"ʉ", Viseme::kOu},
};

// Marks that change neither the mouth's shape nor the class: length, stress, syllable
// breaks, tie bars, aspiration and other modifier letters.
constexpr std::array<std::string_view, 14> kIgnored = {"ː", "ˑ", "ˈ", "ˌ", ".", "‿", "͡",
                                                       "͜",  "ʰ", "ʲ", "ʷ", "ˠ", "ˤ", "-"};

size_t CodePointLength(unsigned char byte) {
  return byte >= 0xF0 ? 4 : byte >= 0xE0 ? 3 : byte >= 0xC0 ? 2 : 1;
}

// True for combining diacritics (U+0300..U+036F: two bytes 0xCC 0x80 .. 0xCD 0xAF).
bool IsCombining(std::string_view s) {
  if (s.size() < 2) return false;
  const auto b0 = static_cast<unsigned char>(s[0]), b1 = static_cast<unsigned char>(s[1]);
  return b0 == 0xCC || (b0 == 0xCD && b1 <= 0xAF);
}

// Code points from U+0250 on (IPA extensions) and the Latin vowels read as vowels when not in
// the table, so an unknown vowel falls back to a vowel shape.
bool LooksLikeVowel(std::string_view s) {
  static constexpr std::string_view kVowelLetters = "aeiouyAEIOUY";
  return !s.empty() && kVowelLetters.find(s[0]) != std::string_view::npos;
}

}  // namespace

const char* ToString(Viseme viseme) { return VisemeNames()[static_cast<int>(viseme)].c_str(); }

Viseme VisemeFromString(std::string_view name) {
  const std::vector<std::string>& names = VisemeNames();
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<Viseme>(i);
  }
  throw Error(UnknownNameMessage("viseme", name, names));
}

std::vector<VisemePart> VisemesOfPhoneme(std::string_view ipa, bool* known) {
  if (known != nullptr) *known = true;
  if (ipa.empty()) return {{Viseme::kSil, 1.0f}};
  std::vector<Viseme> found;
  bool all_known = true;
  for (size_t i = 0; i < ipa.size();) {
    const std::string_view rest = ipa.substr(i);
    if (IsCombining(rest)) {
      i += 2;
      continue;
    }
    bool skipped = false;
    for (std::string_view mark : kIgnored) {
      if (rest.starts_with(mark)) {
        i += mark.size();
        skipped = true;
        break;
      }
    }
    if (skipped) continue;
    const Entry* match = nullptr;
    for (const Entry& entry : kTable) {
      if (rest.starts_with(entry.ipa) && (match == nullptr || entry.ipa.size() > match->ipa.size()))
        match = &entry;
    }
    if (match != nullptr) {
      found.push_back(match->viseme);
      i += match->ipa.size();
    } else {
      all_known = false;
      const size_t length = CodePointLength(static_cast<unsigned char>(rest[0]));
      found.push_back(LooksLikeVowel(rest.substr(0, length)) ? Viseme::kE : Viseme::kDD);
      i += length;
    }
  }
  if (known != nullptr) *known = all_known;
  if (found.empty()) return {{Viseme::kSil, 1.0f}};
  // Repeats merge ("ɪə" stays two, "tt" is one); more than two parts keep the first and last.
  found.erase(std::unique(found.begin(), found.end()), found.end());
  if (found.size() == 1) return {{found[0], 1.0f}};
  // A diphthong spends most of its time on its first part.
  return {{found.front(), 0.6f}, {found.back(), 0.4f}};
}

VisemeSequence ToVisemes(const std::vector<Phoneme>& phonemes) {
  VisemeSequence out;
  for (size_t p = 0; p < phonemes.size(); ++p) {
    const Phoneme& phoneme = phonemes[p];
    bool known = true;
    const std::vector<VisemePart> parts = VisemesOfPhoneme(phoneme.ipa, &known);
    if (!known &&
        std::find(out.unknown.begin(), out.unknown.end(), phoneme.ipa) == out.unknown.end())
      out.unknown.push_back(phoneme.ipa);
    double start = phoneme.start;
    const double length = phoneme.end - phoneme.start;
    for (size_t i = 0; i < parts.size(); ++i) {
      const double end = i + 1 == parts.size() ? phoneme.end : start + parts[i].fraction * length;
      VisemeSegment segment{parts[i].viseme, start, end, static_cast<int>(p)};
      // The same viseme twice in a row is one longer segment (a held shape).
      if (!out.segments.empty() && out.segments.back().viseme == segment.viseme &&
          segment.viseme == Viseme::kSil) {
        out.segments.back().end = end;
      } else {
        out.segments.push_back(segment);
      }
      start = end;
    }
  }
  return out;
}

}  // namespace facies
