#include "facies/capture/calibration.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/default_rig.h"
#include "support/synthetic_capture.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

std::vector<Correspondence> SeenBy(const test::SyntheticCapture& s, int camera) {
  std::vector<Correspondence> out;
  for (const PointObservation& o : s.observations) {
    if (o.camera == camera) out.push_back({s.points[o.point], o.pixel, ""});
  }
  return out;
}

TEST(CalibrationTest, NoiseFreePointsGiveTheCameraExactly) {
  test::SyntheticOptions options;
  options.noise_px = 0.0;
  const test::SyntheticCapture s = test::MakeSyntheticCapture(test::BuiltinHead(), options);
  for (int c = 0; c < 3; ++c) {
    const std::vector<Correspondence> points = SeenBy(s, c);
    ASSERT_GE(points.size(), 30u);
    CalibrationSummary summary;
    CalibrationOptions plain;
    plain.zero_skew = false;
    const Camera camera = Calibrate(points, plain, &summary);
    const Camera& truth = s.cameras[c];
    EXPECT_NEAR(camera.intrinsics.fx, truth.intrinsics.fx, 1e-4 * truth.intrinsics.fx);
    EXPECT_NEAR(camera.intrinsics.fy, truth.intrinsics.fy, 1e-4 * truth.intrinsics.fy);
    EXPECT_NEAR(camera.intrinsics.cx, truth.intrinsics.cx, 0.05);
    EXPECT_NEAR(camera.intrinsics.cy, truth.intrinsics.cy, 0.05);
    EXPECT_LT((camera.rotation - truth.rotation).norm(), 1e-5);
    EXPECT_LT((camera.Centre() - truth.Centre()).norm(), 1e-3);  // cm
    EXPECT_LT(summary.final_rms, 1e-6);
  }
}

TEST(CalibrationTest, NoisyPointsRecoverTheCameraAndRefinementHelps) {
  test::SyntheticOptions options;
  options.noise_px = 0.5;
  options.num_random_points = 150;
  const test::SyntheticCapture s = test::MakeSyntheticCapture(test::BuiltinHead(), options);
  const std::vector<Correspondence> points = SeenBy(s, 1);
  CalibrationSummary summary;
  const Camera camera = Calibrate(points, {}, &summary);
  const Camera& truth = s.cameras[1];
  EXPECT_NEAR(camera.intrinsics.fx / truth.intrinsics.fx, 1.0, 0.02);
  EXPECT_NEAR(camera.intrinsics.fy / truth.intrinsics.fy, 1.0, 0.02);
  const double angle = Eigen::AngleAxisd(camera.rotation * truth.rotation.transpose()).angle();
  EXPECT_LT(angle * 180 / M_PI, 0.5);
  EXPECT_LT((camera.Centre() - truth.Centre()).norm(), 0.02 * 60.0);
  // The residuals are the noise: RMS near sigma * sqrt(2) (two coordinates).
  EXPECT_NEAR(summary.final_rms, 0.5 * std::sqrt(2.0), 0.15);
  // With the same 11 degrees of freedom as the DLT (skew free), minimising the geometric
  // error beats the DLT's algebraic one.
  CalibrationOptions free_skew;
  free_skew.zero_skew = false;
  CalibrationSummary free_summary;
  Calibrate(points, free_skew, &free_summary);
  EXPECT_LT(free_summary.final_rms, free_summary.dlt_rms);
  EXPECT_EQ(summary.residuals.size(), points.size());
  EXPECT_THAT(summary.BriefReport(), HasSubstr("reprojection RMS"));
}

TEST(CalibrationTest, RadialDistortionIsEstimated) {
  test::SyntheticOptions options;
  options.noise_px = 0.1;
  options.num_random_points = 150;
  test::SyntheticCapture s = test::MakeSyntheticCapture(test::BuiltinHead(), options);
  Camera distorted = s.cameras[0];
  distorted.distortion = {-0.15, 0.05};
  std::vector<Correspondence> points;
  for (const PointObservation& o : s.observations) {
    if (o.camera == 0)
      points.push_back({s.points[o.point], distorted.Project(s.points[o.point]), ""});
  }
  CalibrationOptions with;
  with.distortion = true;
  CalibrationSummary plain_summary, summary;
  Calibrate(points, {}, &plain_summary);
  const Camera camera = Calibrate(points, with, &summary);
  EXPECT_LT(summary.final_rms, 0.1 * plain_summary.final_rms);
  EXPECT_NEAR(camera.distortion.k1, -0.15, 0.03);
}

TEST(CalibrationTest, DegenerateInputIsRefused) {
  std::vector<Correspondence> five;
  for (int i = 0; i < 5; ++i)
    five.push_back({{1.0 * i, i * i * 0.5, i * 0.3 + 1}, {10.0 * i, 3.0 * i}, ""});
  EXPECT_THAT(test::ErrorOf([&] { Calibrate(five); }), HasSubstr("at least 6 reference points"));
  std::vector<Correspondence> line, plane, duplicated;
  for (int i = 0; i < 8; ++i) {
    line.push_back({{1.0 * i, 2.0 * i, 3.0 * i}, {10.0 * i, 3.0 * i}, ""});
    plane.push_back({{1.0 * (i % 3), 2.0 * (i / 3), 0.0}, {10.0 * i, 3.0 * (i % 3)}, ""});
    duplicated.push_back({{1.0 * (i % 3), 2.0 * (i / 3), 0.5 * i * i}, {10.0 * i, 3.0 * i}, ""});
  }
  duplicated[5] = duplicated[2];
  duplicated[5].name = "nose tip";
  EXPECT_THAT(test::ErrorOf([&] { Calibrate(line); }), HasSubstr("on one line"));
  EXPECT_THAT(test::ErrorOf([&] { Calibrate(plane); }), HasSubstr("on one plane"));
  EXPECT_THAT(test::ErrorOf([&] { Calibrate(duplicated); }),
              HasSubstr("point 5 ('nose tip') duplicates point 2"));
  CalibrationOptions bad;
  bad.refine = false;
  bad.distortion = true;
  EXPECT_THAT(test::ErrorOf([&] { bad.Check(); }), HasSubstr("distortion: needs refine"));
}

}  // namespace
}  // namespace facies
