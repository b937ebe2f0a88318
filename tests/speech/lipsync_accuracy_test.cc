// Lip-sync from a recording, scored against its known phone timing (support/lipsync_eval.h):
// the recording's transcript, its words recognised (with and without a dialog hint), its phones
// recognised. The recordings are espeak-ng voices facies does not align with or recognise
// best; the scores are the tool's as measured (docs/speech.md, "Accuracy"), each asserted a
// little below so that a regression fails.
#include <gtest/gtest.h>

#include <cstdio>

#include "facies/speech/speak.h"
#include "support/default_rig.h"
#include "support/lipsync_eval.h"

namespace facies {
namespace {

using test::DefaultRig;
using test::LipSyncScore;

constexpr const char* kSentences[] = {
    "I would like to book a table for two people tonight.",
    "Please call me back when you get home from work.",
    "The weather will be warm and sunny all week, so bring a hat.",
    "My brother bought a new car last month, but he parks it on the street.",
};

struct Voice {
  const char* name;
  int rate;
};
constexpr Voice kVoices[] = {{"en-us+f2", 150}, {"en-us+f4", 165}};

struct Scores {
  LipSyncScore transcript, words, dialog, misled, phonetic;
};

// Every mode on every sentence and voice, once for the suite (about 20 s).
const Scores& EnglishScores() {
  static const Scores scores = [] {
    Scores s;
    SpeakOptions options;
    options.life = LifeOptions::Still();
    RecognizerOptions phonetic;
    phonetic.mode = RecognizerMode::kPhonetic;
    Recognizer words_recognizer, phones_recognizer(phonetic);
    // The recordings first: espeak-ng carries state from line to line, so that a recording
    // made after other speech (the recognised words are spoken too) would differ.
    std::vector<test::TimedRecording> recordings;
    for (const Voice& v : kVoices) {
      for (const char* text : kSentences) {
        SynthesisOptions voice;
        voice.voice = v.name, voice.rate = v.rate;
        recordings.push_back(test::MakeRecording(text, voice));
      }
    }
    for (const test::TimedRecording& r : recordings) {
      auto heard = [&](Recognizer& recognizer, const std::string& dialog) {
        const SpokenAnimation spoken = Speak(r.audio, recognizer, DefaultRig(), options, dialog);
        // The phonemes tile the recording, in order.
        const std::vector<Phoneme>& p = spoken.utterance.phonemes;
        EXPECT_DOUBLE_EQ(p.front().start, 0.0);
        EXPECT_DOUBLE_EQ(p.back().end, r.audio.Duration());
        for (size_t i = 0; i < p.size(); ++i) {
          EXPECT_LT(p[i].start, p[i].end) << r.text << ": phoneme " << i;
          if (i > 0) {
            EXPECT_DOUBLE_EQ(p[i].start, p[i - 1].end) << r.text << ": phoneme " << i;
          }
        }
        return test::ScoreAnimation(spoken, r.truth, DefaultRig());
      };
      s.transcript.Add(test::ScoreAnimation(Speak(r.text, r.audio, DefaultRig(), options), r.truth,
                                            DefaultRig()));
      s.words.Add(heard(words_recognizer, ""));
      s.dialog.Add(heard(words_recognizer, r.text));
      s.misled.Add(heard(words_recognizer, test::TwentyPercentWrong(r.text)));
      s.phonetic.Add(heard(phones_recognizer, ""));
    }
    std::printf(
        "transcript:         %s\nwords:              %s\nwords + dialog:     %s\n"
        "words + 20%% wrong:  %s\nphonetic:           %s\n",
        s.transcript.Summary().c_str(), s.words.Summary().c_str(), s.dialog.Summary().c_str(),
        s.misled.Summary().c_str(), s.phonetic.Summary().c_str());
    return s;
  }();
  return scores;
}

// One test for the English modes: ctest runs each test in a process of its own, and the
// scores take some 40 s to make.
TEST(LipSyncAccuracyTest, EveryModeOnEnglishRecordings) {
  const Scores& all = EnglishScores();
  // A recording with its transcript.
  EXPECT_GE(all.transcript.FrameAccuracy(), 0.82);  // measured 0.88
  EXPECT_GE(all.transcript.Bilabials(), 0.88);      // 0.92
  EXPECT_GE(all.transcript.OpenVowels(), 0.90);     // 0.94
  EXPECT_GE(all.transcript.Silences(), 0.90);       // 0.98
  // A recording alone, by its words (the targets, 0.80 and 0.90, are not met: docs/speech.md).
  EXPECT_GE(all.words.FrameAccuracy(), 0.66);  // 0.72
  EXPECT_GE(all.words.Bilabials(), 0.42);      // 0.53
  EXPECT_GE(all.words.OpenVowels(), 0.90);     // 0.97
  EXPECT_GE(all.words.Silences(), 0.90);       // 0.98
  // A dialog hint guides the words, even when partly wrong: better than no hint, and a hint
  // 20% wrong within 5 points of the exact one.
  EXPECT_GE(all.dialog.FrameAccuracy(), 0.74);  // 0.79
  EXPECT_GE(all.dialog.Bilabials(), 0.82);      // 0.89
  EXPECT_GE(all.dialog.Silences(), 0.90);       // 0.98
  EXPECT_GT(all.dialog.FrameAccuracy(), all.words.FrameAccuracy() + 0.04);
  EXPECT_GT(all.dialog.Bilabials(), all.words.Bilabials() + 0.2);
  EXPECT_GE(all.misled.FrameAccuracy(), all.dialog.FrameAccuracy() - 0.05);  // 0.78
  EXPECT_GE(all.misled.Bilabials(), 0.72);                                   // 0.83
  // A recording alone, by its phones.
  EXPECT_GE(all.phonetic.FrameAccuracy(), 0.63);  // 0.70
  EXPECT_GE(all.phonetic.OpenVowels(), 0.85);     // 0.97
  EXPECT_GE(all.phonetic.Silences(), 0.90);       // 0.97
}

TEST(LipSyncAccuracyTest, PhoneticModeOnGermanAndSpanish) {
  // The US English phone model on other languages: their phones come out as its nearest.
  SpeakOptions options;
  options.life = LifeOptions::Still();
  RecognizerOptions phonetic;
  phonetic.mode = RecognizerMode::kPhonetic;
  Recognizer recognizer(phonetic);
  const std::pair<const char*, const char*> lines[] = {
      {"de+f2", "Ich möchte heute Abend einen Tisch für zwei Personen bestellen."},
      {"de+f2", "Mein Bruder hat im letzten Monat ein neues Auto gekauft."},
      {"es+f2", "Me gustaría reservar una mesa para dos personas esta noche."},
      {"es+f2", "Mi hermano compró un coche nuevo el mes pasado."},
  };
  LipSyncScore german, spanish;
  for (const auto& [name, text] : lines) {
    SynthesisOptions voice;
    voice.voice = name, voice.rate = 150;
    const test::TimedRecording r = test::MakeRecording(text, voice);
    const LipSyncScore s = test::ScoreAnimation(Speak(r.audio, recognizer, DefaultRig(), options),
                                                r.truth, DefaultRig());
    (std::string(name).rfind("de", 0) == 0 ? german : spanish).Add(s);
  }
  std::printf("German, phonetic:  %s\nSpanish, phonetic: %s\n", german.Summary().c_str(),
              spanish.Summary().c_str());
  for (const LipSyncScore* s : {&german, &spanish}) {
    EXPECT_GE(s->FrameAccuracy(), 0.55);  // target 0.70
    EXPECT_GE(s->Silences(), 0.90);
  }
}

TEST(LipSyncAccuracyTest, NoisyEchoedAndTelephoneRecordings) {
  SpeakOptions options;
  options.life = LifeOptions::Still();
  Recognizer recognizer;
  SynthesisOptions voice;
  voice.voice = "en-us+f2", voice.rate = 150;
  test::RecordingConditions noisy;
  noisy.snr_db = 20.0f, noisy.echo = true;
  test::RecordingConditions telephone;
  telephone.sample_rate = 8000;
  test::RecordingConditions studio;
  studio.sample_rate = 48000;
  for (const auto& [name, conditions] :
       {std::pair{"20 dB noise and echo", noisy}, std::pair{"8 kHz", telephone},
        std::pair{"48 kHz", studio}}) {
    const test::TimedRecording r = test::MakeRecording(kSentences[3], voice, conditions);
    const LipSyncScore s = test::ScoreAnimation(
        Speak(r.audio, recognizer, DefaultRig(), options, kSentences[3]), r.truth, DefaultRig());
    std::printf("words + dialog, %s: %s\n", name, s.Summary().c_str());
    EXPECT_GE(s.FrameAccuracy(), 0.6) << name;
    EXPECT_GE(s.Silences(), 0.85) << name;
  }
}

}  // namespace
}  // namespace facies
