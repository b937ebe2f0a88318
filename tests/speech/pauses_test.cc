// A recording's pauses are found by its energy and made rest in its timed phonemes.
#include "facies/speech/pauses.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "facies/speech/speak.h"
#include "facies/speech/synthesizer.h"
#include "support/default_rig.h"

namespace facies {
namespace {

// Two phrases of another voice with 0.6 s of silence before, 0.5 s between and 0.5 s after,
// under noise 30 dB below the speech; the true spans of speech come with it.
struct Recording {
  Audio audio;
  std::vector<std::pair<double, double>> speech;
};

Recording Record() {
  SynthesisOptions voice;
  voice.voice = "en-us+f3";
  voice.rate = 150;
  const Utterance a = Synthesize("Bob bought a big blue balloon.", voice);
  const Utterance b = Synthesize("Mary made more muffins.", voice);
  Recording out;
  out.audio.sample_rate = a.audio.sample_rate;
  auto silence = [&](double seconds) {
    out.audio.samples.resize(out.audio.samples.size() +
                             static_cast<size_t>(seconds * out.audio.sample_rate));
  };
  auto speak = [&](const Utterance& u) {
    // The synthesiser's own leading and trailing pauses are part of the silence.
    double first = u.audio.Duration(), last = 0.0;
    for (const Phoneme& p : u.phonemes) {
      if (p.IsPause()) continue;
      first = std::min(first, p.start), last = std::max(last, p.end);
    }
    const double at = out.audio.Duration();
    out.speech.emplace_back(at + first, at + last);
    out.audio.samples.insert(out.audio.samples.end(), u.audio.samples.begin(),
                             u.audio.samples.end());
  };
  silence(0.6);
  speak(a);
  silence(0.5);
  speak(b);
  silence(0.5);
  double power = 0.0;
  for (float s : out.audio.samples) power += s * s;
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(
      0.0f, static_cast<float>(std::sqrt(power / out.audio.samples.size() / 1000.0)));
  for (float& s : out.audio.samples) s += noise(rng);
  return out;
}

bool InSpeech(const Recording& r, double t) {
  for (const auto& [a, b] : r.speech) {
    if (t >= a && t < b) return true;
  }
  return false;
}

TEST(PausesTest, FindsTheSilencesAroundAndBetweenPhrases) {
  const Recording r = Record();
  const auto pauses = FindPauses(r.audio);
  ASSERT_GE(pauses.size(), 3u);
  EXPECT_DOUBLE_EQ(pauses.front().first, 0.0);
  EXPECT_NEAR(pauses.back().second, r.audio.Duration(), 1e-9);
  for (const auto& [a, b] : pauses) {
    EXPECT_FALSE(InSpeech(r, 0.5 * (a + b))) << a << ".." << b;
  }
}

// How many of the recording's silent 10 ms frames (50 ms from any speech) are pauses.
std::pair<int, int> SilenceAsRest(const Recording& r, const Utterance& u) {
  int silent = 0, rest = 0;
  for (double t = 0.005; t < r.audio.Duration(); t += 0.01) {
    if (InSpeech(r, t - 0.05) || InSpeech(r, t + 0.05)) continue;
    ++silent;
    for (const Phoneme& p : u.phonemes) {
      if (t >= p.start && t < p.end) rest += p.IsPause();
    }
  }
  return {rest, silent};
}

TEST(PausesTest, ARecordingsSilencesAreRestWithItsTranscript) {
  const Recording r = Record();
  const char* text = "Bob bought a big blue balloon. Mary made more muffins.";
  const SpokenAnimation said = Speak(text, r.audio, test::DefaultRig());
  const auto [rest, silent] = SilenceAsRest(r, said.utterance);
  // The aligned transcript alone (pauses longer than the recording: none carved).
  SpeakOptions uncarved;
  uncarved.pauses.min_seconds = 10.0;
  uncarved.pauses.margin_seconds = 0.0;
  const auto [rest_before, silent_before] =
      SilenceAsRest(r, Speak(text, r.audio, test::DefaultRig(), uncarved).utterance);
  std::printf("%d of %d silent frames are pauses (%d without carving)\n", rest, silent,
              rest_before);
  ASSERT_GT(silent, 100);
  EXPECT_GE(rest, 0.9 * silent);
  EXPECT_LT(rest_before, rest);
  // The phonemes still tile the recording, and the words' bilabials are still there.
  const std::vector<Phoneme>& phonemes = said.utterance.phonemes;
  for (size_t k = 1; k < phonemes.size(); ++k)
    EXPECT_DOUBLE_EQ(phonemes[k].start, phonemes[k - 1].end);
  int bilabials = 0;
  for (const Phoneme& p : phonemes) bilabials += p.ipa == "b" || p.ipa == "m";
  EXPECT_GE(bilabials, 9);
}

}  // namespace
}  // namespace facies
