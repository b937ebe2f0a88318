// The live session on simulated time: clauses, lines heard in turn, and barge-in blending from
// the old line to the new one with no jump in the face or click in the sound.
#include "facies/live/live_session.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "facies/core/error.h"
#include "support/default_rig.h"

namespace facies {
namespace {

using ::testing::ElementsAre;

TEST(SplitClausesTest, CutsWhereAListenerHearsABreak) {
  EXPECT_THAT(SplitClauses("Hello there, how are you? Fine."),
              ElementsAre("Hello there,", "how are you?", "Fine."));
  EXPECT_THAT(SplitClauses("It costs 3.50 dollars"), ElementsAre("It costs 3.50 dollars"));
  EXPECT_THAT(SplitClauses("  one;two  "), ElementsAre("one;two"));
  EXPECT_THAT(SplitClauses(" , . "), ElementsAre(",", "."));
  EXPECT_TRUE(SplitClauses("   ").empty());
}

LiveSessionOptions StillOptions(double blend) {
  LiveSessionOptions options;
  options.life = LifeOptions::Still();
  options.blend_seconds = blend;
  return options;
}

// The largest change of any parameter from one 60 Hz frame to the next over [begin, end).
float LargestStep(LiveSession& session, double begin, double end) {
  RigParams a, b;
  session.Pose(begin, &a);
  float largest = 0.0f;
  for (double t = begin + 1.0 / 60.0; t < end; t += 1.0 / 60.0) {
    session.Pose(t, &b);
    for (size_t i = 0; i < a.values.size(); ++i)
      largest = std::max(largest, std::abs(b.values[i] - a.values[i]));
    a = b;
  }
  return largest;
}

TEST(LiveSessionTest, BargeInBlendsWithoutAJump) {
  const Rig& rig = test::DefaultRig();
  const LiveSessionOptions options = StillOptions(0.1);
  const auto first = SpeakClause("Aaaah, what a wonderful open sound", rig, options);
  const auto second = SpeakClause("Mmm.", rig, options);
  // Cut the first line where its jaw is most open, so that a cut without blending would jump.
  RigParams pose;
  double cut = 0.0;
  float widest = -1.0f;
  const int jaw = rig.FindParam("jaw_open");
  for (double t = 0.0; t < first->duration; t += 1.0 / 60.0) {
    first->motion.Sample(t, &pose);
    if (pose.values[jaw] > widest) widest = pose.values[jaw], cut = t;
  }
  ASSERT_GT(widest, 0.2f);
  cut = std::round(cut * 60.0) / 60.0;

  LiveSession blended(rig, options);
  LiveSession hard(rig, StillOptions(0.0));
  for (LiveSession* s : {&blended, &hard}) {
    EXPECT_EQ(s->StartLine(first, 1, 0.0), 1);
    EXPECT_EQ(s->StartLine(second, 1, cut), 2);
    EXPECT_EQ(s->current_line(), 2);
  }
  // The speech's own largest frame-to-frame step, before the cut.
  const float speech_step = LargestStep(blended, 0.0, cut);
  const float blended_step = LargestStep(blended, cut - 1.0 / 60.0, cut + 0.2);
  const float hard_step = LargestStep(hard, cut - 1.0 / 60.0, cut + 0.2);
  EXPECT_GT(hard_step, 0.15f) << "cutting without a blend jumps";
  EXPECT_LE(blended_step, std::max(speech_step, 0.5f * hard_step))
      << "the blend moves no faster than speech (hard cut: " << hard_step << ")";
  // After the blend, the new line alone.
  RigParams a, b;
  blended.Pose(cut + 0.15, &a);
  second->motion.Sample(0.15, &b);
  for (size_t i = 0; i < a.values.size(); ++i) EXPECT_NEAR(a.values[i], b.values[i], 1e-5);

  // The sound: the old line fades over the blend, no click (no step larger than the voice's).
  const int rate = blended.sample_rate();
  const int64_t cut_sample = std::llround(cut * rate);
  std::vector<float> sound(static_cast<size_t>(rate * 0.3));
  blended.Sound(cut_sample - rate / 10, sound);
  float voice_step = 0.0f, cut_step = 0.0f;
  const size_t before = static_cast<size_t>(rate / 10);
  for (size_t i = 1; i < sound.size(); ++i) {
    const float step = std::abs(sound[i] - sound[i - 1]);
    float& largest = i < before ? voice_step : cut_step;
    largest = std::max(largest, step);
  }
  EXPECT_LE(cut_step, std::max(voice_step, 0.05f) * 1.5f);
  // 0.1 s after the cut, only the new line is heard.
  std::vector<float> late(100), alone(100);
  blended.Sound(cut_sample + rate / 10 + 10, late);
  for (size_t i = 0; i < alone.size(); ++i) {
    const int64_t s = rate / 10 + 10 + static_cast<int64_t>(i);
    alone[i] =
        s < static_cast<int64_t>(second->audio.samples.size()) ? second->audio.samples[s] : 0.0f;
    EXPECT_NEAR(late[i], alone[i], 1e-6);
  }
}

TEST(LiveSessionTest, ClausesFollowOneAnotherAndTheLineEndsAtRest) {
  const Rig& rig = test::DefaultRig();
  const LiveSessionOptions options = StillOptions(0.1);
  LiveSession session(rig, options);
  EXPECT_FALSE(session.Speaking(0.0));
  const auto a = SpeakClause("One,", rig, options);
  const auto b = SpeakClause("two.", rig, options);
  session.StartLine(a, 2, 1.0);
  EXPECT_TRUE(session.AwaitsClauses());
  session.ContinueLine(b, 1.2);  // given early: it waits for the first to end
  EXPECT_FALSE(session.AwaitsClauses());
  EXPECT_NEAR(session.QueuedUntil(), 1.0 + a->duration + b->duration, 1e-9);
  EXPECT_TRUE(session.Speaking(1.0 + a->duration + 0.01));
  const double end = session.QueuedUntil();
  EXPECT_FALSE(session.Speaking(end + 0.2));
  RigParams rest;
  session.Pose(end + 0.2, &rest);
  for (float v : rest.values) EXPECT_EQ(v, 0.0f);
  // The sound of the second clause starts where the first's ended.
  std::vector<float> sound(100);
  const int64_t at = std::llround((1.0 + a->duration) * session.sample_rate());
  session.Sound(at, sound);
  for (size_t i = 0; i < sound.size(); ++i) EXPECT_FLOAT_EQ(sound[i], b->audio.samples[i]);
}

TEST(LiveSessionTest, OptionsNameTheField) {
  LiveSessionOptions options;
  options.blend_seconds = -1.0;
  EXPECT_THAT([&] { options.Check(); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("blend_seconds")));
}

}  // namespace
}  // namespace facies
