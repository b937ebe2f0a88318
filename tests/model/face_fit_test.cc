#include "facies/model/face_fit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "facies/rig/rig.h"
#include "facies/rig/rig_spec.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

const MorphableHead& Model() {
  static const MorphableHead model = MorphableHead::Load(FACIES_TEST_DATA_DIR);
  return model;
}

// Someone's head (a sampled identity) measured in millimetres, turned and moved.
struct Subject {
  Mesh truth;  // in the measured frame
  std::vector<MeasuredLandmark> landmarks;
};

Subject Measure(uint64_t seed) {
  Subject s;
  s.truth = Model().Sample(seed);
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.35, Eigen::Vector3d(0.2, 1.0, -0.1).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(120.0, -40.0, 900.0);
  for (int v = 0; v < s.truth.NumVertices(); ++v) {
    const Eigen::Vector3d p = 10.0 * r * s.truth.positions.row(v).cast<double>().transpose() + t;
    s.truth.positions.row(v) = p.cast<float>().transpose();
  }
  for (const Landmark& l : s.truth.landmarks)
    s.landmarks.push_back({l.name, s.truth.positions.row(l.vertex).cast<double>().transpose()});
  return s;
}

double FaceRmsMm(const Mesh& a, const Mesh& b) {
  const Part& face = a.GetPart("face");
  double sum = 0.0;
  for (int v : face.vertices) sum += (a.positions.row(v) - b.positions.row(v)).squaredNorm();
  return std::sqrt(sum / face.vertices.size());  // the frame is in mm
}

TEST(FaceFitTest, LandmarksOfASampledIdentityGiveItsFace) {
  for (uint64_t seed : {5, 17, 29}) {
    const Subject s = Measure(seed);
    FaceFitSummary summary;
    const Mesh fitted = FitPersonalHead(Model(), s.landmarks, {}, &summary);
    EXPECT_NEAR(summary.scale, 10.0, 1.0);  // the identity modes also change the size
    EXPECT_LT(summary.rms_final, 1e-3);     // through the measured points
    EXPECT_LT(summary.rms_model, summary.rms_similarity);
    const double rms = FaceRmsMm(fitted, s.truth);
    EXPECT_LT(rms, 2.0) << "seed " << seed;
    // Much closer than the average face placed by the similarity alone.
    FaceFitOptions rigid;
    rigid.iterations = 1;
    rigid.regularization = 1e9;
    rigid.correct = false;
    const double average = FaceRmsMm(FitPersonalHead(Model(), s.landmarks, rigid), s.truth);
    EXPECT_LT(rms, 0.6 * average) << "seed " << seed;
    EXPECT_NEAR(fitted.meters_per_unit, 0.001, 1e-4);
  }
}

TEST(FaceFitTest, NoisyMeasurements) {
  Subject s = Measure(11);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> noise(0.0, 0.5);  // mm
  for (MeasuredLandmark& l : s.landmarks)
    l.x += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  FaceFitOptions smooth;
  smooth.correct = false;  // through noisy points would pass through the noise
  EXPECT_LT(FaceRmsMm(FitPersonalHead(Model(), s.landmarks, smooth), s.truth), 2.0);
}

TEST(FaceFitTest, ASubsetOfLandmarksAndTheRigFitsTheResult) {
  const Subject s = Measure(7);
  std::vector<MeasuredLandmark> some;
  for (size_t i = 0; i < s.landmarks.size(); i += 2) some.push_back(s.landmarks[i]);
  FaceFitSummary summary;
  const Mesh fitted = FitPersonalHead(Model(), some, {}, &summary);
  EXPECT_LT(FaceRmsMm(fitted, s.truth), 3.0);
  const Rig rig = Rig::Build(DefaultRigSpec(), fitted);
  EXPECT_NEAR(rig.face_scale(), 10.0 * 8.9, 10.0);  // the inter-ocular distance, in mm
}

TEST(FaceFitTest, BadLandmarksAreRefused) {
  EXPECT_THAT(test::ErrorOf([] {
                FitPersonalHead(Model(), {{"nose_tip", {0, 0, 0}}});
              }),
              HasSubstr("at least 4"));
  std::vector<MeasuredLandmark> typo = {{"nose_tip", {0, 0, 0}},
                                        {"chin", {0, -1, 0}},
                                        {"left_eye_outer_corner", {1, 1, 0}},
                                        {"nose_tipp", {0, 0, 1}}};
  EXPECT_THAT(test::ErrorOf([&] { FitPersonalHead(Model(), typo); }),
              HasSubstr("unknown landmark 'nose_tipp'"));
}

}  // namespace
}  // namespace facies
