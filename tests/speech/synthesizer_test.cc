#include "facies/speech/synthesizer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "facies/core/error.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

TEST(SynthesizerTest, PhonemesCoverTheAudioInOrder) {
  const Utterance u = Synthesize("Hello, I am a talking face.");
  EXPECT_EQ(u.audio.sample_rate, 22050);
  ASSERT_GT(u.Duration(), 1.0);
  ASSERT_GE(u.phonemes.size(), 15u);
  EXPECT_DOUBLE_EQ(u.phonemes.front().start, 0.0);
  EXPECT_DOUBLE_EQ(u.phonemes.back().end, u.Duration());
  for (size_t i = 0; i + 1 < u.phonemes.size(); ++i) {
    EXPECT_LT(u.phonemes[i].start, u.phonemes[i].end) << i;
    EXPECT_DOUBLE_EQ(u.phonemes[i].end, u.phonemes[i + 1].start) << i;
  }
  // IPA, as espeak-ng spells it: "hello" begins h, ə, l, oʊ.
  std::vector<std::string> spoken;
  for (const Phoneme& p : u.phonemes) {
    if (!p.IsPause()) spoken.push_back(p.ipa);
  }
  ASSERT_GE(spoken.size(), 4u);
  EXPECT_EQ(spoken[0], "h");
  EXPECT_EQ(spoken[3], "oʊ");
  ASSERT_GE(u.words.size(), 4u);
  EXPECT_EQ(u.words.front().text, "Hello");
  EXPECT_EQ(u.words.back().text, "face");
  EXPECT_EQ(u.phonemes[1].word, 0);
}

TEST(SynthesizerTest, RateAndPitchChangeTheSpeech) {
  SynthesisOptions slow, fast;
  slow.rate = 120;
  fast.rate = 300;
  const double slow_s = Synthesize("This sentence is spoken at two rates.", slow).Duration();
  const double fast_s = Synthesize("This sentence is spoken at two rates.", fast).Duration();
  EXPECT_GT(slow_s, 1.6 * fast_s);
}

TEST(SynthesizerTest, OtherLanguagesAndVariants) {
  SynthesisOptions german;
  german.voice = "de";
  const Utterance u = Synthesize("Guten Morgen, wie geht es dir?", german);
  EXPECT_GT(u.Duration(), 1.0);
  SynthesisOptions variant;
  variant.voice = "en-us+f3";
  EXPECT_GT(Synthesize("Hello.", variant).Duration(), 0.3);
  EXPECT_GT(ListVoices().size(), 50u);
  EXPECT_THAT(ListVoiceVariants(), ::testing::Contains("f3"));
}

TEST(SynthesizerTest, SsmlBreaksAddSilence) {
  SynthesisOptions ssml;
  ssml.ssml = true;
  const double plain = Synthesize("<speak>one two</speak>", ssml).Duration();
  const double paused =
      Synthesize("<speak>one <break time=\"800ms\"/> two</speak>", ssml).Duration();
  EXPECT_GT(paused, plain + 0.5);
}

TEST(SynthesizerTest, BadTextAndVoicesAreClearErrors) {
  EXPECT_THAT(test::ErrorOf([] { Synthesize(""); }), HasSubstr("empty"));
  EXPECT_THAT(test::ErrorOf([] { Synthesize("  \n "); }), HasSubstr("empty"));
  EXPECT_THAT(test::ErrorOf([] { Synthesize("?!... --- !!"); }), HasSubstr("nothing to say"));
  EXPECT_THAT(test::ErrorOf([] { Synthesize("😀🎉👍"); }), HasSubstr("nothing to say"));
  SynthesisOptions typo;
  typo.voice = "en-uss";
  const std::string message = test::ErrorOf([&] { Synthesize("Hello.", typo); });
  EXPECT_THAT(message, HasSubstr("unknown voice 'en-uss'"));
  EXPECT_THAT(message, HasSubstr("en-us"));
  SynthesisOptions variant;
  variant.voice = "en-us+zz9";
  EXPECT_THAT(test::ErrorOf([&] { Synthesize("Hello.", variant); }),
              HasSubstr("unknown voice variant 'zz9'"));
  SynthesisOptions rate;
  rate.rate = 20;
  EXPECT_THAT(test::ErrorOf([&] { Synthesize("Hello.", rate); }), HasSubstr("rate"));
  EXPECT_TRUE(HasSpeakableText("Grüße"));
  EXPECT_TRUE(HasSpeakableText("你好"));
  EXPECT_FALSE(HasSpeakableText("…!? ✨"));
}

TEST(SynthesizerTest, ALanguageNamesAVoice) {
  // "en-gb" is a language of the voice file gmw/en, not a file of its own.
  SynthesisOptions british;
  british.voice = "en-gb+f2";
  const Utterance line = Synthesize("Hello there, how are you?", british);
  EXPECT_FALSE(line.phonemes.empty());
  british.voice = "en-gb";
  EXPECT_FALSE(Synthesize("Hello there.", british).phonemes.empty());
}

}  // namespace
}  // namespace facies
