#include "facies/model/nurbs_fit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "facies/model/hierarchical_surface.h"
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

// Forsey-Bartels refinement: overlays only where the coarse fit misses, continuous (C2) at
// their borders, the surface elsewhere the base's, bit for bit.
TEST(NurbsFitTest, HierarchicalRefinementAddsDetailWhereNeeded) {
  const Mesh head = LoadBuiltinHead(FACIES_TEST_DATA_DIR);
  NurbsFitOptions coarse;
  coarse.count_u = coarse.count_v = 12;
  const NurbsSurface base = FitNurbs(head, "face", coarse);
  RefineOptions options;
  options.tolerance = 0.5;  // cm
  RefineSummary summary;
  const HierarchicalSurface refined = RefineFit(base, head, "face", options, &summary);
  // Better than a uniform fit with as many control points (12 x 12 + the offsets, against
  // 32 x 32), because the detail went where the face has it.
  NurbsFitOptions uniform;
  uniform.count_u = uniform.count_v = 32;
  NurbsFitSummary flat;
  FitNurbs(head, "face", uniform, &flat);
  EXPECT_LE(12 * 12 + summary.offsets, 32 * 32);
  EXPECT_LT(summary.after.rms, 0.9 * flat.rms);
  EXPECT_LT(summary.after.rms, 0.5 * summary.before.rms);
  EXPECT_LT(summary.after.max, summary.before.max);
  EXPECT_LT(summary.overlays, 4 * 4 + 8 * 8 + 16 * 16);  // not every tile of the three levels
  // Outside every overlay the surface is the base's; at an overlay's border its offset and
  // first derivative vanish (C2: the offset grows as the cube of the distance).
  int outside = 0;
  for (int a = 0; a <= 40; ++a) {
    for (int b = 0; b <= 40; ++b) {
      const double u = base.MinU() + (base.MaxU() - base.MinU()) * a / 40.0;
      const double v = base.MinV() + (base.MaxV() - base.MinV()) * b / 40.0;
      bool covered = false;
      for (const SurfaceOverlay& o : refined.overlays)
        covered = covered || (u > o.u0 && u < o.u1 && v > o.v0 && v < o.v1);
      if (covered) continue;
      ++outside;
      ASSERT_EQ(refined.Evaluate(u, v), base.Evaluate(u, v));
    }
  }
  EXPECT_GT(outside, 100);
  const SurfaceOverlay& o = refined.overlays.front();
  const double v = 0.5 * (o.v0 + o.v1), h = (o.u1 - o.u0) / (o.count_u + 3);
  EXPECT_EQ(o.Evaluate(o.u0, v), Eigen::Vector3d::Zero());
  const double near = o.Evaluate(o.u0 + 1e-3 * h, v).norm(),
               nearer = o.Evaluate(o.u0 + 5e-4 * h, v).norm();
  EXPECT_NEAR(near / nearer, 8.0, 0.01);
  // Tessellated, adaptively too.
  EXPECT_EQ(Tessellate(refined, 32, 32).NumFaces(), 32 * 32);
  AdaptiveTessellationOptions adaptive;
  adaptive.tolerance = 0.02;
  EXPECT_GT(TessellateAdaptive(ParametricOf(refined), adaptive).NumFaces(), 100);
  options.levels = 0;
  EXPECT_THAT(test::ErrorOf([&] { RefineFit(base, head, "face", options); }), HasSubstr("levels"));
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
