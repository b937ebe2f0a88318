#include "facies/core/camera.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "facies/capture/two_photo.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

Camera RandomCamera(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Camera c;
  c.intrinsics = {1500 + 300 * u(rng), 1480 + 300 * u(rng), 640 + 50 * u(rng), 480 + 50 * u(rng),
                  2 * u(rng)};
  c.rotation = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
  c.translation = Eigen::Vector3d(u(rng), u(rng), 50 + 10 * u(rng));
  return c;
}

TEST(CameraTest, DecompositionRecoversIntrinsicsRotationAndTranslation) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Camera truth = RandomCamera(rng);
    // Any scale and sign of P is the same camera.
    const double scale = (trial % 2 ? -1.0 : 1.0) * (0.01 + trial);
    const Camera c = Camera::FromProjection(scale * truth.Projection());
    EXPECT_NEAR(c.intrinsics.fx, truth.intrinsics.fx, 1e-6);
    EXPECT_NEAR(c.intrinsics.fy, truth.intrinsics.fy, 1e-6);
    EXPECT_NEAR(c.intrinsics.cx, truth.intrinsics.cx, 1e-6);
    EXPECT_NEAR(c.intrinsics.cy, truth.intrinsics.cy, 1e-6);
    EXPECT_NEAR(c.intrinsics.skew, truth.intrinsics.skew, 1e-6);
    EXPECT_LT((c.rotation - truth.rotation).norm(), 1e-9);
    EXPECT_NEAR(c.rotation.determinant(), 1.0, 1e-12);
    EXPECT_LT((c.translation - truth.translation).norm(), 1e-7);
  }
  EXPECT_THAT(test::ErrorOf([] { Camera::FromProjection(Matrix34d::Zero()); }),
              HasSubstr("singular"));
}

TEST(CameraTest, ProjectionConventions) {
  const Camera c = Camera::LookAt({1000, 1000, 320, 240, 0}, {0, 0, 10}, {0, 0, 0}, {0, 1, 0});
  EXPECT_TRUE(c.InFront(Eigen::Vector3d::Zero()));
  EXPECT_LT((c.Project(Eigen::Vector3d::Zero()) - Eigen::Vector2d(320, 240)).norm(), 1e-9);
  // Up in the world is up in the image (smaller y); a camera in front of the face (+z) sees
  // the subject's left (+x) on the image's right.
  EXPECT_LT(c.Project({0, 1, 0}).y(), 240.0);
  EXPECT_GT(c.Project({1, 0, 0}).x(), 320.0);
  EXPECT_LT((c.Centre() - Eigen::Vector3d(0, 0, 10)).norm(), 1e-12);
  // The pinhole with skew and radial distortion, worked by hand: the camera frame point
  // (1, -2, 10) is (0.1, -0.2) normalised, r^2 = 0.05, factor 1 - 0.1 * 0.05 + 0.02 * 0.0025.
  Camera d;
  d.intrinsics = {800, 780, 300, 200, 2};
  d.translation = {0, 0, 10};
  d.distortion = {-0.1, 0.02};
  const double f = 1 - 0.1 * 0.05 + 0.02 * 0.05 * 0.05;
  EXPECT_LT((d.Project({1, -2, 0}) -
             Eigen::Vector2d(800 * f * 0.1 + 2 * f * -0.2 + 300, 780 * f * -0.2 + 200))
                .norm(),
            1e-9);
}

TEST(TwoPhotoTest, OrthographicViewsGiveTheShapeBack) {
  // Points of a known shape seen from the front (x, y) and the side (z, y) at another scale
  // and offset, as photos would.
  const std::vector<Eigen::Vector3d> shape = {{0, 0, 5},  {3, 2, 2},  {-3, 2, 2},
                                              {0, -4, 3}, {2, -2, 1}, {-1, 5, 0}};
  std::vector<TwoPhotoPoint> points;
  for (size_t i = 0; i < shape.size(); ++i) {
    const Eigen::Vector3d& x = shape[i];
    points.push_back({"p" + std::to_string(i),
                      {400 + 10 * x.x(), 300 - 10 * x.y()},
                      {200 + 7 * x.z(), 150 - 7 * x.y()}});
  }
  const TwoPhotoResult result = TwoPhotoReconstruct(points);
  EXPECT_NEAR(result.side_scale, 10.0 / 7.0, 1e-9);
  EXPECT_LT(result.y_rms, 1e-9);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& x : shape) mean += x;
  mean /= shape.size();
  for (size_t i = 0; i < shape.size(); ++i)
    EXPECT_LT((result.points[i] - 10.0 * (shape[i] - mean)).norm(), 1e-9) << i;
  EXPECT_THAT(test::ErrorOf([] { TwoPhotoReconstruct({}); }), HasSubstr("at least 2 points"));
}

}  // namespace
}  // namespace facies
