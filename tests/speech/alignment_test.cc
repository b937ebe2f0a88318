#include "facies/speech/alignment.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "facies/core/error.h"
#include "facies/speech/audio.h"
#include "facies/speech/synthesizer.h"
#include "support/lipsync_eval.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

constexpr const char* kText =
    "The quick brown fox jumps over the lazy dog, and then it runs back home to sleep.";

// A "recording" that does not sound like the reference: another voice, variant, pitch and
// rate, then silence before it, noise and a room's echo. Its true phoneme times come with it.
struct Recording {
  Audio audio;
  std::vector<double> starts;  // of the spoken phonemes, in recording time
};

Recording Record(const SynthesisOptions& voice, double offset, double stretch, float snr_db,
                 bool echo, uint64_t seed) {
  const Utterance u = Synthesize(kText, voice);
  Recording out;
  // A stretch in time: the samples replayed slower (which also lowers the pitch).
  Audio audio = u.audio;
  if (stretch != 1.0) {
    audio = Resample(u.audio, static_cast<int>(std::lround(u.audio.sample_rate * stretch)));
    audio.sample_rate = u.audio.sample_rate;
  }
  const size_t lead = static_cast<size_t>(offset * audio.sample_rate);
  out.audio.sample_rate = audio.sample_rate;
  out.audio.samples.assign(lead, 0.0f);
  out.audio.samples.insert(out.audio.samples.end(), audio.samples.begin(), audio.samples.end());
  out.audio.samples.resize(out.audio.samples.size() + audio.sample_rate / 4, 0.0f);
  if (echo) test::AddEcho(&out.audio.samples, audio.sample_rate, seed);
  test::AddNoise(&out.audio.samples, snr_db, seed + 1);
  for (const Phoneme& p : u.phonemes) {
    if (!p.IsPause()) out.starts.push_back(offset + p.start * stretch);
  }
  return out;
}

// The median error of the aligned phoneme starts against the recording's own, in seconds.
double MedianError(const Recording& recording, const AlignmentOptions& options = {}) {
  const Utterance reference = Synthesize(kText);
  AlignmentSummary summary;
  const Utterance aligned = AlignUtterance(reference, recording.audio, options, &summary);
  EXPECT_DOUBLE_EQ(aligned.Duration(), recording.audio.Duration());
  std::vector<double> starts;
  for (const Phoneme& p : aligned.phonemes) {
    if (!p.IsPause()) starts.push_back(p.start);
  }
  // The same phonemes (one language), so they pair up in order.
  EXPECT_EQ(starts.size(), recording.starts.size());
  std::vector<double> errors;
  for (size_t i = 0; i < std::min(starts.size(), recording.starts.size()); ++i)
    errors.push_back(std::abs(starts[i] - recording.starts[i]));
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  return errors[errors.size() / 2];
}

TEST(AlignmentTest, RecoversAnOffsetUnderAnotherVoiceNoiseAndEcho) {
  SynthesisOptions voice;
  voice.voice = "en-us+f3";
  voice.pitch = 75;
  EXPECT_LT(MedianError(Record(voice, 0.6, 1.0, 20.0f, true, 1)), 0.030);
}

TEST(AlignmentTest, RecoversAnotherRateAndVariant) {
  SynthesisOptions voice;
  voice.voice = "en-us+m3";
  voice.rate = 135;
  voice.pitch = 35;
  EXPECT_LT(MedianError(Record(voice, 0.3, 1.0, 25.0f, false, 2)), 0.030);
}

TEST(AlignmentTest, RecoversAStretchWithOffsetAndNoise) {
  SynthesisOptions voice;
  voice.voice = "en-us+klatt";
  voice.rate = 200;
  EXPECT_LT(MedianError(Record(voice, 0.45, 1.15, 15.0f, true, 3)), 0.030);
}

TEST(AlignmentTest, RefusesATranscriptFarLongerThanTheRecording) {
  const Utterance reference = Synthesize(kText);
  Audio short_clip;
  short_clip.samples.assign(22050, 0.01f);  // one second
  EXPECT_THAT(test::ErrorOf([&] { AlignUtterance(reference, short_clip); }),
              HasSubstr("is it the recording's transcript?"));
  Audio tiny;
  tiny.samples.assign(100, 0.0f);
  EXPECT_THAT(test::ErrorOf([&] { AlignUtterance(reference, tiny); }), HasSubstr("too short"));
}

TEST(AlignmentTest, WarnsWhenLengthsDifferMuch) {
  const Utterance reference = Synthesize(kText);
  SynthesisOptions slow;
  slow.rate = 90;
  const Utterance slower = Synthesize(kText, slow);
  AlignmentSummary summary;
  AlignUtterance(reference, slower.audio, {}, &summary);
  ASSERT_EQ(summary.warnings.size(), 1u);
  EXPECT_THAT(summary.warnings[0], HasSubstr("differ much in length"));
}

TEST(AudioTest, WavRoundTripAndResampling) {
  test::TempDir dir;
  Audio tone;
  tone.sample_rate = 16000;
  for (int i = 0; i < 16000; ++i)
    tone.samples.push_back(0.5f * std::sin(2 * M_PI * 440 * i / 16000.0));
  WriteWav(tone, dir / "tone.wav");
  const Audio back = ReadAudio(dir / "tone.wav");
  EXPECT_EQ(back.sample_rate, 16000);
  ASSERT_EQ(back.samples.size(), tone.samples.size());
  for (size_t i = 0; i < tone.samples.size(); i += 97)
    EXPECT_NEAR(back.samples[i], tone.samples[i], 1e-4f);
  const Audio up = Resample(tone, 22050);
  EXPECT_NEAR(up.Duration(), 1.0, 0.002);
  // No temporary file left beside it.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

// A header that claims two billion frames over a thousand real ones: the reader goes by what is
// there (it once reserved what the header claimed: 8 GB, a minute under ASan).
TEST(AudioTest, AHeaderThatLiesAboutItsLengthCostsNothing) {
  test::TempDir dir;
  WriteWav(Audio{std::vector<float>(1000, 0.25f), 22050}, dir / "a.wav");
  std::string bytes = test::ReadBytes(dir / "a.wav");
  const size_t data = bytes.find("data");
  ASSERT_NE(data, std::string::npos);
  const uint32_t claimed = 0xFFFFFFF0u;
  std::memcpy(&bytes[data + 4], &claimed, 4);
  const Audio audio = AudioFromBytes(bytes, "a.wav");
  EXPECT_EQ(audio.samples.size(), 1000u);
  EXPECT_NEAR(audio.samples[500], 0.25f, 1e-3f);
}

TEST(AudioTest, NotAudioIsAClearError) {
  test::TempDir dir;
  test::WriteText(dir / "notes.wav", "these are not samples\n");
  EXPECT_THAT(test::ErrorOf([&] { ReadAudio(dir / "notes.wav"); }),
              HasSubstr("notes.wav: not an audio file"));
  EXPECT_THAT(test::ErrorOf([&] { ReadAudio(dir / "missing.wav"); }),
              HasSubstr("missing.wav: no such file"));
  EXPECT_THAT(test::ErrorOf([&] {
                WriteWav(Audio{{0.0f}, 22050}, dir / "nowhere" / "x.wav");
              }),
              HasSubstr("x.wav"));
}

TEST(MfccTest, LevelAndChannelDoNotChangeNormalisedFeatures) {
  const Utterance u = Synthesize("Features for alignment.");
  Audio quiet = u.audio;
  for (float& s : quiet.samples) s *= 0.2f;
  const Eigen::MatrixXf a = Mfcc(u.audio), b = Mfcc(quiet);
  ASSERT_EQ(a.rows(), b.rows());
  EXPECT_EQ(a.cols(), 16);  // 8 coefficients and their deltas
  EXPECT_NEAR(static_cast<double>(a.rows()), (u.Duration() - 0.025) / 0.01 + 1, 2.0);
  EXPECT_LT((a - b).cwiseAbs().mean(), 0.02f);
}

}  // namespace
}  // namespace facies
