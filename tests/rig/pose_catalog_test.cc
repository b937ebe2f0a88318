#include "facies/rig/pose_catalog.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "facies/rig/expressions.h"
#include "support/default_rig.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using test::DefaultRig;
using ::testing::HasSubstr;

TEST(PoseCatalogTest, WholeCataloguesInTheirOrder) {
  const Rig& rig = DefaultRig();
  const std::vector<NamedPose> aus = CatalogPoses(rig, PoseCatalog::kActionUnits);
  ASSERT_EQ(aus.size(), kFacsActionUnits.size());
  EXPECT_EQ(aus.front().label, "AU1");
  EXPECT_EQ(CatalogPoses(rig, PoseCatalog::kEmotions).size(), kEmotions.size());
  EXPECT_EQ(CatalogPoses(rig, PoseCatalog::kArkit).size(), 52u);
  EXPECT_EQ(CatalogPoses(rig, PoseCatalog::kVisemes).size(), VisemeNames().size());
  // Every pose moves the face, and a named one is the expression builder's.
  for (const NamedPose& pose : aus)
    EXPECT_NE(pose.params.values, rig.Neutral().values) << pose.label;
  ExpressionBuilder builder(rig);
  builder.AddEmotion(Emotion::kHappiness, 1.0f);
  EXPECT_EQ(CatalogPoses(rig, PoseCatalog::kEmotions, {"happiness"}).front().params.values,
            builder.Finish().values);
}

TEST(PoseCatalogTest, ParametersAtTheirLimitsAndGroupsForTheirParameters) {
  const Rig& rig = DefaultRig();
  const std::vector<NamedPose> jaw = CatalogPoses(rig, PoseCatalog::kParams, {"jaw_open"});
  ASSERT_EQ(jaw.size(), 1u);  // no negative range: one tile
  EXPECT_EQ(jaw.front().params.values[rig.FindParam("jaw_open")],
            rig.params()[rig.FindParam("jaw_open")].max);
  // The direct group: seven parameters that go both ways, each at both limits.
  const std::vector<NamedPose> direct = CatalogPoses(rig, PoseCatalog::kParams, {"direct"});
  ASSERT_EQ(direct.size(), 14u);
  EXPECT_THAT(direct[0].label, HasSubstr(" +"));
  EXPECT_THAT(direct[1].label, HasSubstr(" -"));
  EXPECT_THAT(test::ErrorOf([&] { CatalogPoses(rig, PoseCatalog::kParams, {"jaw_opn"}); }),
              HasSubstr("unknown parameter or group 'jaw_opn'; did you mean 'jaw_open'"));
  EXPECT_THAT(test::ErrorOf([&] { CatalogPoses(rig, PoseCatalog::kEmotions, {"glee"}); }),
              HasSubstr("glee"));
}

}  // namespace
}  // namespace facies
