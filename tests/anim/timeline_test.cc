#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>

#include "facies/anim/procedural.h"
#include "facies/anim/scene.h"
#include "facies/anim/timeline_sampler.h"
#include "facies/rig/expressions.h"
#include "support/default_rig.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using test::DefaultRig;
using ::testing::HasSubstr;

Key K(double t, float v, KeyInterpolation i = KeyInterpolation::kLinear) {
  return MakeKey(t, v, i);
}

float Param(const RigParams& p, const char* name) { return p.values[DefaultRig().FindParam(name)]; }

TEST(TimelineSamplerTest, LayersCombineInOrder) {
  Timeline timeline;
  timeline.duration = 1.0;
  timeline.layers = {
      {"base", LayerMode::kAdditive, 1.0f, {}, {{"jaw_open", {K(0, 0.2f), K(1, 0.6f)}}}, {}},
      {"more", LayerMode::kAdditive, 0.5f, {}, {{"jaw_open", {K(0, 0.2f)}}}, {}},
      {"scale", LayerMode::kMultiply, 1.0f, {}, {{"jaw_open", {K(0, 0.5f)}}}, {}},
      {"hold", LayerMode::kOverride, 0.25f, {}, {{"jaw_open", {K(0, 1.0f)}}}, {}},
  };
  const TimelineSampler sampler(timeline, DefaultRig());
  RigParams params;
  sampler.Sample(0.5, &params);
  // ((0.4 + 0.5 * 0.2) * 0.5) = 0.25, then override at 0.25: 0.75 * 0.25 + 0.25 * 1 = 0.4375.
  EXPECT_NEAR(Param(params, "jaw_open"), 0.4375f, 1e-6f);
  // Swapping the last two gives another answer: the order is the layer order.
  std::swap(timeline.layers[2], timeline.layers[3]);
  TimelineSampler(timeline, DefaultRig()).Sample(0.5, &params);
  // override: 0.75 * 0.5 + 0.25 = 0.625, then * 0.5 = 0.3125.
  EXPECT_NEAR(Param(params, "jaw_open"), 0.3125f, 1e-6f);
}

TEST(TimelineSamplerTest, ACopySamplesItsOwnTimeline) {
  Timeline timeline;
  timeline.duration = 1.0;
  timeline.layers = {
      {"base", LayerMode::kAdditive, 1.0f, {}, {{"jaw_open", {K(0, 0.2f), K(1, 0.6f)}}}, {}},
      {"hold",
       LayerMode::kOverride,
       0.5f,
       {},
       {{"jaw_open", {K(0, 1.0f)}}},
       {"", {K(0, 0.0f), K(1, 1.0f)}}},
  };
  auto original = std::make_unique<TimelineSampler>(timeline, DefaultRig());
  RigParams expected;
  original->Sample(0.5, &expected);
  const TimelineSampler copy = *original;
  TimelineSampler moved = std::move(*original);
  original.reset();  // the copies must not point into it
  RigParams params;
  copy.Sample(0.5, &params);
  EXPECT_EQ(params.values, expected.values);
  moved.Sample(0.5, &params);
  EXPECT_EQ(params.values, expected.values);
}

TEST(TimelineSamplerTest, ExpressionsAndGroups) {
  Timeline timeline;
  timeline.duration = 1.0;
  timeline.layers = {
      {"face", LayerMode::kAdditive, 1.0f, {}, {{"emotion:happiness", {K(0, 0.5f)}}}, {}},
      {"mouth only",
       LayerMode::kAdditive,
       1.0f,
       {"mouth"},
       {{"au:1", {K(0, 1.0f)}}, {"arkit:jawOpen", {K(0, 0.3f)}}},
       {}}};
  RigParams params;
  TimelineSampler(timeline, DefaultRig()).Sample(0.0, &params);
  ExpressionBuilder happy(DefaultRig());
  happy.AddEmotion(Emotion::kHappiness, 0.5f);
  EXPECT_FLOAT_EQ(Param(params, "zygomaticus_major_left"),
                  Param(happy.Finish(), "zygomaticus_major_left"));
  EXPECT_FLOAT_EQ(Param(params, "jaw_open"), 0.3f);
  EXPECT_EQ(Param(params, "frontalis_inner_left"), 0.0f);  // AU1 is a brow unit: outside "mouth"
}

// Parke's direct parameters are rig parameters: tracks animate them like any other, with
// negative values where their range has them.
TEST(TimelineSamplerTest, DirectParametersAreTracks) {
  Timeline timeline;
  timeline.duration = 1.0;
  timeline.layers = {{"direct",
                      LayerMode::kAdditive,
                      1.0f,
                      {"direct"},
                      {{"brow_arch_left", {K(0, 0.0f), K(1, 1.0f)}},
                       {"mouth_corner_right", {K(0, -1.0f)}},
                       {"jaw_open", {K(0, 0.5f)}}},
                      {}}};
  RigParams params;
  const TimelineSampler sampler(timeline, DefaultRig());
  sampler.Sample(0.5, &params);
  EXPECT_NEAR(Param(params, "brow_arch_left"), 0.5f, 1e-6f);
  EXPECT_EQ(Param(params, "mouth_corner_right"), -1.0f);
  EXPECT_EQ(Param(params, "jaw_open"), 0.0f);  // outside the "direct" group
  Positions posed;
  DefaultRig().Deform(params, &posed);
  EXPECT_GT((posed - DefaultRig().rest().positions).cwiseAbs().maxCoeff(), 0.1f);
}

TEST(TimelineSamplerTest, UnknownNamesListCloseMatches) {
  Timeline timeline;
  timeline.duration = 1.0;
  timeline.layers = {{"l", LayerMode::kAdditive, 1.0f, {}, {{"jaw_opn", {K(0, 1)}}}, {}}};
  EXPECT_THAT(
      test::ErrorOf([&] { TimelineSampler(timeline, DefaultRig()); }),
      HasSubstr(
          "layer 0 ('l'): track 'jaw_opn': unknown track 'jaw_opn'; did you mean 'jaw_open'"));
  timeline.layers[0].tracks[0].name = "emotion:joy";
  EXPECT_THAT(test::ErrorOf([&] { TimelineSampler(timeline, DefaultRig()); }),
              HasSubstr("unknown emotion 'joy'"));
  timeline.layers[0].tracks[0].name = "jaw_open";
  timeline.layers[0].groups = {"mouht"};
  EXPECT_THAT(test::ErrorOf([&] { TimelineSampler(timeline, DefaultRig()); }),
              HasSubstr("did you mean 'mouth'"));
}

TEST(TimelineSamplerTest, FramesCoverTheDurationAndClamp) {
  Timeline timeline;
  timeline.duration = 2.0;
  timeline.layers = {{"l", LayerMode::kAdditive, 1.0f, {}, {{"jaw_open", {K(0, 0), K(2, 3)}}}, {}}};
  const TimelineSampler sampler(timeline, DefaultRig());
  const auto frames = sampler.SampleFrames(30);
  ASSERT_EQ(frames.size(), 61u);
  EXPECT_EQ(Param(frames.back(), "jaw_open"), 1.0f);        // 3 clamped to the range
  EXPECT_NEAR(Param(frames[5], "jaw_open"), 0.25f, 1e-6f);  // t = 1/6 s: 3 * (1/6) / 2
}

TEST(ProceduralTest, BlinksAreSeededAndHumanlyFrequent) {
  const Track a = MakeBlinkTrack(60.0, {}), b = MakeBlinkTrack(60.0, {});
  EXPECT_EQ(a, b);
  BlinkOptions other;
  other.seed = 9;
  EXPECT_NE(MakeBlinkTrack(60.0, other), a);
  int blinks = 0;
  for (const Key& key : a.keys)
    blinks += key.value == 1.0f && key.interpolation == KeyInterpolation::kLinear;
  EXPECT_GE(blinks, 10);  // 15-20 a minute is typical; the mean interval is 3.5 s
  EXPECT_LE(blinks, 25);
  a.Validate("blinks");
  for (const Track& t : MakeSaccadeTracks(10.0, {})) t.Validate("saccades");
  const std::vector<Track> idle = MakeIdleHeadTracks(10.0, {});
  ASSERT_EQ(idle.size(), 3u);
  for (const Track& t : idle) {
    t.Validate("idle");
    for (const Key& key : t.keys) ASSERT_LE(std::abs(key.value), 0.08f + 1e-6f);
  }
  EXPECT_EQ(idle[0].keys.back().time, 10.0);
}

TEST(SceneTest, EmotionsKeysAndLife) {
  const std::string text = R"({"facies_scene": 1, "duration": 5, "fps": 24,
    "emotions": [{"emotion": "surprise", "start": 1, "end": 2}, {"emotion": "happiness", "start": 2.5, "end": 5, "intensity": 0.8}],
    "keys": {"jaw_open": [[0, 0], [1, 0.5, "linear"]]}, "blinks": {"seed": 4}})";
  const Timeline timeline = SceneFromJson(text, "scene.json");
  EXPECT_EQ(timeline.fps, 24.0);
  const TimelineSampler sampler(timeline, DefaultRig());
  RigParams params;
  sampler.Sample(1.5, &params);
  EXPECT_GT(Param(params, "frontalis_inner_left"), 0.9f);  // surprise: AU1
  sampler.Sample(4.0, &params);
  // Happiness at 0.8: AU12 at 0.8, and AU6's share of the zygomaticus on top (clamped at 1).
  EXPECT_GE(Param(params, "zygomaticus_major_left"), 0.8f);
  EXPECT_THAT(test::ErrorOf([] { SceneFromJson(R"({"facies_scene": 1})", "s.json"); }),
              HasSubstr("s.json: duration: missing"));
  EXPECT_THAT(
      test::ErrorOf([] {
        SceneFromJson(
            R"({"facies_scene": 1, "duration": 2, "keys": {"jaw_open": [[1, 0], [0.5, 1]]}})",
            "s.json");
      }),
      HasSubstr("track 'jaw_open': key 1: time 0.500000 is not after"));
}

}  // namespace
}  // namespace facies
