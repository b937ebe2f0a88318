#include "facies/anim/track.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "support/test_meshes.h"

namespace facies {
namespace {

Key K(double t, float v, KeyInterpolation i = KeyInterpolation::kLinear) {
  return MakeKey(t, v, i);
}

TEST(TrackTest, StepAndLinear) {
  const Track step{"s", {K(0, 1, KeyInterpolation::kStep), K(2, 3)}};
  EXPECT_EQ(step.Evaluate(-1), 1.0f);  // before the first key
  EXPECT_EQ(step.Evaluate(1.999), 1.0f);
  EXPECT_EQ(step.Evaluate(2), 3.0f);
  EXPECT_EQ(step.Evaluate(9), 3.0f);  // after the last
  const Track linear{"l", {K(0, 1), K(2, 3), K(3, -1)}};
  EXPECT_FLOAT_EQ(linear.Evaluate(0.5), 1.5f);
  EXPECT_FLOAT_EQ(linear.Evaluate(2.25), 2.0f);
  EXPECT_EQ(Track{}.Evaluate(1.0), 0.0f);
}

TEST(TrackTest, CubicHermiteWithCatmullRomAndGivenTangents) {
  // Keys (0, 0), (1, 1), (2, 0): Catmull-Rom slopes m0 = (1 - 0) / 1 = 1 (one-sided),
  // m1 = (0 - 0) / 2 = 0. At s = 0.5 on [0, 1]: h00 = 0.5, h10 = 0.125, h01 = 0.5,
  // h11 = -0.125, so v = 0.125 * 1 + 0.5 * 1 = 0.625.
  const Track cubic{
      "c", {K(0, 0, KeyInterpolation::kCubic), K(1, 1, KeyInterpolation::kCubic), K(2, 0)}};
  EXPECT_NEAR(cubic.Evaluate(0.5), 0.625f, 1e-6f);
  EXPECT_NEAR(cubic.Evaluate(1.0), 1.0f, 1e-6f);
  // Given tangents: out 2 at the first key, in -4 at the second, on [0, 2] (h = 2):
  // v(s=0.5) = 0.5*0 + 0.125*2*2 + 0.5*1 + (-0.125)*2*(-4) = 0.5 + 0.5 + 1 = 2.0.
  Track given{"g", {K(0, 0, KeyInterpolation::kCubic), K(2, 1)}};
  given.keys[0].out_tangent = 2.0f;
  given.keys[1].in_tangent = -4.0f;
  EXPECT_NEAR(given.Evaluate(1.0), 2.0f, 1e-6f);
}

TEST(TrackTest, BezierEasing) {
  Track track{"b", {K(0, 0, KeyInterpolation::kBezier), K(1, 10)}};
  // The default ease-in-out is symmetric: half way at half time, slow at the ends.
  EXPECT_NEAR(track.Evaluate(0.5), 5.0f, 1e-4f);
  EXPECT_LT(track.Evaluate(0.1), 1.0f);
  EXPECT_GT(track.Evaluate(0.9), 9.0f);
  // Control points on the diagonal give a straight line.
  const float straight[4] = {0.25f, 0.25f, 0.75f, 0.75f};
  std::copy(straight, straight + 4, track.keys[0].bezier);
  EXPECT_NEAR(track.Evaluate(0.3), 3.0f, 1e-4f);
}

TEST(TrackTest, TheSegmentHintNeverChangesTheValue) {
  Track track{"h", {}};
  for (int k = 0; k < 50; ++k)
    track.keys.push_back(
        K(0.1 * k, static_cast<float>(k % 7), static_cast<KeyInterpolation>(k % 4)));
  size_t hint = 0;
  for (double t : {0.0, 0.05, 0.31, 0.32, 4.0, 1.0, 1.05, -1.0, 2.2, 2.25, 9.0, 0.5}) {
    EXPECT_EQ(track.Evaluate(t, &hint), track.Evaluate(t)) << t;
  }
}

TEST(TrackTest, ValidateNamesTheKey) {
  const Track order{"jaw_open", {K(0, 0), K(1, 1), K(0.5, 0)}};
  EXPECT_THAT(
      test::ErrorOf([&] { order.Validate("t.json"); }),
      ::testing::HasSubstr(
          "t.json: track 'jaw_open': key 2: time 0.500000 is not after the previous key's"));
  const Track nan{"x", {K(0, std::nanf(""))}};
  EXPECT_THAT(test::ErrorOf([&] { nan.Validate("t.json"); }),
              ::testing::HasSubstr("key 0: the value is not finite"));
  EXPECT_EQ(KeyInterpolationFromString("cubic"), KeyInterpolation::kCubic);
}

}  // namespace
}  // namespace facies
