#include "facies/model/mesh_voxels.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "facies/model/ict_head.h"
#include "facies/model/marching_cubes.h"
#include "facies/model/mesh_distance.h"
#include "facies/model/nurbs.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

TEST(MeshVoxelsTest, AClosedMeshGetsASignedDistance) {
  const Mesh sphere = Tessellate(NurbsSurface::Sphere(1.0), 64, 32);
  MeshVoxelOptions options;
  options.spacing = 0.05;
  const VoxelGrid grid = VoxelizeMesh(sphere, options);
  const int centre_i = static_cast<int>(std::lround(-grid.origin.x() / grid.spacing));
  const int centre_j = static_cast<int>(std::lround(-grid.origin.y() / grid.spacing));
  const int centre_k = static_cast<int>(std::lround(-grid.origin.z() / grid.spacing));
  // Beyond the band the value is -band * spacing inside, +band * spacing outside.
  EXPECT_FLOAT_EQ(grid.At(centre_i, centre_j, centre_k), -3 * 0.05f);
  EXPECT_GT(grid.At(0, 0, 0), 0.0f);
  const Mesh back = Polygonise(grid);
  const test::EdgeTopology t = test::Topology(back);
  EXPECT_EQ(t.euler, 2);
  EXPECT_EQ(t.boundary_edges + t.non_manifold_edges, 0);  // every edge in exactly two faces
  for (int v = 0; v < back.NumVertices(); ++v)
    EXPECT_NEAR(back.positions.row(v).norm(), 1.0f, 0.5f * options.spacing);
}

// The bucketed query against every triangle (one cell holds them all).
TEST(MeshDistanceTest, MatchesBruteForceWithinReach) {
  const Mesh sphere = Tessellate(NurbsSurface::Sphere(1.0), 24, 12);
  const MeshDistance distance(sphere, 0.2), brute(sphere, 100.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> r(-1.6, 1.6);
  int near = 0;
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d p(r(rng), r(rng), r(rng));
    const double exact = brute.Distance(p, 100.0), reach = 0.3;
    if (exact < reach) {
      ++near;
      ASSERT_NEAR(distance.Distance(p, reach), exact, 1e-12);
    } else {
      ASSERT_EQ(distance.Distance(p, reach), reach);
    }
  }
  EXPECT_GT(near, 50);
  EXPECT_THAT(test::ErrorOf([&] { MeshDistance(sphere, 0.0); }), HasSubstr("cell size"));
}

// A closed mesh through a signed grid and back: within a fraction of a voxel either way, and
// on the surface itself once its vertices are put back at the exact distance.
TEST(MeshVoxelsTest, AClosedMeshComesBackWithinAVoxel) {
  const Mesh torus = [] {
    const VoxelGrid fine =
        SampleField(implicit::Torus(Eigen::Vector3d::Zero(), 1.0, 0.4),
                    Eigen::Vector3d::Constant(-1.6), Eigen::Vector3d::Constant(1.6), 0.05);
    return Polygonise(fine);
  }();
  MeshVoxelOptions options;
  options.spacing = 0.1;
  const VoxelGrid grid = VoxelizeMesh(torus, options);
  const MeshDistance to_torus(torus, 0.1);
  for (bool refine : {false, true}) {
    VoxelsToMeshOptions back;
    back.refine_to = refine ? &torus : nullptr;
    const Mesh mesh = MeshFromVoxels(grid, back);
    EXPECT_EQ(test::Topology(mesh).euler, 0);  // still a torus
    const MeshDistance to_mesh(mesh, 0.1);
    EXPECT_LT(OneSidedHausdorff(torus, to_mesh, 0.1), 0.3 * options.spacing) << refine;
    EXPECT_LT(OneSidedHausdorff(mesh, to_torus, 0.1), (refine ? 0.1 : 0.3) * options.spacing)
        << refine;
  }
}

// The built-in head is open (neck, lashes, eye cards), so its round trip goes through the
// unsigned distance: a closed shell around it, whose vertices sit at the shell's distance.
TEST(MeshVoxelsTest, AnOpenMeshComesBackAsAShellAtItsDistance) {
  const Mesh head = LoadBuiltinHead(FACIES_TEST_DATA_DIR);
  MeshVoxelOptions options;
  options.spacing = 0.5;
  options.signed_distance = false;
  const VoxelGrid grid = VoxelizeMesh(head, options);
  VoxelsToMeshOptions back;
  back.signed_distance = false;
  back.refine_to = &head;
  const Mesh shell = MeshFromVoxels(grid, back);
  const test::EdgeTopology t = test::Topology(shell);
  EXPECT_EQ(t.boundary_edges, 0);
  EXPECT_EQ(t.non_manifold_edges, 0);
  const MeshDistance to_head(head, 1.0);
  for (int v = 0; v < shell.NumVertices(); ++v) {
    ASSERT_NEAR(to_head.Distance(shell.positions.row(v).cast<double>().transpose(), 1.0),
                back.shell * options.spacing, 1e-3 * options.spacing);
  }
  EXPECT_THAT(test::ErrorOf([&] {
                back.shell = 0.0;
                MeshFromVoxels(grid, back);
              }),
              HasSubstr("shell must be positive"));
}

TEST(MeshVoxelsTest, BadInput) {
  EXPECT_THAT(test::ErrorOf([] { VoxelizeMesh(Mesh{}); }), HasSubstr("no faces"));
  MeshVoxelOptions bad;
  bad.spacing = 0;
  EXPECT_THAT(test::ErrorOf([&] { VoxelizeMesh(test::MakeCube(), bad); }), HasSubstr("spacing"));
  bad.spacing = 1e-4;
  EXPECT_THAT(test::ErrorOf([&] { VoxelizeMesh(test::MakeCube(), bad); }), HasSubstr("512^3"));
}

}  // namespace
}  // namespace facies
