#include "facies/rig/expressions.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "facies/model/ict_head.h"
#include "support/default_rig.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

using test::DefaultRig;

TEST(ActionUnitTest, ParsesNamesSidesAndIntensities) {
  const ActionUnit l12 = ParseActionUnit("L12", "C");
  EXPECT_EQ(l12.number, 12);
  EXPECT_EQ(l12.side, 'L');
  EXPECT_FLOAT_EQ(l12.intensity, 0.6f);
  EXPECT_EQ(ParseActionUnit("AU4", "0.25").number, 4);
  EXPECT_FLOAT_EQ(ParseActionUnit("R14", "").intensity, 1.0f);
  EXPECT_FLOAT_EQ(FacsIntensity("A"), 0.2f);
  EXPECT_FLOAT_EQ(FacsIntensity("E"), 1.0f);
  EXPECT_THAT(test::ErrorOf([] { ParseActionUnit("X12", ""); }),
              HasSubstr("expected a number such as 12"));
  EXPECT_THAT(test::ErrorOf([] { FacsIntensity("F"); }), HasSubstr("a FACS letter A-E"));
}

TEST(ExpressionsTest, TheDefaultRigDefinesEveryActionUnitAndArkitShape) {
  const RigSpec& spec = DefaultRig().spec();
  std::set<std::string> units;
  for (const auto& [number, config] : spec.action_units) units.insert(number);
  for (int number : kFacsActionUnits)
    EXPECT_TRUE(units.count(std::to_string(number))) << "AU" << number;
  ASSERT_EQ(ArkitBlendshapeNames().size(), 52u);
  std::set<std::string> arkit;
  for (const auto& [name, config] : spec.arkit) arkit.insert(name);
  EXPECT_EQ(arkit,
            std::set<std::string>(ArkitBlendshapeNames().begin(), ArkitBlendshapeNames().end()));
  // Every table entry names a real parameter with a value in its range.
  ExpressionBuilder builder(DefaultRig());
  for (const auto& [number, config] : spec.action_units)
    builder.AddActionUnit({std::stoi(number), 1.0f, 0});
  for (const std::string& name : ArkitBlendshapeNames()) builder.AddArkit(name, 1.0f);
}

TEST(ExpressionsTest, OneSidedUnitsMoveOneSide) {
  const Rig& rig = DefaultRig();
  for (const char* au : {"L12", "R12", "L46", "R46"}) {
    ExpressionBuilder builder(rig);
    builder.AddActionUnit(ParseActionUnit(au, "1"));
    const Mesh posed = rig.Pose(builder.Finish());
    const float sign = au[0] == 'L' ? 1.0f : -1.0f;  // the subject's left is +x
    // As in the kit's measured one-sided smile, the lips carry a little of the motion across
    // the midline and to the other corner, hardly more.
    float moved_own = 0.0f, moved_near = 0.0f, moved_far = 0.0f;
    for (int v = 0; v < posed.NumVertices(); ++v) {
      const float d = (posed.positions.row(v) - rig.rest().positions.row(v)).norm();
      const float x = sign * rig.rest().positions(v, 0);
      if (x > 0.5f) moved_own = std::max(moved_own, d);
      if (x < -0.5f && x > -2.0f) moved_near = std::max(moved_near, d);
      if (x < -2.0f) moved_far = std::max(moved_far, d);
    }
    EXPECT_GT(moved_own, 0.1f) << au;
    EXPECT_LT(moved_near, 0.3f * moved_own) << au;
    EXPECT_LT(moved_far, 0.1f * moved_own) << au;
  }
}

TEST(ExpressionsTest, EmotionsAreTheirActionUnits) {
  const Rig& rig = DefaultRig();
  ExpressionBuilder happy(rig), units(rig);
  happy.AddEmotion(Emotion::kHappiness, 0.7f);
  units.AddActionUnit({6, 0.7f, 0});
  units.AddActionUnit({12, 0.7f, 0});
  EXPECT_EQ(happy.Finish().values, units.Finish().values);
  EXPECT_EQ(EmotionActionUnits(Emotion::kSurprise, 1.0f).size(), 4u);
  // AU5 at full: EMFACS also lists 1+2+5+26; with 5B the lids would still hide the irises' tops.
  EXPECT_FLOAT_EQ(EmotionActionUnits(Emotion::kSurprise, 1.0f)[2].intensity, 1.0f);
  EXPECT_EQ(EmotionActionUnits(Emotion::kContempt, 1.0f)[0].side, 'R');
  EXPECT_TRUE(EmotionActionUnits(Emotion::kNeutral, 1.0f).empty());
  for (Emotion e : kEmotions) EXPECT_EQ(EmotionFromString(ToString(e)), e);
  EXPECT_THAT(test::ErrorOf([] { EmotionFromString("joy"); }), HasSubstr("unknown emotion 'joy'"));
}

TEST(ExpressionsTest, SumsAreClampedToRanges) {
  const Rig& rig = DefaultRig();
  ExpressionBuilder builder(rig);
  builder.AddActionUnit({26, 1.0f, 0});
  builder.AddActionUnit({27, 1.0f, 0});  // jaw_open 0.5 + 1.0
  EXPECT_EQ(builder.Finish().values[rig.FindParam("jaw_open")], 1.0f);
  EXPECT_THAT(test::ErrorOf([&] { builder.AddArkit("jawopen", 1.0f); }),
              HasSubstr("did you mean 'jawOpen'"));
  EXPECT_THAT(test::ErrorOf([&] {
                builder.AddActionUnit({99, 1.0f, 0});
              }),
              HasSubstr("unknown action unit '99'"));
}

}  // namespace
}  // namespace facies
