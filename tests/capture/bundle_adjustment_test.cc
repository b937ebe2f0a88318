#include "facies/capture/bundle_adjustment.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "facies/capture/point_triangulation.h"
#include "support/default_rig.h"
#include "support/synthetic_capture.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

TEST(BundleAdjustmentTest, LowersTheErrorToTheNoiseFloor) {
  test::SyntheticOptions options;
  options.num_cameras = 4;
  options.noise_px = 0.5;
  options.num_random_points = 100;
  const test::SyntheticCapture s = test::MakeSyntheticCapture(test::BuiltinHead(), options);
  // Start from perturbed cameras (1 degree, 0.5 cm) and points (0.3 cm).
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Camera> cameras = s.cameras;
  for (size_t c = 1; c < cameras.size(); ++c) {
    const Eigen::Vector3d axis(n(rng), n(rng), n(rng));
    cameras[c].rotation =
        Eigen::AngleAxisd(M_PI / 180, axis.normalized()).toRotationMatrix() * cameras[c].rotation;
    cameras[c].translation += 0.5 * Eigen::Vector3d(n(rng), n(rng), n(rng));
  }
  std::vector<Eigen::Vector3d> points = s.points;
  for (Eigen::Vector3d& p : points) p += 0.3 * Eigen::Vector3d(n(rng), n(rng), n(rng));
  const BundleSummary summary = BundleAdjust(s.observations, &cameras, &points);
  EXPECT_GT(summary.initial_rms, 10.0);
  // The noise floor: sigma * sqrt(2) per observation, less the fitted parameters' share.
  EXPECT_LT(summary.final_rms, 0.5 * std::sqrt(2.0) * 1.05);
  EXPECT_GT(summary.final_rms, 0.5 * std::sqrt(2.0) * 0.7);
  EXPECT_GT(summary.iterations, 1);
  EXPECT_THAT(summary.BriefReport(), HasSubstr("bundle adjustment"));
}

TEST(BundleAdjustmentTest, FixedReferencePointsKeepTheWorldFrame) {
  test::SyntheticOptions options;
  options.noise_px = 0.0;
  const test::SyntheticCapture s = test::MakeSyntheticCapture(test::BuiltinHead(), options);
  std::vector<Camera> cameras = s.cameras;
  for (Camera& c : cameras) c.translation += Eigen::Vector3d(0.4, -0.3, 0.5);
  std::vector<Eigen::Vector3d> points = s.points;
  for (size_t p = 68; p < points.size(); ++p) points[p] += Eigen::Vector3d(0.2, 0.1, -0.2);
  BundleOptions fixed;
  for (int p = 0; p < 68; ++p) fixed.fixed_points.push_back(p);  // the landmarks are known
  const BundleSummary summary = BundleAdjust(s.observations, &cameras, &points, fixed);
  EXPECT_LT(summary.final_rms, 1e-4);
  for (size_t c = 0; c < cameras.size(); ++c)
    EXPECT_LT((cameras[c].Centre() - s.cameras[c].Centre()).norm(), 1e-3) << c;
  // Every point seen twice or more is back where it was.
  std::vector<int> seen(points.size(), 0);
  for (const PointObservation& o : s.observations) ++seen[o.point];
  int checked = 0;
  for (size_t p = 68; p < points.size(); ++p) {
    if (seen[p] < 2) continue;
    EXPECT_LT((points[p] - s.points[p]).norm(), 1e-3) << p;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(BundleAdjustmentTest, BadInputIsRefused) {
  std::vector<Camera> cameras(2);
  std::vector<Eigen::Vector3d> points(1, Eigen::Vector3d(0, 0, 5));
  EXPECT_THAT(test::ErrorOf([&] {
                BundleAdjust({{0, 3, {0, 0}}}, &cameras, &points);
              }),
              HasSubstr("point 3 does not exist"));
  std::vector<Camera> one(1);
  EXPECT_THAT(test::ErrorOf([&] {
                BundleAdjust({{0, 0, {0, 0}}}, &one, &points);
              }),
              HasSubstr("gauge"));
}

}  // namespace
}  // namespace facies
