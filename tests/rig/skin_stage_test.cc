// Producers after the rig's geometric stages (skin_stage.h): they run last, in the order added,
// on the whole posed skin, and what they return is the pose.
#include "facies/rig/skin_stage.h"

#include <gtest/gtest.h>

#include <memory>

#include "facies/core/adjacency.h"
#include "facies/model/ict_head.h"
#include "facies/rig/rig.h"
#include "support/default_rig.h"

namespace facies {
namespace {

// Keeps a copy of the skin it was given and the pool it ran with.
class Recorder : public SkinStage {
 public:
  void Apply(const Rig&, const RigParams& params, Positions* positions, ThreadPool* pool) override {
    seen = *positions;
    seen_params = params.values;
    seen_pool = pool;
    ++calls;
  }
  Positions seen;
  std::vector<float> seen_params;
  ThreadPool* seen_pool = nullptr;
  int calls = 0;
};

// One Jacobi step of umbrella smoothing (each vertex moves `lambda` of the way to the mean of its
// polygon neighbours) over the skin near the mouth corners: a small real producer. Its buffers
// are made once, so Apply allocates nothing.
class SmoothMouthCorners : public SkinStage {
 public:
  SmoothMouthCorners(const Rig& rig, float lambda) : lambda_(lambda) {
    const Mesh& rest = rig.rest();
    neighbors_ = VertexNeighbors(rest);
    const float radius = 0.15f * rig.face_scale();
    for (IctLandmark corner : {kLeftMouthCorner, kRightMouthCorner}) {
      const Vec3f at = rest.positions.row(IctLandmarkVertex(corner));
      for (int32_t v : rest.GetPart(ict_part::kFace).vertices) {
        if ((Vec3f(rest.positions.row(v)) - at).norm() < radius) region.push_back(v);
      }
    }
    smoothed_.resize(static_cast<Eigen::Index>(region.size()), 3);
  }
  void Apply(const Rig&, const RigParams&, Positions* positions, ThreadPool*) override {
    for (size_t i = 0; i < region.size(); ++i) {
      const int v = region[i];
      Vec3f mean = Vec3f::Zero();
      for (int32_t n : neighbors_[v]) mean += positions->row(n).transpose();
      mean /= static_cast<float>(neighbors_[v].size());
      const Vec3f p = positions->row(v);
      smoothed_.row(static_cast<Eigen::Index>(i)) = (p + lambda_ * (mean - p)).transpose();
    }
    for (size_t i = 0; i < region.size(); ++i)
      positions->row(region[i]) = smoothed_.row(static_cast<Eigen::Index>(i));
  }
  std::vector<int32_t> region;

 private:
  float lambda_;
  Adjacency neighbors_;
  Positions smoothed_;
};

// A pose that every geometric stage takes part in.
RigParams EveryStage(const Rig& rig) {
  RigParams params = rig.Neutral();
  for (const auto& [name, value] : {std::pair<const char*, float>{"zygomaticus_major_left", 1.0f},
                                    {"orbicularis_oris", 0.4f},
                                    {"jaw_open", 0.6f},
                                    {"tongue_out", 0.5f},
                                    {"eyelid_blink_left", 1.0f},
                                    {"eye_yaw_right", 0.5f},
                                    {"head_yaw", 0.3f},
                                    {"head_pitch", -0.2f}}) {
    const int index = rig.FindParam(name);
    EXPECT_GE(index, 0) << name;
    params.values[index] = value;
  }
  const RigParamRange& direct = rig.param_layout().back();
  EXPECT_EQ(direct.stage, "direct");
  if (direct.count > 0) params.values[direct.first] = 0.5f;
  return params;
}

TEST(SkinStageTest, RunsAfterEveryGeometricStageOnThePosedSkin) {
  const Rig& plain = test::DefaultRig();
  const RigParams params = EveryStage(plain);
  Positions geometric;
  plain.Deform(params, &geometric);

  Rig rig = plain;
  auto recorder = std::make_shared<Recorder>();
  rig.AddSkinStage(recorder);
  Positions posed;
  rig.Deform(params, &posed);
  EXPECT_EQ(recorder->calls, 1);
  EXPECT_EQ(recorder->seen_params, params.values);
  EXPECT_EQ(recorder->seen_pool, nullptr);
  EXPECT_EQ((recorder->seen - geometric).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_EQ((posed - geometric).cwiseAbs().maxCoeff(), 0.0f);

  // With a pool the stage runs once, after every range, and gets the pool.
  ThreadPool pool(2);
  rig.Deform(params, &posed, &pool);
  EXPECT_EQ(recorder->calls, 2);
  EXPECT_EQ(recorder->seen_pool, &pool);
  EXPECT_EQ((recorder->seen - geometric).cwiseAbs().maxCoeff(), 0.0f);
}

TEST(SkinStageTest, ASmoothingStageRefinesItsRegionOnly) {
  const Rig& plain = test::DefaultRig();
  const RigParams params = EveryStage(plain);
  Positions geometric;
  plain.Deform(params, &geometric);

  Rig rig = plain;
  auto smooth = std::make_shared<SmoothMouthCorners>(rig, 0.5f);
  ASSERT_GT(smooth->region.size(), 20u);
  rig.AddSkinStage(smooth);
  Positions posed;
  rig.Deform(params, &posed);
  const float* data = posed.data();
  rig.Deform(params, &posed);
  EXPECT_EQ(posed.data(), data);  // still nothing allocated per frame

  // The expected result, from the geometric pose.
  const Adjacency neighbors = VertexNeighbors(rig.rest());
  std::vector<bool> in_region(geometric.rows(), false);
  for (int32_t v : smooth->region) in_region[v] = true;
  float moved = 0.0f;
  for (int v = 0; v < geometric.rows(); ++v) {
    if (!in_region[v]) {
      ASSERT_EQ(posed.row(v), geometric.row(v)) << v;
      continue;
    }
    Vec3f mean = Vec3f::Zero();
    for (int32_t n : neighbors[v]) mean += geometric.row(n).transpose();
    mean /= static_cast<float>(neighbors[v].size());
    const Vec3f p = geometric.row(v);
    EXPECT_LT((Vec3f(posed.row(v)) - (p + 0.5f * (mean - p))).norm(), 1e-5f) << v;
    moved = std::max(moved, (Vec3f(posed.row(v)) - p).norm());
  }
  EXPECT_GT(moved, 1e-3f);  // cm: it did smooth the smiling corner
}

TEST(SkinStageTest, StagesRunInTheOrderAddedAndPoseUsesThem) {
  Rig rig = test::DefaultRig();
  auto smooth = std::make_shared<SmoothMouthCorners>(rig, 1.0f);
  auto recorder = std::make_shared<Recorder>();
  rig.AddSkinStage(smooth);
  rig.AddSkinStage(recorder);
  ASSERT_EQ(rig.skin_stages().size(), 2u);
  const RigParams params = EveryStage(rig);
  const Mesh posed = rig.Pose(params);
  // The recorder, second, saw what the smoothing left, and that is the pose.
  EXPECT_EQ((recorder->seen - posed.positions).cwiseAbs().maxCoeff(), 0.0f);
  Positions geometric;
  test::DefaultRig().Deform(params, &geometric);
  EXPECT_GT((recorder->seen - geometric).cwiseAbs().maxCoeff(), 1e-3f);
  // Copies share the stages (skin_stage.h: lifetime).
  const Rig copy = rig;
  EXPECT_EQ(copy.skin_stages()[1].get(), recorder.get());
  EXPECT_TRUE(test::DefaultRig().skin_stages().empty());
}

}  // namespace
}  // namespace facies
