#include "facies/rig/blendshapes.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "facies/core/io/gltf.h"
#include "facies/model/ict_head.h"
#include "facies/rig/expressions.h"
#include "facies/rig/landmark_fit.h"
#include "support/default_rig.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

using test::DefaultRig;

TEST(BlendshapesTest, ArkitTargetsAreNamedAsArkitNamesThemAndReadBack) {
  const Mesh mesh = MakeBlendshapes(DefaultRig(), BlendshapeSet::kArkit);
  ASSERT_EQ(mesh.morph_targets.size(), 52u);
  for (size_t i = 0; i < 52; ++i) EXPECT_EQ(mesh.morph_targets[i].name, ArkitBlendshapeNames()[i]);
  // A target is the pose at full weight, less the rest.
  ExpressionBuilder builder(DefaultRig());
  builder.AddArkit("jawOpen", 1.0f);
  const Mesh open = DefaultRig().Pose(builder.Finish());
  const MorphTarget* jaw = mesh.FindMorphTarget("jawOpen");
  ASSERT_NE(jaw, nullptr);
  EXPECT_LT((open.positions - mesh.positions - jaw->deltas).cwiseAbs().maxCoeff(), 1e-5f);
  test::TempDir dir;
  WriteGltf(mesh, dir / "arkit.glb");
  EXPECT_EQ(DescribeDifference(mesh, ReadGltf(dir / "arkit.glb").mesh), "");
}

TEST(BlendshapesTest, EverySetHasItsShapes) {
  EXPECT_EQ(MakeBlendshapes(DefaultRig(), BlendshapeSet::kActionUnits).morph_targets.size(),
            kFacsActionUnits.size());
  const Mesh params = MakeBlendshapes(DefaultRig(), BlendshapeSet::kParams);
  EXPECT_NE(params.FindMorphTarget("jaw_side_min"), nullptr);
  EXPECT_EQ(BlendshapeSetFromString("aus"), BlendshapeSet::kActionUnits);
  EXPECT_THAT(test::ErrorOf([] { BlendshapeSetFromString("visemes"); }),
              HasSubstr("unknown blendshape set"));
}

TEST(LandmarkFitTest, NamesOrPointsInAnyOrder) {
  const Mesh head = test::BuiltinHead();
  Mesh bare = head;
  bare.landmarks.clear();
  nlohmann::json by_name, by_order = nlohmann::json::array();
  for (const Landmark& l : head.landmarks) {
    const auto p = head.positions.row(l.vertex);
    by_name["landmarks"][l.name] = {p.x(), p.y(), p.z()};
    by_order.push_back(l.vertex);
  }
  ApplyLandmarkJson(by_name.dump(), "named.json", &bare);
  EXPECT_EQ(bare.landmarks, head.landmarks);
  bare.landmarks.clear();
  ApplyLandmarkJson(nlohmann::json{{"landmarks", by_order}}.dump(), "ordered.json", &bare);
  EXPECT_EQ(bare.landmarks, head.landmarks);
}

TEST(LandmarkFitTest, ErrorsNameTheLandmark) {
  Mesh mesh = test::BuiltinHead();
  nlohmann::json partial;
  partial["landmarks"]["nose_tip"] = 4857;
  EXPECT_THAT(test::ErrorOf([&] { ApplyLandmarkJson(partial.dump(), "l.json", &mesh); }),
              HasSubstr("l.json: landmarks: 'jaw_right_0' is missing (all 68 are needed)"));
  partial["landmarks"]["nose_tipp"] = 1;
  EXPECT_THAT(test::ErrorOf([&] { ApplyLandmarkJson(partial.dump(), "l.json", &mesh); }),
              HasSubstr("unknown landmark 'nose_tipp'; did you mean 'nose_tip'"));
  nlohmann::json far = {{"landmarks", std::vector<int>(68, 999999)}};
  EXPECT_THAT(test::ErrorOf([&] { ApplyLandmarkJson(far.dump(), "l.json", &mesh); }),
              HasSubstr("l.json: landmarks[0] (jaw_right_0): vertex 999999 is out of range"));
}

}  // namespace
}  // namespace facies
