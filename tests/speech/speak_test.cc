#include "facies/speech/speak.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "facies/anim/timeline_io.h"
#include "facies/anim/timeline_sampler.h"
#include "facies/speech/audio.h"
#include "facies/speech/speech_formats.h"
#include "facies/speech/spoken_scene.h"
#include "support/default_rig.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using test::DefaultRig;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::vector<std::string> LayerNames(const Timeline& timeline) {
  std::vector<std::string> names;
  for (const Layer& layer : timeline.layers) names.push_back(layer.name);
  return names;
}

TEST(SpeakTest, ALineWithAnExpressionAndTheLifeOfAFace) {
  SpeakOptions options;
  options.emotions = {{"happiness", 0.5f}};
  const SpokenAnimation spoken = Speak("Hello there.", DefaultRig(), options);
  EXPECT_THAT(LayerNames(spoken.timeline), ElementsAre("expression", "life", "speech"));
  EXPECT_NEAR(spoken.timeline.duration, spoken.utterance.Duration(), 1e-9);
  EXPECT_GT(spoken.utterance.Duration(), 0.5);
  EXPECT_FALSE(spoken.visemes.segments.empty());
  EXPECT_FALSE(spoken.alignment.has_value());
  // The speech layer is the coarticulation of the utterance's visemes, nothing else.
  const Layer speech =
      Coarticulate(spoken.visemes, spoken.utterance.audio, DefaultRig(), options.coarticulation);
  Timeline alone;
  alone.layers = {speech};
  Timeline from_speak;
  from_speak.layers = {spoken.timeline.layers.back()};
  EXPECT_EQ(TimelineToJson(from_speak), TimelineToJson(alone));

  options.emotions.clear();
  options.life = LifeOptions::Still();
  EXPECT_THAT(LayerNames(Speak("Hello there.", DefaultRig(), options).timeline),
              ElementsAre("speech"));
}

TEST(SpeakTest, BadOptionsAreClearErrors) {
  SpeakOptions options;
  options.emotions = {{"hapiness", 0.5f}};
  EXPECT_THAT(test::ErrorOf([&] { Speak("Hi.", DefaultRig(), options); }), HasSubstr("hapiness"));
  options.emotions = {{"happiness", 2.0f}};
  EXPECT_THAT(test::ErrorOf([&] { Speak("Hi.", DefaultRig(), options); }),
              HasSubstr("emotions: happiness=2 is outside 0..1"));
  options.emotions.clear();
  options.synthesis.rate = 10;
  EXPECT_THAT(test::ErrorOf([&] { Speak("Hi.", DefaultRig(), options); }), HasSubstr("rate"));
}

TEST(SpeakTest, ARecordingTimesTheTranscriptAndIsTheSound) {
  SynthesisOptions other;
  other.voice = "en-us+f3";
  other.rate = 140;
  const Audio recording = Synthesize("Good morning, everyone.", other).audio;
  const SpokenAnimation spoken = Speak("Good morning, everyone.", recording, DefaultRig());
  ASSERT_TRUE(spoken.alignment.has_value());
  EXPECT_NEAR(spoken.timeline.duration, recording.Duration(), 1e-6);
  EXPECT_EQ(spoken.utterance.audio.samples.size(), recording.samples.size());
  EXPECT_THAT(spoken.notes.front(), HasSubstr("aligned the transcript's"));
}

TEST(SpeakTest, SceneLinesGoThroughTheSamePipeline) {
  // A scene's line moves the face as Speak() does, shifted to the line's start. (espeak-ng's
  // timing varies by a millisecond or so from one call to the next, so the motions are compared
  // sampled, within a tolerance.)
  SceneLine line;
  line.text = "bob";
  line.start = 0.5;
  Timeline scene;
  scene.duration = 0.1;
  SpeakLines({line}, DefaultRig(), &scene);
  SpeakOptions options;
  options.life = LifeOptions::Still();
  const SpokenAnimation spoken = Speak("bob", DefaultRig(), options);
  std::vector<std::string> scene_tracks, speak_tracks;
  for (const Track& track : scene.layers.back().tracks) scene_tracks.push_back(track.name);
  for (const Track& track : spoken.timeline.layers.back().tracks)
    speak_tracks.push_back(track.name);
  EXPECT_EQ(scene_tracks, speak_tracks);
  const TimelineSampler from_scene(scene, DefaultRig()), from_speak(spoken.timeline, DefaultRig());
  RigParams a, b;
  float largest = 0.0f, moved = 0.0f;
  for (double t = 0.0; t < spoken.timeline.duration; t += 0.01) {
    from_scene.Sample(0.5 + t, &a);
    from_speak.Sample(t, &b);
    for (size_t p = 0; p < a.values.size(); ++p) {
      largest = std::max(largest, std::abs(a.values[p] - b.values[p]));
      moved = std::max(moved, std::abs(b.values[p]));
    }
  }
  EXPECT_GT(moved, 0.3f);  // the lips close for the b's
  EXPECT_LT(largest, 0.1f * moved);
}

TEST(SpeechFormatsTest, MouthCuesAndTheSoundBesideMotion) {
  const AnimationFormats formats = SpeechAnimationFormats();
  const Animation said = Speak("Hello.", DefaultRig()).ToAnimation();
  ASSERT_NE(said.speech, nullptr);
  test::TempDir dir;
  AnimationWriteOptions options;
  AnimationWriteSummary summary =
      WriteAnimation(said, DefaultRig(), dir / "cues.tsv", options, formats);
  EXPECT_THAT(summary.description, HasSubstr("Rhubarb mouth cues"));
  EXPECT_THAT(test::ReadBytes(dir / "cues.tsv"), HasSubstr("\tX\n"));
  options.format = "rhubarb-json";
  WriteAnimation(said, DefaultRig(), dir / "cues.json", options, formats);
  EXPECT_THAT(test::ReadBytes(dir / "cues.json"), HasSubstr("\"mouthCues\""));
  // Motion formats without sound get the sound beside them.
  options = {};
  summary = WriteAnimation(said, DefaultRig(), dir / "line.json", options, formats);
  ASSERT_EQ(summary.files.size(), 2u);
  EXPECT_EQ(summary.files.back(), dir / "line.wav");
  EXPECT_NEAR(ReadAudio(dir / "line.wav").Duration(), said.sound.Duration(), 1e-3);
  options.sound_beside = false;
  EXPECT_EQ(WriteAnimation(said, DefaultRig(), dir / "quiet.json", options, formats).files.size(),
            1u);
  EXPECT_FALSE(std::filesystem::exists(dir / "quiet.wav"));
  // Mouth cues need spoken phonemes; a WAV needs a sound.
  Animation silent;
  silent.timeline = said.timeline;
  EXPECT_THAT(
      test::ErrorOf([&] { WriteAnimation(silent, DefaultRig(), dir / "x.tsv", {}, formats); }),
      HasSubstr("mouth cues are made from spoken phonemes"));
  EXPECT_THAT(
      test::ErrorOf([&] { WriteAnimation(silent, DefaultRig(), dir / "x.wav", {}, formats); }),
      HasSubstr("has no sound to write"));
  EXPECT_FALSE(std::filesystem::exists(dir / "x.tsv"));
}

TEST(SpeechFormatsTest, ReadingASceneSpeaksItsLines) {
  test::TempDir dir;
  test::WriteText(dir / "scene.json", R"({"facies_scene": 1, "duration": 1, "fps": 30,
      "say": [{"text": "Hi.", "start": 0.2}]})");
  const Animation scene = ReadAnimation(dir / "scene.json", DefaultRig(), SpeechAnimationFormats());
  EXPECT_FALSE(scene.sound.empty());
  EXPECT_EQ(scene.timeline.layers.back().name, "speech");
  // Without the speech module's formats the lines are not spoken.
  EXPECT_TRUE(ReadAnimation(dir / "scene.json", DefaultRig()).sound.empty());
}

}  // namespace
}  // namespace facies
