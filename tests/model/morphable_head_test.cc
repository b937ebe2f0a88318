#include "facies/model/morphable_head.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "facies/model/ict_head.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

const std::filesystem::path kData = FACIES_TEST_DATA_DIR;

class MorphableHeadTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new MorphableHead(MorphableHead::Load(kData)); }
  static void TearDownTestSuite() { delete model_; }
  static MorphableHead* model_;
};
MorphableHead* MorphableHeadTest::model_ = nullptr;

TEST_F(MorphableHeadTest, HasTheKitsModes) {
  EXPECT_EQ(model_->NumModes(), 100);
  EXPECT_EQ(model_->neutral().NumVertices(), 26719);
}

TEST_F(MorphableHeadTest, ZeroWeightsGiveTheNeutralHead) {
  const Mesh mesh = model_->Apply(Eigen::VectorXf::Zero(100));
  EXPECT_EQ(DescribeDifference(mesh, model_->neutral()), "");
  EXPECT_EQ(DescribeDifference(model_->Apply(Eigen::VectorXf()), model_->neutral()), "");
}

TEST_F(MorphableHeadTest, OneWeightAddsThatModeFromTheFile) {
  // Mode 7 read straight from the file: the float32 offsets of every vertex.
  std::ifstream in(kData / "ict-facekit" / "identity_modes.f32", std::ios::binary);
  const size_t per_mode = 26719 * 3;
  std::vector<float> mode(per_mode);
  in.seekg(static_cast<std::streamoff>(7 * per_mode * sizeof(float)));
  in.read(reinterpret_cast<char*>(mode.data()),
          static_cast<std::streamsize>(per_mode * sizeof(float)));
  Eigen::VectorXf weights = Eigen::VectorXf::Zero(8);
  weights[7] = 2.0f;
  const Mesh mesh = model_->Apply(weights);
  const Positions& neutral = model_->neutral().positions;
  for (int v : {0, 4857, 20000, 26718}) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_FLOAT_EQ(mesh.positions(v, i), neutral(v, i) + 2.0f * mode[3 * v + i]) << v;
    }
  }
  EXPECT_EQ(mesh.parts, model_->neutral().parts);
}

TEST_F(MorphableHeadTest, SamplingIsSeededAndStandardNormal) {
  EXPECT_EQ(model_->SampleWeights(5), model_->SampleWeights(5));
  EXPECT_NE(model_->SampleWeights(5), model_->SampleWeights(6));
  double sum = 0, squares = 0;
  const int seeds = 100;
  for (int seed = 0; seed < seeds; ++seed) {
    const Eigen::VectorXf w = model_->SampleWeights(seed);
    sum += w.sum();
    squares += w.squaredNorm();
  }
  const double n = seeds * 100.0, mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 0.05);
  EXPECT_NEAR(std::sqrt(squares / n - mean * mean), 1.0, 0.05);
  EXPECT_NEAR(model_->SampleWeights(5, 0.5f)[3], 0.5f * model_->SampleWeights(5)[3], 1e-6f);
}

TEST_F(MorphableHeadTest, SampledFacesDifferButStayHeads) {
  const Mesh a = model_->Sample(1), b = model_->Sample(2);
  EXPECT_NE(DescribeDifference(a, b), "");
  const float neutral_width = (model_->neutral().positions.colwise().maxCoeff() -
                               model_->neutral().positions.colwise().minCoeff())
                                  .x();
  const float width = (a.positions.colwise().maxCoeff() - a.positions.colwise().minCoeff()).x();
  EXPECT_NEAR(width / neutral_width, 1.0f, 0.3f);
}

TEST_F(MorphableHeadTest, BadWeightsAreRefused) {
  EXPECT_EQ(test::ErrorOf([] { model_->Apply(Eigen::VectorXf::Zero(101)); }),
            "got 101 identity weights; the model has 100 modes");
  Eigen::VectorXf nan = Eigen::VectorXf::Zero(3);
  nan[1] = NAN;
  EXPECT_EQ(test::ErrorOf([&] { model_->Apply(nan); }), "an identity weight is not finite");
}

TEST(MorphableHeadLoadTest, TruncatedModesFileIsRefused) {
  test::TempDir dir;
  std::filesystem::create_directory(dir / "ict-facekit");
  std::filesystem::copy_file(kData / "head.glb", dir / "head.glb");
  std::filesystem::copy_file(kData / "ict-facekit" / "identity_modes.json",
                             dir / "ict-facekit" / "identity_modes.json");
  test::WriteText(dir / "ict-facekit" / "identity_modes.f32", std::string(1000, '\0'));
  EXPECT_THAT(test::ErrorOf([&] { MorphableHead::Load(dir.path()); }),
              ::testing::HasSubstr("identity_modes.f32: 1000 bytes, expected 32062800"));
}

}  // namespace
}  // namespace facies
