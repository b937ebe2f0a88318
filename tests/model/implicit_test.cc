#include "facies/model/implicit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "facies/model/marching_cubes.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;
using namespace facies::implicit;

using test::Topology;

Mesh Surface(const ImplicitField& field, double extent, double spacing, bool refine = true) {
  const VoxelGrid grid = SampleField(field, Eigen::Vector3d::Constant(-extent),
                                     Eigen::Vector3d::Constant(extent), spacing);
  PolygoniseOptions options;
  if (refine) options.refine = &field;
  return Polygonise(grid, options);
}

TEST(ImplicitTest, APolygonisedSphereIsAClosedManifoldOnTheSurface) {
  const ImplicitField sphere = Sphere(Eigen::Vector3d(0.01, -0.02, 0.03), 1.0);
  const Mesh mesh = Surface(sphere, 1.3, 0.05);
  const test::EdgeTopology t = Topology(mesh);
  EXPECT_EQ(t.euler, 2);
  EXPECT_EQ(t.boundary_edges, 0);
  EXPECT_EQ(t.non_manifold_edges, 0);
  for (int v = 0; v < mesh.NumVertices(); ++v)
    EXPECT_NEAR(std::abs(sphere(mesh.positions.row(v).cast<double>().transpose())), 0.0, 1e-4);
  // Faces point out: the signed volume is the sphere's.
  double volume = 0.0;
  for (int f = 0; f < mesh.NumFaces(); ++f) {
    const auto face = mesh.Face(f);
    const Eigen::Vector3d a = mesh.positions.row(face[0]).cast<double>().transpose();
    const Eigen::Vector3d b = mesh.positions.row(face[1]).cast<double>().transpose();
    const Eigen::Vector3d c = mesh.positions.row(face[2]).cast<double>().transpose();
    volume += a.dot(b.cross(c)) / 6.0;
  }
  EXPECT_NEAR(volume, 4.0 / 3.0 * M_PI, 0.02);
}

TEST(ImplicitTest, CsgAndBlendsHaveTheExpectedGenus) {
  const ImplicitField a = Sphere({-0.4, 0, 0}, 0.7), b = Sphere({0.4, 0, 0}, 0.7);
  EXPECT_EQ(Topology(Surface(Union(a, b), 1.3, 0.05)).euler, 2);         // one blob, genus 0
  EXPECT_EQ(Topology(Surface(Intersection(a, b), 1.3, 0.05)).euler, 2);  // a lens
  // Two spheres apart: two components (Euler characteristic 4); smoothly blended across the
  // gap: one.
  const ImplicitField far_a = Sphere({-0.6, 0, 0}, 0.5), far_b = Sphere({0.6, 0, 0}, 0.5);
  EXPECT_EQ(Topology(Surface(Union(far_a, far_b), 1.3, 0.05)).euler, 4);
  EXPECT_EQ(Topology(Surface(SmoothUnion(far_a, far_b, 0.4), 1.3, 0.05)).euler, 2);
  // A torus, and a box with a hole drilled through: genus 1.
  EXPECT_EQ(Topology(Surface(Torus(Eigen::Vector3d::Zero(), 0.8, 0.3), 1.3, 0.05)).euler, 0);
  const ImplicitField drilled =
      Difference(Box(Eigen::Vector3d::Zero(), {0.8, 0.8, 0.5}),
                 Cylinder(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0.3));
  const test::EdgeTopology t = Topology(Surface(drilled, 1.2, 0.05, /*refine=*/false));
  EXPECT_EQ(t.euler, 0);
  EXPECT_EQ(t.boundary_edges, 0);
  EXPECT_EQ(t.non_manifold_edges, 0);
}

TEST(ImplicitTest, PrimitivesAreSignedDistances) {
  EXPECT_NEAR(Box(Eigen::Vector3d::Zero(), {1, 2, 3})({3, 0, 0}), 2.0, 1e-12);
  EXPECT_NEAR(Box(Eigen::Vector3d::Zero(), {1, 2, 3})({0, 0, 0}), -1.0, 1e-12);
  EXPECT_NEAR(Capsule({0, 0, 0}, {0, 0, 2}, 0.5)({1, 0, 1}), 0.5, 1e-12);
  EXPECT_NEAR(Plane({0, 0, 2}, 1.0)({5, 5, 3}), 2.0, 1e-12);
  EXPECT_NEAR(Ellipsoid(Eigen::Vector3d::Zero(), {2, 1, 1})({2, 0, 0}), 0.0, 1e-12);
  Eigen::Matrix4d moved = Eigen::Matrix4d::Identity();
  moved.topRightCorner<3, 1>() = Eigen::Vector3d(5, 0, 0);
  EXPECT_NEAR(Transform(Sphere(Eigen::Vector3d::Zero(), 1), moved)({5, 0, 2}), 1.0, 1e-12);
  EXPECT_THAT(test::ErrorOf([] {
                SampleField(Sphere(Eigen::Vector3d::Zero(), 1), Eigen::Vector3d::Zero(),
                            Eigen::Vector3d::Ones(), 0.0);
              }),
              HasSubstr("positive spacing"));
  // Too large is refused before anything is allocated, with what it would take.
  EXPECT_THAT(test::ErrorOf([] {
                SampleField(Sphere(Eigen::Vector3d::Zero(), 1), Eigen::Vector3d::Zero(),
                            Eigen::Vector3d::Ones(), 1e-3);
              }),
              HasSubstr("voxel grid: 1001 x 1001 x 1001 samples would need 3.7 GiB"));
  EXPECT_THAT(test::ErrorOf([] {
                SampleField(Sphere(Eigen::Vector3d::Zero(), NAN), Eigen::Vector3d::Zero(),
                            Eigen::Vector3d::Ones(), 0.5);
              }),
              HasSubstr("the field is NaN at (0.000000, 0.000000, 0.000000)"));
}

// A grid of n^3 samples with the given values inside and +1 on its border.
VoxelGrid RandomGrid(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> value(-1.0f, 1.0f);
  VoxelGrid grid;
  grid.nx = grid.ny = grid.nz = n;
  grid.values.resize(static_cast<size_t>(n) * n * n);
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const bool border = std::min({i, j, k}) == 0 || std::max({i, j, k}) == n - 1;
        grid.values[(static_cast<size_t>(k) * n + j) * n + i] = border ? 1.0f : value(rng);
      }
    }
  }
  return grid;
}

// Noise has every ambiguous face and cube there is; the asymptotic decider must keep the
// surface closed, manifold and consistently oriented (each edge once in each direction).
TEST(ImplicitTest, NoiseGivesClosedOrientedManifolds) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Mesh mesh = Polygonise(RandomGrid(14, seed));
    ASSERT_GT(mesh.NumFaces(), 100);
    const test::EdgeTopology t = Topology(mesh);
    EXPECT_EQ(t.boundary_edges, 0) << "seed " << seed;
    EXPECT_EQ(t.non_manifold_edges, 0) << "seed " << seed;
    EXPECT_EQ(t.euler % 2, 0) << "seed " << seed;
    std::map<std::pair<int, int>, int> directed;
    for (int f = 0; f < mesh.NumFaces(); ++f) {
      const auto face = mesh.Face(f);
      for (int c = 0; c < 3; ++c) ++directed[{face[c], face[(c + 1) % 3]}];
    }
    for (const auto& [edge, count] : directed) {
      ASSERT_EQ(count, 1) << "seed " << seed;
      ASSERT_EQ(directed.count({edge.second, edge.first}), 1u) << "seed " << seed;
    }
  }
}

// One cube whose bottom face has its inside corners (0 and 3) on a diagonal: the bilinear
// saddle decides whether they are joined (one patch) or cut off apart (two triangles).
TEST(ImplicitTest, TheAsymptoticDeciderJoinsCornersWhenTheSaddleIsInside) {
  auto cube = [](float others) {
    VoxelGrid grid;
    grid.nx = grid.ny = grid.nz = 2;
    grid.values = {-1.0f, others, others, -1.0f, 1.0f, 1.0f, 1.0f, 1.0f};
    return Polygonise(grid);
  };
  const Mesh joined = cube(0.5f);  // saddle (1 - 0.25) / -3 < 0: inside
  const Mesh apart = cube(2.0f);   // saddle (1 - 4) / -6 > 0: outside
  EXPECT_EQ(apart.NumFaces(), 2);
  EXPECT_EQ(Topology(apart).euler, 2);   // two disks
  EXPECT_EQ(Topology(joined).euler, 1);  // one disk
  EXPECT_GE(joined.NumFaces(), 4);
}

TEST(ImplicitTest, NormalsComeFromTheGradient) {
  const ImplicitField sphere = Sphere(Eigen::Vector3d::Zero(), 1.0);
  const VoxelGrid grid =
      SampleField(sphere, Eigen::Vector3d::Constant(-1.3), Eigen::Vector3d::Constant(1.3), 0.1);
  std::vector<Eigen::Vector3f> normals;
  PolygoniseOptions options;
  options.normals = &normals;
  const Mesh coarse = Polygonise(grid, options);  // the grid's own gradient
  ASSERT_EQ(normals.size(), static_cast<size_t>(coarse.NumVertices()));
  double worst = 1.0;
  for (int v = 0; v < coarse.NumVertices(); ++v) {
    worst = std::min(worst, static_cast<double>(
                                normals[v].dot(coarse.positions.row(v).normalized().transpose())));
  }
  EXPECT_GT(worst, 0.995);
  options.refine = &sphere;
  const Mesh refined = Polygonise(grid, options);
  for (int v = 0; v < refined.NumVertices(); ++v) {
    ASSERT_GT(normals[v].dot(refined.positions.row(v).normalized().transpose()), 1.0 - 1e-5);
  }
  VoxelGrid flat;
  flat.nx = 1, flat.ny = flat.nz = 4;
  flat.values.assign(16, 0.0f);
  EXPECT_THAT(test::ErrorOf([&] { Polygonise(flat); }), HasSubstr("2 samples"));
}

}  // namespace
}  // namespace facies
