#include "facies/speech/recognizer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <random>
#include <sstream>

#include "facies/core/error.h"
#include "facies/speech/audio.h"
#include "facies/speech/synthesizer.h"
#include "facies/speech/visemes.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

// espeak-ng's speech with its true phoneme times; sentences the word model's n-grams know.
constexpr const char* kSentences[] = {
    "I would like to book a table for two people tonight.",
    "Please call me back when you get home from work.",
    "The weather will be warm and sunny all week.",
};

std::vector<std::string> Words(std::string_view text) {
  std::vector<std::string> out;
  std::string word;
  for (char c : text) {
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '\'') {
      word += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else if (!word.empty()) {
      out.push_back(word), word.clear();
    }
  }
  if (!word.empty()) out.push_back(word);
  return out;
}

// Word error rate: the edit distance between the word sequences over the reference's length.
double WordErrorRate(const std::vector<std::string>& reference,
                     const std::vector<std::string>& hypothesis) {
  std::vector<std::vector<int>> d(reference.size() + 1, std::vector<int>(hypothesis.size() + 1, 0));
  for (size_t i = 0; i <= reference.size(); ++i) d[i][0] = static_cast<int>(i);
  for (size_t j = 0; j <= hypothesis.size(); ++j) d[0][j] = static_cast<int>(j);
  for (size_t i = 1; i <= reference.size(); ++i) {
    for (size_t j = 1; j <= hypothesis.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1,
                          d[i - 1][j - 1] + (reference[i - 1] == hypothesis[j - 1] ? 0 : 1)});
    }
  }
  return static_cast<double>(d.back().back()) / reference.size();
}

std::vector<std::string> RecognizedWords(const Recognition& r) {
  std::vector<std::string> out;
  for (const RecognizedSegment& w : r.words) {
    if (w.label != "SIL") out.push_back(w.label);
  }
  return out;
}

// The viseme at each 10 ms frame's centre, through facies' own phoneme-to-viseme table.
std::vector<Viseme> FrameVisemes(const std::vector<Phoneme>& phonemes, double duration) {
  const VisemeSequence visemes = ToVisemes(phonemes);
  std::vector<Viseme> out;
  size_t k = 0;
  for (double t = 0.005; t < duration; t += 0.01) {
    while (k + 1 < visemes.segments.size() && visemes.segments[k].end <= t) ++k;
    out.push_back(visemes.segments.empty() ? Viseme::kSil : visemes.segments[k].viseme);
  }
  return out;
}

std::vector<Phoneme> AsPhonemes(const Recognition& r) {
  std::vector<Phoneme> out;
  for (const RecognizedSegment& p : r.phones)
    out.push_back({ArpabetToIpa(p.label), p.start, p.end});
  return out;
}

// The fraction of 10 ms frames whose recognised phone has the true phone's viseme class.
double FrameAccuracy(const Utterance& truth, const Recognition& r) {
  const std::vector<Viseme> expected = FrameVisemes(truth.phonemes, truth.Duration());
  const std::vector<Viseme> got = FrameVisemes(AsPhonemes(r), truth.Duration());
  size_t same = 0;
  for (size_t i = 0; i < expected.size(); ++i) same += expected[i] == got[i];
  return static_cast<double>(same) / expected.size();
}

// The models load once for the suite (a second or two each).
class RecognizerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    RecognizerOptions phonetic;
    phonetic.mode = RecognizerMode::kPhonetic;
    words_ = new Recognizer();
    phones_ = new Recognizer(phonetic);
    SynthesisOptions voice;
    // The US English model was trained on people: espeak-ng's female variants come closest
    // (its male voices lose half their words to "SIL" and wrong words).
    voice.voice = "en-us+f2";
    voice.rate = 150;
    for (const char* s : kSentences) utterances_.push_back(Synthesize(s, voice));
  }
  static void TearDownTestSuite() {
    delete words_;
    delete phones_;
    utterances_.clear();
  }
  static Recognizer* words_;
  static Recognizer* phones_;
  static std::vector<Utterance> utterances_;
};
Recognizer* RecognizerTest::words_ = nullptr;
Recognizer* RecognizerTest::phones_ = nullptr;
std::vector<Utterance> RecognizerTest::utterances_;

TEST_F(RecognizerTest, WordModeRecognisesWordsAndTimesPhones) {
  double errors = 0, reference_words = 0, accuracy = 0, audio = 0, taken = 0;
  for (size_t i = 0; i < utterances_.size(); ++i) {
    const Recognition r = words_->Recognize(utterances_[i].audio);
    const std::vector<std::string> truth = Words(kSentences[i]);
    const std::vector<std::string> heard = RecognizedWords(r);
    std::string joined;
    for (const std::string& w : heard) joined += w + " ";
    const double wer = WordErrorRate(truth, heard);
    const double frames = FrameAccuracy(utterances_[i], r);
    std::printf("words: \"%s\" WER %.2f, viseme frame accuracy %.2f\n", joined.c_str(), wer,
                frames);
    errors += wer * truth.size(), reference_words += truth.size();
    accuracy += frames / utterances_.size();
    audio += r.duration, taken += r.seconds;
    // The phones tile the recording.
    ASSERT_FALSE(r.phones.empty());
    EXPECT_DOUBLE_EQ(r.phones.front().start, 0.0);
    EXPECT_DOUBLE_EQ(r.phones.back().end, r.duration);
    for (size_t k = 1; k < r.phones.size(); ++k)
      EXPECT_DOUBLE_EQ(r.phones[k].start, r.phones[k - 1].end);
    for (const RecognizedSegment& w : r.words) {
      EXPECT_GE(w.confidence, 0.0);
      EXPECT_LE(w.confidence, 1.0);
    }
  }
  std::printf("word mode: WER %.3f, viseme frame accuracy %.3f, %.3f s per s of audio\n",
              errors / reference_words, accuracy, taken / audio);
  EXPECT_LT(errors / reference_words, 0.45);  // 0.30 measured
  EXPECT_GT(accuracy, 0.50);                  // 0.64 measured
}

TEST_F(RecognizerTest, ADialogGuidesTheWordsAndNamesWhatTheDictionaryLacks) {
  // The first sentence with a wrong word ("dinner") and one no dictionary has ("zorblax").
  const Recognition r = words_->Recognize(
      utterances_[0].audio, "I would like to book a table for two people for dinner, zorblax.");
  EXPECT_EQ(r.unknown_dialog_words, std::vector<std::string>{"zorblax"});
  const std::vector<std::string> heard = RecognizedWords(r);
  const double wer = WordErrorRate(Words(kSentences[0]), heard);
  std::printf("with a dialog: WER %.2f\n", wer);
  EXPECT_LE(wer, 0.2);
  // The next recording without one: the decoder's own language model again.
  const Recognition plain = words_->Recognize(utterances_[0].audio);
  EXPECT_TRUE(plain.unknown_dialog_words.empty());
  EXPECT_THAT(test::ErrorOf([&] { words_->Recognize(utterances_[0].audio, "zzqx qqzx"); }),
              HasSubstr("no word the recogniser's dictionary knows"));
}

TEST_F(RecognizerTest, PhoneticModeTimesPhones) {
  double accuracy = 0, audio = 0, taken = 0;
  for (const Utterance& u : utterances_) {
    const Recognition r = phones_->Recognize(u.audio);
    EXPECT_TRUE(r.words.empty());
    const double frames = FrameAccuracy(u, r);
    std::string joined;
    for (const RecognizedSegment& p : r.phones) joined += p.label + " ";
    std::printf("phones: %s\n  viseme frame accuracy %.2f\n", joined.c_str(), frames);
    accuracy += frames / utterances_.size();
    audio += r.duration, taken += r.seconds;
  }
  std::printf("phonetic mode: viseme frame accuracy %.3f, %.3f s per s of audio\n", accuracy,
              taken / audio);
  EXPECT_GT(accuracy, 0.42);  // 0.53 measured
}

TEST_F(RecognizerTest, SilenceIsOnlySil) {
  Audio silence;
  silence.sample_rate = 16000;
  silence.samples.assign(32000, 0.0f);
  Audio hiss = silence;  // faint noise, 60 dB below full scale
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.001f);
  for (float& s : hiss.samples) s = noise(rng);
  for (const Audio& a : {silence, hiss}) {
    for (Recognizer* recognizer : {words_, phones_}) {
      const Recognition r = recognizer->Recognize(a);
      ASSERT_EQ(r.phones.size(), 1u);
      EXPECT_EQ(r.phones[0].label, "SIL");
      EXPECT_DOUBLE_EQ(r.phones[0].end, 2.0);
      for (const RecognizedSegment& w : r.words) EXPECT_EQ(w.label, "SIL");
    }
  }
}

TEST_F(RecognizerTest, WorksAt8And48KHz) {
  const Utterance& u = utterances_[1];
  const std::vector<std::string> truth = Words(kSentences[1]);
  for (int rate : {8000, 48000}) {
    const Audio audio = Resample(u.audio, rate);
    const Recognition r = words_->Recognize(audio);
    const double wer = WordErrorRate(truth, RecognizedWords(r));
    const double frames = FrameAccuracy(u, phones_->Recognize(audio));
    std::printf("%d Hz: WER %.2f, phonetic viseme frame accuracy %.2f\n", rate, wer, frames);
    EXPECT_NEAR(r.duration, u.Duration(), 1e-3);
    // 8 kHz has no sound above 4 kHz (the fricatives' cues): 0.20-0.50 and 0.34-0.43 over
    // runs; 48 kHz 0.10 and 0.42-0.45.
    EXPECT_LT(wer, rate == 8000 ? 0.7 : 0.4);
    EXPECT_GT(frames, rate == 8000 ? 0.25 : 0.32);
  }
}

TEST_F(RecognizerTest, LongRecordingsGoInChunksWithProgress) {
  // Two sentences with a pause between, in chunks shorter than either.
  Audio audio = utterances_[0].audio;
  const double second_start = audio.Duration() + 0.5;
  audio.samples.resize(audio.samples.size() + audio.sample_rate / 2, 0.0f);
  audio.samples.insert(audio.samples.end(), utterances_[2].audio.samples.begin(),
                       utterances_[2].audio.samples.end());
  RecognizerOptions options;
  options.mode = RecognizerMode::kPhonetic;
  options.chunk_seconds = 1.5;
  std::vector<double> done;
  options.progress = [&](double d, double total) {
    EXPECT_DOUBLE_EQ(total, audio.Duration());
    done.push_back(d);
  };
  const Recognition r = Recognize(audio, options);
  EXPECT_GE(done.size(), 4u);
  EXPECT_TRUE(std::is_sorted(done.begin(), done.end()));
  EXPECT_NEAR(done.back(), audio.Duration(), 1e-3);
  ASSERT_FALSE(r.phones.empty());
  EXPECT_NEAR(r.phones.back().end, audio.Duration(), 1e-9);
  // The chunks' offsets are added: the second sentence's phones are where it is.
  Utterance both = utterances_[0];
  both.audio = audio;
  for (Phoneme p : utterances_[2].phonemes) {
    p.start += second_start, p.end += second_start;
    both.phonemes.push_back(p);
  }
  both.phonemes.insert(both.phonemes.begin() + utterances_[0].phonemes.size(),
                       Phoneme{"", utterances_[0].Duration(), second_start});
  const double frames = FrameAccuracy(both, r);
  std::printf("chunked (1.5 s): viseme frame accuracy %.2f\n", frames);
  EXPECT_GT(frames, 0.45);  // 0.63 measured
}

TEST(RecognizerErrors, RefusesEmptyAndShortRecordingsAndBadOptions) {
  EXPECT_THAT(test::ErrorOf([] { Recognize(Audio{}); }), HasSubstr("empty"));
  Audio tiny;
  tiny.samples.assign(100, 0.0f);
  RecognizerOptions phonetic;
  phonetic.mode = RecognizerMode::kPhonetic;
  EXPECT_THAT(test::ErrorOf([&] { Recognize(tiny, phonetic); }), HasSubstr("too short"));
  RecognizerOptions bad;
  bad.chunk_seconds = 0.0;
  EXPECT_THAT(test::ErrorOf([&] { bad.Check(); }), HasSubstr("chunk_seconds"));
  // Over an hour (a 2-hour file): refused before decoding, not after an hour's work.
  Audio long_one;
  long_one.sample_rate = 100;
  long_one.samples.assign(100 * 7200, 0.0f);
  EXPECT_THAT(test::ErrorOf([&] { Recognize(long_one, phonetic); }),
              HasSubstr("120 minutes long; facies recognises at most 60"));
  RecognizerOptions missing;
  missing.model_dir = "/nonexistent/model";
  EXPECT_THAT(test::ErrorOf([&] { Recognizer{missing}; }),
              HasSubstr("/nonexistent/model/en-us/mdef"));
}

TEST(RecognizerErrors, ArpabetToIpa) {
  EXPECT_EQ(ArpabetToIpa("AY"), "aɪ");
  EXPECT_EQ(ArpabetToIpa("ah0"), "ə");
  EXPECT_EQ(ArpabetToIpa("AH1"), "ʌ");
  EXPECT_EQ(ArpabetToIpa("R"), "ɹ");
  EXPECT_EQ(ArpabetToIpa("SIL"), "");
  EXPECT_EQ(ArpabetToIpa("+NSN+"), "");
  EXPECT_THAT(test::ErrorOf([] { ArpabetToIpa("QQ"); }), HasSubstr("not an ARPAbet phone"));
  // Every phone is in facies' viseme table.
  for (const char* p :
       {"AA", "AE", "AH", "AO", "AW", "AY", "B",  "CH", "D", "DH", "EH", "ER", "EY",
        "F",  "G",  "HH", "IH", "IY", "JH", "K",  "L",  "M", "N",  "NG", "OW", "OY",
        "P",  "R",  "S",  "SH", "T",  "TH", "UH", "UW", "V", "W",  "Y",  "Z",  "ZH"}) {
    bool known = false;
    VisemesOfPhoneme(ArpabetToIpa(p), &known);
    EXPECT_TRUE(known) << p;
  }
}

}  // namespace
}  // namespace facies
