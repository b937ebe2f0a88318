#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "facies/anim/animation_export.h"
#include "facies/anim/scene.h"
#include "support/default_rig.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using nlohmann::json;
using test::DefaultRig;

Timeline Scene() {
  return SceneFromJson(R"({"facies_scene": 1, "duration": 1, "fps": 10,
    "emotions": [{"emotion": "surprise", "start": 0.1, "end": 0.9}], "blinks": {"seed": 1, "mean_interval": 0.5}})",
                       "s.json");
}

TEST(AnimationExportTest, GltfOfRigShapesIsStructurallyValid) {
  const TimelineSampler sampler(Scene(), DefaultRig());
  const GltfScene scene = MakeParamsAnimation(DefaultRig(), sampler, 10.0);
  test::TempDir dir;
  WriteGltf(scene, dir / "a.gltf");
  const json gltf = json::parse(test::ReadBytes(dir / "a.gltf"));
  const json& mesh = gltf["meshes"][0];
  const size_t targets = mesh["primitives"][0]["targets"].size();
  ASSERT_GT(targets, 5u);
  EXPECT_EQ(mesh["extras"]["targetNames"].size(), targets);
  EXPECT_EQ(mesh["weights"].size(), targets);
  ASSERT_EQ(gltf["animations"].size(), 1u);
  const json& sampler_json = gltf["animations"][0]["samplers"][0];
  const json& input = gltf["accessors"][sampler_json["input"].get<int>()];
  const json& output = gltf["accessors"][sampler_json["output"].get<int>()];
  EXPECT_EQ(input["count"], 11);  // frames 0 .. 10 at 10 fps
  EXPECT_EQ(output["count"].get<size_t>(), 11 * targets);
  EXPECT_EQ(input["min"][0], 0.0);
  EXPECT_NEAR(input["max"][0].get<double>(), 1.0, 1e-6);
  EXPECT_EQ(gltf["animations"][0]["channels"][0]["target"]["path"], "weights");
  // Read back: the times increase and the weights match what was written.
  const GltfScene back = ReadGltf(dir / "a.gltf");
  ASSERT_EQ(back.animations.size(), 1u);
  for (size_t k = 1; k < back.animations[0].times.size(); ++k) {
    EXPECT_GT(back.animations[0].times[k], back.animations[0].times[k - 1]);
  }
  EXPECT_EQ(back.animations[0], scene.animations[0]);
  // Every target's position accessor has min and max.
  for (const json& target : mesh["primitives"][0]["targets"]) {
    const json& accessor = gltf["accessors"][target["POSITION"].get<int>()];
    EXPECT_TRUE(accessor.contains("min") && accessor.contains("max"));
  }
}

TEST(AnimationExportTest, WeightsReproduceTheRigForMuscles) {
  // One muscle-only frame: the blended targets equal the rig's own deformation.
  Timeline timeline;
  timeline.duration = 0.0;
  Key key;
  key.value = 0.6f;
  timeline.layers = {{"l",
                      LayerMode::kAdditive,
                      1.0f,
                      {},
                      {{"zygomaticus_major_left", {key}}, {"risorius_left", {key}}},
                      {}}};
  const TimelineSampler sampler(timeline, DefaultRig());
  const GltfScene scene = MakeParamsAnimation(DefaultRig(), sampler, 30.0);
  Positions blended = scene.mesh.positions;
  for (size_t t = 0; t < scene.mesh.morph_targets.size(); ++t) {
    blended += scene.animations[0].weights(0, static_cast<Eigen::Index>(t)) *
               scene.mesh.morph_targets[t].deltas;
  }
  RigParams params;
  sampler.Sample(0.0, &params);
  Positions posed;
  DefaultRig().Deform(params, &posed);
  EXPECT_LT((blended - posed).cwiseAbs().maxCoeff(), 1e-5f);
}

TEST(AnimationExportTest, BakedAndPointCache) {
  const TimelineSampler sampler(Scene(), DefaultRig());
  const GltfScene baked = MakeBakedAnimation(DefaultRig(), sampler, 5.0);
  EXPECT_EQ(baked.mesh.morph_targets.size(), 6u);
  EXPECT_EQ(baked.animations[0].interpolation, Interpolation::kStep);
  std::vector<Positions> frames;
  RigParams params;
  for (int f = 0; f < 3; ++f) {
    sampler.Sample(f * 0.3, &params);
    frames.emplace_back();
    DefaultRig().Deform(params, &frames.back());
  }
  test::TempDir dir;
  WritePointCache(frames, 30.0, dir / "a.pc2");
  const std::vector<Positions> back = ReadPointCache(dir / "a.pc2");
  ASSERT_EQ(back.size(), 3u);
  for (int f = 0; f < 3; ++f) EXPECT_EQ(back[f], frames[f]);
  EXPECT_EQ(test::ReadBytes(dir / "a.pc2").substr(0, 11), "POINTCACHE2");
  std::string cut = test::ReadBytes(dir / "a.pc2");
  test::WriteText(dir / "cut.pc2", cut.substr(0, cut.size() - 5));
  EXPECT_THAT(test::ErrorOf([&] { ReadPointCache(dir / "cut.pc2"); }),
              ::testing::HasSubstr("truncated"));
}

}  // namespace
}  // namespace facies
