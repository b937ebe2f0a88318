#include "facies/anim/key_states.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "facies/anim/animation_export.h"
#include "facies/anim/timeline_io.h"
#include "facies/core/io/mesh_io.h"
#include "support/default_rig.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using test::DefaultRig;

TEST(KeyStatesTest, BlendsNeighbouringStatesLinearlyOrEased) {
  test::TempDir dir;
  Mesh a = test::MakeCube(), b = a;
  b.positions *= 3.0f;
  WriteMesh(a, dir / "a.ply");
  WriteMesh(b, dir / "b.ply");
  Timeline timeline;
  timeline.duration = 2.0;
  timeline.key_states = {{0.0, "a.ply"}, {2.0, "b.ply"}};
  KeyStates linear(timeline, dir.path(), 8);
  std::vector<float> w;
  linear.Weights(0.5, &w);
  EXPECT_FLOAT_EQ(w[0], 0.75f);
  EXPECT_FLOAT_EQ(w[1], 0.25f);
  Positions p;
  linear.Evaluate(1.0, &p);
  EXPECT_TRUE(p.isApprox(2.0f * a.positions));
  linear.Evaluate(-5.0, &p);
  EXPECT_EQ(p, a.positions);
  timeline.state_ease = StateEase::kCubic;
  KeyStates eased(timeline, dir.path(), 8);
  eased.Weights(0.5, &w);
  EXPECT_FLOAT_EQ(w[1], 0.15625f);  // s = 0.25: 3s^2 - 2s^3
  EXPECT_THAT(
      test::ErrorOf([&] { KeyStates(timeline, dir.path(), 9); }),
      ::testing::HasSubstr("a.ply: a key state needs the head's 9 vertices, this mesh has 8"));
}

TEST(KeyStatesTest, ExportAsMorphTargetsIsExact) {
  test::TempDir dir;
  Mesh wide = test::BuiltinHead();
  wide.positions.col(0) *= 1.2f;
  WriteMesh(wide, dir / "wide.glb");
  WriteMesh(test::BuiltinHead(), dir / "rest.glb");
  Timeline timeline;
  timeline.duration = 1.0;
  timeline.key_states = {{0.0, "rest.glb"}, {1.0, "wide.glb"}};
  const KeyStates states(timeline, dir.path(), test::BuiltinHead().NumVertices());
  const TimelineSampler sampler(timeline, DefaultRig());
  const GltfScene scene = MakeParamsAnimation(DefaultRig(), sampler, 4.0, &states);
  ASSERT_EQ(scene.mesh.morph_targets.size(), 2u);
  // At t = 0.5 the blend is half way: rest + 0.5 * (wide - rest) through the targets.
  Positions blended = scene.mesh.positions;
  for (size_t t = 0; t < 2; ++t)
    blended += scene.animations[0].weights(2, t) * scene.mesh.morph_targets[t].deltas;
  RigParams params;
  Positions posed;
  PoseAt(DefaultRig(), sampler, &states, 0.5, &params, &posed);
  EXPECT_LT((blended - posed).cwiseAbs().maxCoeff(), 1e-5f);
  // And the timeline keeps its key states through JSON.
  EXPECT_EQ(TimelineFromJson(TimelineToJson(timeline), "t.json"), timeline);
}

TEST(GltfImportTest, AWeightAnimationComesBackAsTracks) {
  Timeline timeline;
  timeline.duration = 1.0;
  Key a, b;
  a.value = 0.0f;
  b.time = 1.0;
  b.value = -0.8f;
  timeline.layers = {{"l",
                      LayerMode::kAdditive,
                      1.0f,
                      {},
                      {{"jaw_side", {a, b}}, {"arkit:mouthSmileLeft", {b}}},
                      {}}};
  timeline.layers[0].tracks[1].keys[0].value = 0.6f;
  const TimelineSampler sampler(timeline, DefaultRig());
  test::TempDir dir;
  WriteGltf(MakeParamsAnimation(DefaultRig(), sampler, 10.0), dir / "a.glb");
  const Timeline back = TimelineFromGltf(dir / "a.glb");
  const TimelineSampler again(back, DefaultRig());
  RigParams x, y;
  for (int f = 0; f <= 10; ++f) {
    sampler.Sample(f / 10.0, &x);
    again.Sample(f / 10.0, &y);
    for (size_t p = 0; p < x.values.size(); ++p)
      ASSERT_NEAR(x.values[p], y.values[p], 1e-6f) << f << " " << p;
  }
  EXPECT_THAT(test::ErrorOf([&] {
                WriteGltf(test::MakeCube(), dir / "still.glb");
                TimelineFromGltf(dir / "still.glb");
              }),
              ::testing::HasSubstr("still.glb: the file has no morph-weight animation"));
}

}  // namespace
}  // namespace facies
