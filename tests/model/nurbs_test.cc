#include "facies/model/nurbs.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "facies/model/adaptive_tessellation.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

TEST(NurbsTest, TheRationalSphereIsExact) {
  const NurbsSurface sphere = NurbsSurface::Sphere(1.0);
  sphere.Validate();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    const double a = u(rng), b = u(rng);
    EXPECT_NEAR(sphere.Evaluate(a, b).norm(), 1.0, 1e-12) << a << ", " << b;
    // The normal points out, along the position.
    if (b > 0.01 && b < 0.99) {
      EXPECT_NEAR(sphere.Normal(a, b).dot(sphere.Evaluate(a, b)), 1.0, 1e-9);
    }
  }
  const NurbsSurface cylinder = NurbsSurface::Cylinder(2.0, 3.0);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d p = cylinder.Evaluate(u(rng), u(rng));
    EXPECT_NEAR(p.head<2>().norm(), 2.0, 1e-12);
    EXPECT_GE(p.z(), -1e-12);
    EXPECT_LE(p.z(), 3.0 + 1e-12);
  }
}

TEST(NurbsTest, DerivativesMatchFiniteDifferences) {
  // A bicubic non-uniform rational patch with uneven weights.
  NurbsSurface s;
  s.degree_u = s.degree_v = 3;
  s.count_u = s.count_v = 6;
  s.knots_u = {0, 0, 0, 0, 0.3, 0.55, 1, 1, 1, 1};
  s.knots_v = {0, 0, 0, 0, 0.4, 0.7, 1, 1, 1, 1};
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> r(-1.0, 1.0);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      s.points.emplace_back(i + 0.3 * r(rng), j + 0.3 * r(rng), r(rng));
      s.weights.push_back(1.0 + 0.5 * (r(rng) + 1.0));
    }
  }
  s.Validate();
  const double h = 1e-5;
  for (int k = 0; k < 50; ++k) {
    const double u = 0.05 + 0.9 * (r(rng) + 1) / 2, v = 0.05 + 0.9 * (r(rng) + 1) / 2;
    const NurbsSurface::Derivatives d = s.Derive(u, v);
    const Eigen::Vector3d su = (s.Evaluate(u + h, v) - s.Evaluate(u - h, v)) / (2 * h);
    const Eigen::Vector3d sv = (s.Evaluate(u, v + h) - s.Evaluate(u, v - h)) / (2 * h);
    const NurbsSurface::Derivatives up = s.Derive(u + h, v), um = s.Derive(u - h, v);
    const NurbsSurface::Derivatives vp = s.Derive(u, v + h), vm = s.Derive(u, v - h);
    EXPECT_LT((d.su - su).norm(), 1e-6 * (1 + su.norm()));
    EXPECT_LT((d.sv - sv).norm(), 1e-6 * (1 + sv.norm()));
    EXPECT_LT((d.suu - (up.su - um.su) / (2 * h)).norm(), 1e-4 * (1 + d.suu.norm()));
    EXPECT_LT((d.suv - (vp.su - vm.su) / (2 * h)).norm(), 1e-4 * (1 + d.suv.norm()));
    EXPECT_LT((d.svv - (vp.sv - vm.sv) / (2 * h)).norm(), 1e-4 * (1 + d.svv.norm()));
  }
}

TEST(NurbsTest, GridEvaluationMatchesPointEvaluation) {
  NurbsSurface s = NurbsSurface::Sphere(2.0);
  s.InsertKnotU(0.37);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> r(0.0, 1.0);
  std::vector<double> us = {0.0, 1.0, 0.25}, vs = {1.0, 0.5, 0.0};  // ends and knots too
  for (int k = 0; k < 40; ++k) us.push_back(r(rng)), vs.push_back(r(rng));
  const std::vector<Eigen::Vector3d> grid = s.EvaluateGrid(us, vs);
  ASSERT_EQ(grid.size(), us.size() * vs.size());
  for (size_t a = 0; a < us.size(); ++a) {
    for (size_t b = 0; b < vs.size(); ++b) {
      ASSERT_LT((grid[a * vs.size() + b] - s.Evaluate(us[a], vs[b])).norm(), 1e-12);
    }
  }
}

TEST(NurbsTest, KnotInsertionLeavesTheSurfaceUnchanged) {
  NurbsSurface sphere = NurbsSurface::Sphere(1.5);
  const NurbsSurface before = sphere;
  sphere.InsertKnotU(0.4);
  sphere.InsertKnotU(0.6, 2);
  sphere.InsertKnotV(0.3);
  EXPECT_EQ(sphere.count_u, before.count_u + 3);
  EXPECT_EQ(sphere.count_v, before.count_v + 1);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 300; ++k) {
    const double a = u(rng), b = u(rng);
    EXPECT_LT((sphere.Evaluate(a, b) - before.Evaluate(a, b)).norm(), 1e-12);
  }
  EXPECT_THAT(test::ErrorOf([&] { sphere.InsertKnotU(1.5); }), HasSubstr("inside the domain"));
  EXPECT_THAT(test::ErrorOf([&] { sphere.InsertKnotU(0.6); }), HasSubstr("multiplicity"));
}

TEST(NurbsTest, TessellatedClosedSurfacesAreWatertight) {
  const Mesh sphere = Tessellate(NurbsSurface::Sphere(1.0), 32, 16);
  // Every edge shared by exactly two faces, and V - E + F = 2.
  const test::EdgeTopology closed = test::Topology(sphere);
  EXPECT_EQ(closed.boundary_edges, 0);
  EXPECT_EQ(closed.non_manifold_edges, 0);
  EXPECT_EQ(closed.euler, 2);
  for (int v = 0; v < sphere.NumVertices(); ++v)
    EXPECT_NEAR(sphere.positions.row(v).norm(), 1.0f, 1e-6f);
  // The cylinder keeps its two rims open and nothing else.
  const Mesh cylinder = Tessellate(NurbsSurface::Cylinder(1.0, 2.0), 24, 4);
  EXPECT_EQ(test::Topology(cylinder).boundary_edges, 2 * 24);
  EXPECT_EQ(cylinder.uv_layout(), UvLayout::kPerCorner);
}

// A bicubic patch, flat (z = 0, and x = u, y = v exactly: control points at the Greville
// abscissae) for u < 0.6, with a bump beyond.
NurbsSurface HalfBumped() {
  NurbsSurface s;
  s.count_u = s.count_v = 8;
  s.knots_u = s.knots_v = {0, 0, 0, 0, 0.2, 0.4, 0.6, 0.8, 1, 1, 1, 1};
  auto greville = [&](int i) {
    return (s.knots_u[i + 1] + s.knots_u[i + 2] + s.knots_u[i + 3]) / 3;
  };
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j) {
      const double z = i >= 6 && j >= 2 && j <= 5 ? 0.3 : 0.0;
      s.points.emplace_back(greville(i), greville(j), z);
    }
  }
  return s;
}

TEST(NurbsTest, AdaptiveTessellationFollowsTheCurvature) {
  AdaptiveTessellationOptions options;
  options.tolerance = 1e-3;
  const Mesh sphere = TessellateAdaptive(ParametricOf(NurbsSurface::Sphere(1.0)), options);
  const test::EdgeTopology closed = test::Topology(sphere);
  EXPECT_EQ(closed.boundary_edges, 0);
  EXPECT_EQ(closed.non_manifold_edges, 0);
  EXPECT_EQ(closed.euler, 2);
  double chord = 0.0;
  for (int f = 0; f < sphere.NumFaces(); ++f) {
    Eigen::Vector3f centre = Eigen::Vector3f::Zero();
    for (int32_t v : sphere.Face(f)) centre += sphere.positions.row(v).transpose();
    chord = std::max(chord, 1.0 - centre.norm() / sphere.FaceSize(f));
  }
  EXPECT_LT(chord, 2 * options.tolerance);
  for (int v = 0; v < sphere.NumVertices(); ++v)
    EXPECT_NEAR(sphere.positions.row(v).norm(), 1.0f, 1e-6f);

  // The flat part keeps the cells of the first split; the bump gets many; the only open edges are
  // the patch's border (the finer cells meet the coarser without cracks).
  const Mesh patch = TessellateAdaptive(ParametricOf(HalfBumped()), options);
  int flat = 0, bumped = 0;
  for (int v = 0; v < patch.NumVertices(); ++v) {
    const float x = patch.positions(v, 0);
    flat += x < 0.55f;
    bumped += x > 0.65f;
  }
  EXPECT_GT(bumped, 10 * flat);
  EXPECT_LE(flat, 66);  // the 0.1 grid of the first split (11 x 6), nothing finer
  auto on_border = [&](int v) {
    const float x = patch.positions(v, 0), y = patch.positions(v, 1);
    return std::min({x, y, 1.0f - x, 1.0f - y}) < 1e-6f;
  };
  const test::EdgeTopology t = test::Topology(patch);
  EXPECT_EQ(t.non_manifold_edges, 0);
  for (const auto& [a, b] : t.boundary) ASSERT_TRUE(on_border(a) && on_border(b));
  options.tolerance = 0.0;
  EXPECT_THAT(test::ErrorOf([&] { TessellateAdaptive(ParametricOf(HalfBumped()), options); }),
              HasSubstr("tolerance"));
}

TEST(NurbsTest, BadSurfacesAreRefused) {
  NurbsSurface s = NurbsSurface::Sphere(1.0);
  s.knots_u.pop_back();
  EXPECT_THAT(test::ErrorOf([&] { s.Validate(); }), HasSubstr("knots_u: expected 12 knots"));
  s = NurbsSurface::Sphere(1.0);
  s.weights[3] = -1;
  EXPECT_THAT(test::ErrorOf([&] { s.Validate(); }), HasSubstr("weights: must be positive"));
  s = NurbsSurface::Sphere(1.0);
  s.weights[2] = NAN;
  EXPECT_THAT(test::ErrorOf([&] { s.Validate(); }), HasSubstr("weights: must be positive"));
  s = NurbsSurface::Sphere(1.0);
  s.points[7].y() = NAN;
  EXPECT_THAT(test::ErrorOf([&] { s.Validate(); }), HasSubstr("points[7]: not a finite point"));
  s = NurbsSurface::Sphere(1.0);
  s.knots_v[4] = NAN;
  EXPECT_THAT(test::ErrorOf([&] { s.Validate(); }), HasSubstr("knots_v: not non-decreasing"));
  s = NurbsSurface::Sphere(1.0);
  s.knots_u[5] = 0.1;  // below the knot before it
  EXPECT_THAT(test::ErrorOf([&] { s.Validate(); }), HasSubstr("knots_u: not non-decreasing"));
  s = NurbsSurface::Sphere(1.0);
  s.points.pop_back();
  EXPECT_THAT(test::ErrorOf([&] { s.Validate(); }), HasSubstr("points: expected 45"));
}

}  // namespace
}  // namespace facies
