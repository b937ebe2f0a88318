#include "facies/model/conformation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "facies/model/ict_head.h"
#include "facies/model/morphable_head.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

const Mesh& Head() {
  static const Mesh head = LoadBuiltinHead(FACIES_TEST_DATA_DIR);
  return head;
}

TEST(ConformationTest, NeutralValuesGiveTheHeadBackExactly) {
  std::vector<std::pair<std::string, float>> all;
  for (const ConformationParam& p : ConformationParams()) {
    all.emplace_back(p.name, p.neutral);
    EXPECT_LT(p.min, p.neutral) << p.name;
    EXPECT_GT(p.max, p.neutral) << p.name;
  }
  EXPECT_GE(all.size(), 19u);
  EXPECT_TRUE(ApplyConformation(Head(), all).positions == Head().positions);
}

TEST(ConformationTest, EachParameterAtItsLimitsChangesOnlyItsRegion) {
  for (const ConformationParam& p : ConformationParams()) {
    const std::vector<float> region = ConformationRegion(Head(), p.name);
    for (float value : {p.min, p.max}) {
      const Mesh changed = ApplyConformation(Head(), {{p.name, value}});
      float moved_inside = 0.0f;
      for (int v = 0; v < Head().NumVertices(); ++v) {
        const float d = (changed.positions.row(v) - Head().positions.row(v)).norm();
        if (region[v] == 0.0f) {
          ASSERT_EQ(d, 0.0f) << p.name << "=" << value << " moved vertex " << v << " outside";
        } else {
          moved_inside = std::max(moved_inside, d);
        }
      }
      EXPECT_GT(moved_inside, 0.05f) << p.name << "=" << value;  // at least half a millimetre
    }
  }
}

TEST(ConformationTest, ComposesWithIdentityAndKeepsTheLandmarks) {
  const MorphableHead model = MorphableHead::Load(FACIES_TEST_DATA_DIR);
  const Mesh someone = model.Sample(4);
  const Mesh shaped = ApplyConformation(someone, {{"jaw_width", 1.1f}, {"nose_length", 0.9f}});
  EXPECT_EQ(shaped.landmarks, someone.landmarks);
  const float jaw_before = (someone.positions.row(someone.GetLandmark("jaw_left_5").vertex) -
                            someone.positions.row(someone.GetLandmark("jaw_right_5").vertex))
                               .norm();
  const float jaw_after = (shaped.positions.row(shaped.GetLandmark("jaw_left_5").vertex) -
                           shaped.positions.row(shaped.GetLandmark("jaw_right_5").vertex))
                              .norm();
  EXPECT_GT(jaw_after, 1.05f * jaw_before);
}

TEST(ConformationTest, BadNamesAndValues) {
  EXPECT_THAT(test::ErrorOf([] {
                ApplyConformation(Head(), {{"jaw_widht", 1.1f}});
              }),
              HasSubstr("did you mean 'jaw_width'"));
  EXPECT_THAT(test::ErrorOf([] {
                ApplyConformation(Head(), {{"jaw_width", 3.0f}});
              }),
              HasSubstr("outside"));
  EXPECT_THAT(test::ErrorOf([] {
                ApplyConformation(test::MakeCube(), {{"scale", 1.1f}});
              }),
              HasSubstr("landmark"));
}

}  // namespace
}  // namespace facies
