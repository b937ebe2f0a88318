#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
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

// The morphed positions of a scene at time t (its first animation, LINEAR): the rest plus each
// target's displacement by its weight, interpolated between the keys.
Positions MorphedAt(const GltfScene& scene, double t) {
  const MorphAnimation& animation = scene.animations.at(0);
  const std::vector<float>& times = animation.times;
  const size_t next = std::upper_bound(times.begin(), times.end(), t) - times.begin();
  const size_t k = next == 0 ? 0 : std::min(next - 1, times.size() - 1);
  const size_t k1 = std::min(k + 1, times.size() - 1);
  const double u = k1 == k ? 0.0 : std::clamp((t - times[k]) / (times[k1] - times[k]), 0.0, 1.0);
  Positions out = scene.mesh.positions;
  for (size_t i = 0; i < scene.mesh.morph_targets.size(); ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    const float w =
        static_cast<float>((1 - u) * animation.weights(static_cast<Eigen::Index>(k), c) +
                           u * animation.weights(static_cast<Eigen::Index>(k1), c));
    if (w != 0.0f) out += w * scene.mesh.morph_targets[i].deltas;
  }
  return out;
}

TEST(AnimationExportTest, LeanGltfPlaysTheSameAnimationAsTheDenseOne) {
  // Three ARKit shapes move; the other 49 stay at 0.
  Timeline timeline;
  timeline.duration = 1.0;
  timeline.fps = 10.0;
  timeline.layers = {
      {"l",
       LayerMode::kAdditive,
       1.0f,
       {},
       {{"arkit:jawOpen", {MakeKey(0.0, 0.0f), MakeKey(0.5, 0.8f), MakeKey(1.0, 0.0f)}},
        {"arkit:mouthSmileLeft", {MakeKey(0.2, 0.0f), MakeKey(0.9, 0.6f)}},
        {"arkit:eyeBlinkRight", {MakeKey(0.3, 0.0f), MakeKey(0.4, 1.0f)}}},
       {}}};
  // In memory, every target with every vertex: what the dense files held.
  const GltfScene dense = MakeArkitAnimation(DefaultRig(), timeline, 10.0);
  ASSERT_EQ(dense.mesh.morph_targets.size(), 52u);
  GltfScene lean = dense;
  EXPECT_EQ(KeepMovedTargets(&lean), 49);
  ASSERT_EQ(lean.mesh.morph_targets.size(), 3u);
  EXPECT_EQ(lean.mesh.morph_targets[0].name, "eyeBlinkRight");  // ARKit's order is kept
  EXPECT_EQ(lean.animations.at(0).weights.cols(), 3);

  test::TempDir dir;
  WriteGltf(dense, dir / "all.glb");
  WriteGltf(lean, dir / "used.glb");
  GltfWriteOptions quantized;
  quantized.quantize_morph_targets = true;
  WriteGltf(lean, dir / "used_q.glb", quantized);
  EXPECT_LT(std::filesystem::file_size(dir / "used.glb"),
            std::filesystem::file_size(dir / "all.glb"));
  EXPECT_LT(std::filesystem::file_size(dir / "used_q.glb"),
            std::filesystem::file_size(dir / "used.glb"));
  const GltfScene all_back = ReadGltf(dir / "all.glb");
  const GltfScene used_back = ReadGltf(dir / "used.glb");
  const GltfScene quantized_back = ReadGltf(dir / "used_q.glb");
  ASSERT_EQ(all_back.mesh.morph_targets.size(), 52u);
  for (size_t t = 0; t < 52; ++t) {  // sparse is exact
    EXPECT_EQ(all_back.mesh.morph_targets[t].deltas, dense.mesh.morph_targets[t].deltas) << t;
  }
  for (const double t : {0.0, 0.25, 0.4, 0.5, 0.73, 1.0}) {
    const Positions expected = MorphedAt(dense, t);
    EXPECT_LT((MorphedAt(all_back, t) - expected).cwiseAbs().maxCoeff(), 1e-5f) << t;
    EXPECT_LT((MorphedAt(used_back, t) - expected).cwiseAbs().maxCoeff(), 1e-5f) << t;
    // Half a step (2^-13 cm for these shapes) per target, by at most three weights of 1.
    EXPECT_LT((MorphedAt(quantized_back, t) - expected).cwiseAbs().maxCoeff(), 2e-4f) << t;
  }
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
