#include "facies/speech/visemes.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "facies/core/error.h"
#include "facies/rig/expressions.h"
#include "facies/speech/mouth_cues.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

Viseme Only(std::string_view ipa) {
  const auto parts = VisemesOfPhoneme(ipa);
  EXPECT_EQ(parts.size(), 1u) << ipa;
  return parts.front().viseme;
}

TEST(VisemesTest, TableClassesIpaPhonemes) {
  EXPECT_EQ(Only(""), Viseme::kSil);
  for (const char* p : {"p", "b", "m", "pʰ"}) EXPECT_EQ(Only(p), Viseme::kPP) << p;
  for (const char* p : {"f", "v"}) EXPECT_EQ(Only(p), Viseme::kFF) << p;
  for (const char* p : {"θ", "ð"}) EXPECT_EQ(Only(p), Viseme::kTH) << p;
  for (const char* p : {"t", "d", "ɾ"}) EXPECT_EQ(Only(p), Viseme::kDD) << p;
  for (const char* p : {"k", "ɡ", "ŋ"}) EXPECT_EQ(Only(p), Viseme::kKk) << p;
  for (const char* p : {"tʃ", "dʒ", "ʃ", "ʒ"}) EXPECT_EQ(Only(p), Viseme::kCH) << p;
  for (const char* p : {"s", "z"}) EXPECT_EQ(Only(p), Viseme::kSS) << p;
  for (const char* p : {"n", "l"}) EXPECT_EQ(Only(p), Viseme::kNn) << p;
  for (const char* p : {"ɹ", "r", "ɚ"}) EXPECT_EQ(Only(p), Viseme::kRR) << p;
  for (const char* p : {"ɑː", "æ", "ʌ"}) EXPECT_EQ(Only(p), Viseme::kAa) << p;
  for (const char* p : {"ɛ", "ə"}) EXPECT_EQ(Only(p), Viseme::kE) << p;
  for (const char* p : {"iː", "ɪ"}) EXPECT_EQ(Only(p), Viseme::kIh) << p;
  for (const char* p : {"ɔː", "o"}) EXPECT_EQ(Only(p), Viseme::kOh) << p;
  for (const char* p : {"uː", "ʊ", "w"}) EXPECT_EQ(Only(p), Viseme::kOu) << p;
  // Stress and length marks and diacritics do not change the class.
  EXPECT_EQ(Only("ˈɑː"), Viseme::kAa);
  EXPECT_EQ(Only("a\u0303"), Viseme::kAa);  // a + combining tilde
}

TEST(VisemesTest, DiphthongsAreTwoShapes) {
  const auto ai = VisemesOfPhoneme("aɪ");
  ASSERT_EQ(ai.size(), 2u);
  EXPECT_EQ(ai[0].viseme, Viseme::kAa);
  EXPECT_EQ(ai[1].viseme, Viseme::kIh);
  EXPECT_NEAR(ai[0].fraction + ai[1].fraction, 1.0f, 1e-6f);
  const auto ou = VisemesOfPhoneme("oʊ");
  ASSERT_EQ(ou.size(), 2u);
  EXPECT_EQ(ou[1].viseme, Viseme::kOu);
}

TEST(VisemesTest, UnknownPhonemesFallBackAndAreReportedOnce) {
  bool known = true;
  EXPECT_EQ(VisemesOfPhoneme("ʘ", &known).front().viseme, Viseme::kDD);
  EXPECT_FALSE(known);
  const std::vector<Phoneme> phonemes = {
      {"", 0.0, 0.1}, {"ʘ", 0.1, 0.2, 0}, {"a", 0.2, 0.3, 0}, {"ʘ", 0.3, 0.4, 0}, {"", 0.4, 0.5}};
  const VisemeSequence seq = ToVisemes(phonemes);
  EXPECT_EQ(seq.unknown, std::vector<std::string>{"ʘ"});
  ASSERT_EQ(seq.segments.size(), 5u);
  EXPECT_DOUBLE_EQ(seq.segments.back().end, 0.5);
}

TEST(VisemesTest, NamesRoundTrip) {
  for (int v = 0; v < kNumVisemes; ++v) {
    EXPECT_EQ(static_cast<int>(VisemeFromString(ToString(static_cast<Viseme>(v)))), v);
  }
  EXPECT_THAT(test::ErrorOf([] { VisemeFromString("pp"); }), HasSubstr("did you mean 'PP'"));
}

TEST(MouthCuesTest, RhubarbLayout) {
  // "map": m a p, between pauses.
  const std::vector<Phoneme> phonemes = {{"", 0.0, 0.2},     {"m", 0.2, 0.3, 0}, {"æ", 0.3, 0.5, 0},
                                         {"p", 0.5, 0.6, 0}, {"f", 0.6, 0.7, 0}, {"", 0.7, 1.0}};
  const VisemeSequence seq = ToVisemes(phonemes);
  const auto cues = MouthCues(seq, phonemes, 1.0);
  std::string shapes;
  for (const MouthCue& cue : cues) shapes += cue.shape;
  EXPECT_EQ(shapes, "XACAGX");
  for (size_t i = 0; i + 1 < cues.size(); ++i) EXPECT_DOUBLE_EQ(cues[i].end, cues[i + 1].start);
  EXPECT_EQ(MouthCuesTsv(cues, 1.0),
            "0.00\tX\n0.20\tA\n0.30\tC\n0.50\tA\n0.60\tG\n0.70\tX\n1.00\tX\n");
  const std::string json = MouthCuesJson(cues, 1.0, "map.wav");
  EXPECT_THAT(json, HasSubstr("\"soundFile\": \"map.wav\""));
  EXPECT_THAT(json,
              HasSubstr("{\n      \"start\": 0.2,\n      \"end\": 0.3,\n      \"value\": \"A\""));
  MouthCueOptions basic;
  basic.extended = false;
  shapes.clear();
  for (const MouthCue& cue : MouthCues(seq, phonemes, 1.0, basic)) shapes += cue.shape;
  EXPECT_EQ(shapes,
            "ACAB"
            "A");
}

}  // namespace
}  // namespace facies
