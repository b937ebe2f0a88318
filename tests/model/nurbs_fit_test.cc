#include "facies/model/nurbs_fit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "facies/model/ict_head.h"
#include "facies/model/surface_io.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

TEST(NurbsFitTest, ABicubicPatchIsReproducedExactly) {
  // A grid sampled from a smooth height field that a bicubic spline represents exactly
  // (a cubic polynomial), UVs at the samples.
  Mesh grid;
  const int n = 30;
  grid.positions.resize(n * n, 3);
  grid.uvs.resize(n * n, 2);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const float u = i / (n - 1.0f), v = j / (n - 1.0f);
      grid.positions.row(i * n + j) = Vec3f(u, v, u * u * v - 0.5f * v * v * v + u * v);
      grid.uvs.row(i * n + j) = Vec2f(u, v);
    }
  }
  for (int i = 0; i + 1 < n; ++i) {
    for (int j = 0; j + 1 < n; ++j)
      grid.AddFace({i * n + j, (i + 1) * n + j, (i + 1) * n + j + 1, i * n + j + 1});
  }
  NurbsFitOptions options;
  options.count_u = options.count_v = 6;
  options.smoothness = 0.0;
  NurbsFitSummary summary;
  FitNurbs(grid, "", options, &summary);
  EXPECT_LT(summary.max, 1e-5);
}

TEST(NurbsFitTest, TheBuiltInFaceThroughItsUvLayout) {
  const Mesh head = LoadBuiltinHead(FACIES_TEST_DATA_DIR);
  NurbsFitSummary coarse, fine, stiff;
  NurbsFitOptions options;
  const NurbsSurface surface = FitNurbs(head, "face", options, &coarse);
  options.count_u = options.count_v = 24;
  FitNurbs(head, "face", options, &fine);
  NurbsFitOptions heavy;
  heavy.smoothness = 1.0;
  FitNurbs(head, "face", heavy, &stiff);
  EXPECT_EQ(coarse.vertices, head.GetPart("face").vertices.size());
  EXPECT_LT(coarse.rms, 0.5);  // cm
  EXPECT_LT(fine.rms, coarse.rms);
  EXPECT_GT(stiff.rms, coarse.rms);
  // What fit-nurbs writes, `facies surface` reads back.
  const Mesh back = SurfaceFromJson(NurbsToJson(surface, 32, 32), "face.json");
  EXPECT_EQ(back.NumFaces(), 32 * 32);
}

TEST(NurbsFitTest, BadInput) {
  const Mesh cube = test::MakeCube();
  EXPECT_THAT(test::ErrorOf([&] { FitNurbs(cube, "", {}); }), HasSubstr("vertices for 256"));
  NurbsFitOptions bad;
  bad.count_u = 2;
  EXPECT_THAT(test::ErrorOf([&] { bad.Check(); }), HasSubstr("count"));
}

}  // namespace
}  // namespace facies
