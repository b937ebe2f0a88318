#include "facies/speech/spoken_scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "facies/anim/timeline_sampler.h"
#include "facies/model/ict_head.h"
#include "support/default_rig.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using test::DefaultRig;
using ::testing::HasSubstr;

TEST(SpokenSceneTest, SpeechOwnsTheMouthOnlyWhileALineIsSpoken) {
  const Rig& rig = DefaultRig();
  Timeline timeline;
  timeline.duration = 4.0;
  // Below the speech: the jaw held half open all along, and a smile.
  timeline.layers.push_back(
      {"keys",
       LayerMode::kAdditive,
       1.0f,
       {},
       {{"jaw_open", {MakeKey(0.0, 0.5f)}}, {"emotion:happiness", {MakeKey(0.0, 0.6f)}}},
       {}});
  SceneLine line;
  line.text = "bob";
  line.start = 1.0;
  const Audio sound = SpeakLines({line}, rig, &timeline);
  EXPECT_NEAR(sound.Duration(), 4.0, 1e-3);
  const Utterance u = Synthesize("bob");
  const TimelineSampler sampler(timeline, rig);
  const int jaw = rig.FindParam("jaw_open");
  RigParams params;
  sampler.Sample(0.5, &params);
  EXPECT_NEAR(params.values[jaw], 0.5f, 1e-4f);  // before the line: the scene's jaw
  sampler.Sample(1.0 + u.Duration() + 0.5, &params);
  EXPECT_NEAR(params.values[jaw], 0.5f, 1e-4f);  // after it
  // During it the lips close at each b, over the smile.
  for (const VisemeSegment& s : ToVisemes(u.phonemes).segments) {
    if (s.viseme != Viseme::kPP) continue;
    sampler.Sample(1.0 + s.Centre(), &params);
    Positions posed;
    rig.Deform(params, &posed);
    const Vec3f upper = posed.row(IctLandmarkVertex(IctLandmark::kUpperLipInnerCenter));
    const Vec3f lower = posed.row(IctLandmarkVertex(IctLandmark::kLowerLipInnerCenter));
    EXPECT_LT(10.0f * (upper - lower).norm(), 1.0f) << s.Centre();
    EXPECT_GT(params.values[rig.FindParam("zygomaticus_major_left")], 0.3f);  // still smiling
  }
  // The sound is the line's voice at its start.
  const size_t at = static_cast<size_t>(1.0 * sound.sample_rate);
  float before = 0.0f, during = 0.0f;
  for (size_t i = 0; i < at; ++i) before = std::max(before, std::abs(sound.samples[i]));
  for (size_t i = at; i < at + u.audio.samples.size(); ++i)
    during = std::max(during, std::abs(sound.samples[i]));
  EXPECT_EQ(before, 0.0f);
  EXPECT_GT(during, 0.05f);
}

TEST(SpokenSceneTest, LinesAreParsedWithTheirFieldsChecked) {
  const auto lines = ParseSceneLines(
      R"({"facies_scene": 1, "say": [{"text": "Hi.", "start": 1.5, "voice": "de", "rate": 150}]})",
      "s.json");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].synthesis.voice, "de");
  EXPECT_EQ(lines[0].synthesis.rate, 150);
  EXPECT_DOUBLE_EQ(lines[0].start, 1.5);
  EXPECT_TRUE(ParseSceneLines(R"({"facies_scene": 1})", "s.json").empty());
  EXPECT_THAT(test::ErrorOf([] { ParseSceneLines(R"({"say": [{"start": 1}]})", "s.json"); }),
              HasSubstr("s.json: say[0].text: missing (expected a string)"));
  EXPECT_THAT(
      test::ErrorOf([] { ParseSceneLines(R"({"say": [{"text": "a", "rate": 9}]})", "s.json"); }),
      HasSubstr("s.json: say[0]: rate"));
}

}  // namespace
}  // namespace facies
