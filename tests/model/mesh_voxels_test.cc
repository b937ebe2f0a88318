#include "facies/model/mesh_voxels.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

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
