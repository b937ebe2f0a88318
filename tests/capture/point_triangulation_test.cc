#include "facies/capture/point_triangulation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "support/default_rig.h"
#include "support/synthetic_capture.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

// The RMS 3D error (cm) of triangulating every point of a synthetic capture.
double RmsError(const test::SyntheticCapture& s, const TriangulationOptions& options) {
  std::map<int, std::vector<Observation>> by_point;
  for (const PointObservation& o : s.observations) by_point[o.point].push_back({o.camera, o.pixel});
  double sum = 0.0;
  int n = 0;
  for (const auto& [point, observations] : by_point) {
    if (observations.size() < 2) continue;
    const TriangulatedPoint t = TriangulatePoint(s.cameras, observations, options);
    sum += (t.x_in_world - s.points[point]).squaredNorm();
    ++n;
    EXPECT_FALSE(t.behind);
  }
  EXPECT_GT(n, 50);
  return std::sqrt(sum / n);
}

test::SyntheticCapture Capture(double noise, uint64_t seed = 1) {
  test::SyntheticOptions options;
  options.noise_px = noise;
  options.num_random_points = 120;
  options.seed = seed;
  return test::MakeSyntheticCapture(test::BuiltinHead(), options);
}

TEST(TriangulationTest, ExactWithoutNoiseByEveryMethod) {
  const test::SyntheticCapture s = Capture(0.0);
  for (TriangulationMethod method :
       {TriangulationMethod::kSvd, TriangulationMethod::kNormalEquations}) {
    TriangulationOptions options;
    options.method = method;
    options.refine = false;
    EXPECT_LT(RmsError(s, options), 1e-6) << ToString(method);
  }
}

TEST(TriangulationTest, ErrorsScaleWithTheNoise) {
  TriangulationOptions options;
  const double at_half = RmsError(Capture(0.5, 2), options);
  const double at_one = RmsError(Capture(1.0, 2), options);
  const double at_two = RmsError(Capture(2.0, 2), options);
  // Linear in sigma (the same noise draws, scaled).
  EXPECT_NEAR(at_one / at_half, 2.0, 0.15);
  EXPECT_NEAR(at_two / at_one, 2.0, 0.15);
  // About sigma x depth / focal, over the baseline's angle: ~0.05 cm at 1 px here.
  EXPECT_LT(at_one, 0.15);
  // Refinement does not make it worse than the linear solution.
  TriangulationOptions linear;
  linear.refine = false;
  EXPECT_LE(at_one, RmsError(Capture(1.0, 2), linear) * 1.02);
}

TEST(TriangulationTest, ResidualsAnglesAndFlags) {
  const test::SyntheticCapture s = Capture(0.0);
  std::vector<Observation> observations;
  for (const PointObservation& o : s.observations) {
    if (o.point == 30) observations.push_back({o.camera, o.pixel});  // the nose tip
  }
  ASSERT_GE(observations.size(), 2u);
  const TriangulatedPoint t = TriangulatePoint(s.cameras, observations);
  EXPECT_GT(t.angle_deg, 20.0);
  EXPECT_FALSE(t.small_angle);
  EXPECT_LT(t.RmsResidual(), 1e-6);
  // Two cameras almost on one ray: flagged.
  std::vector<Camera> close = {s.cameras[0], s.cameras[0]};
  close[1].translation += close[1].rotation * Eigen::Vector3d(0.3, 0, 0);
  const Eigen::Vector3d x = s.points[30];
  const TriangulatedPoint narrow =
      TriangulatePoint(close, {{0, close[0].Project(x)}, {1, close[1].Project(x)}});
  EXPECT_TRUE(narrow.small_angle);
  // A point behind a camera is flagged.
  Camera behind = s.cameras[0];
  behind.rotation = -behind.rotation;
  behind.rotation.row(0) = -behind.rotation.row(0);  // still a rotation, now facing away
  behind.translation = -behind.rotation * s.cameras[0].Centre();
  TriangulationOptions linear;
  linear.refine = false;
  const TriangulatedPoint back = TriangulatePoint(
      {s.cameras[1], behind}, {{0, s.cameras[1].Project(x)}, {1, behind.Project(x)}}, linear);
  EXPECT_TRUE(back.behind);
  EXPECT_THAT(test::ErrorOf([&] { TriangulatePoint(s.cameras, {observations[0]}); }),
              HasSubstr("at least 2 photos"));
  EXPECT_THAT(test::ErrorOf([&] {
                TriangulatePoint(s.cameras, {{0, {1, 1}}, {7, {1, 1}}});
              }),
              HasSubstr("camera 7 does not exist"));
}

TEST(TriangulationTest, TheBatchPathAgreesWithThePointByPointOne) {
  test::SyntheticOptions options;
  options.num_cameras = 4;
  options.noise_px = 0.5;
  const test::SyntheticCapture s = test::MakeSyntheticCapture(test::BuiltinHead(), options);
  std::vector<Matrix34d> projections;
  for (const Camera& c : s.cameras) projections.push_back(c.Projection());
  // Every point projected into every camera (the batch takes complete views).
  std::vector<double> pixels;
  for (const Eigen::Vector3d& x : s.points) {
    for (const Camera& c : s.cameras) {
      const Eigen::Vector2d p = c.Project(x) + Eigen::Vector2d(0.3, -0.2);
      pixels.insert(pixels.end(), {p.x(), p.y()});
    }
  }
  for (TriangulationMethod method :
       {TriangulationMethod::kSvd, TriangulationMethod::kNormalEquations}) {
    std::vector<Eigen::Vector3d> batch(s.points.size());
    TriangulateLinear(projections, pixels.data(), s.points.size(), method, batch.data());
    TriangulationOptions single;
    single.method = method;
    single.refine = false;
    for (size_t i = 0; i < s.points.size(); ++i) {
      std::vector<Observation> observations;
      for (size_t c = 0; c < s.cameras.size(); ++c)
        observations.push_back(
            {static_cast<int>(c), {pixels[8 * i + 2 * c], pixels[8 * i + 2 * c + 1]}});
      const Eigen::Vector3d x = TriangulatePoint(s.cameras, observations, single).x_in_world;
      EXPECT_LT((batch[i] - x).norm(), 1e-6) << ToString(method) << " point " << i;
      EXPECT_LT((batch[i] - s.points[i]).norm(), 0.2);
    }
  }
}

TEST(TriangulationTest, RansacRejectsAnOutlierView) {
  test::SyntheticOptions options;
  options.num_cameras = 5;
  options.noise_px = 0.3;
  const test::SyntheticCapture s = test::MakeSyntheticCapture(test::BuiltinHead(), options);
  std::vector<Observation> observations;
  for (const PointObservation& o : s.observations) {
    if (o.point == 30) observations.push_back({o.camera, o.pixel});
  }
  ASSERT_GE(observations.size(), 4u);
  observations[1].pixel += Eigen::Vector2d(60, -40);  // a mismeasured photo
  TriangulationOptions plain, robust;
  robust.ransac = true;
  const double plain_error =
      (TriangulatePoint(s.cameras, observations, plain).x_in_world - s.points[30]).norm();
  const TriangulatedPoint r = TriangulatePoint(s.cameras, observations, robust);
  EXPECT_EQ(std::count(r.inliers.begin(), r.inliers.end(), 1), 0);
  EXPECT_EQ(r.inliers.size(), observations.size() - 1);
  EXPECT_LT((r.x_in_world - s.points[30]).norm(), 0.1 * plain_error);
}

}  // namespace
}  // namespace facies
