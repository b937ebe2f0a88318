#include "facies/model/mesh_voxels.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>

#include "facies/model/nurbs.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

int EulerCharacteristic(const Mesh& mesh, int* boundary) {
  std::map<std::pair<int, int>, int> edges;
  for (int f = 0; f < mesh.NumFaces(); ++f) {
    const auto face = mesh.Face(f);
    for (size_t k = 0; k < face.size(); ++k) {
      const int a = face[k], b = face[(k + 1) % face.size()];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  }
  *boundary = 0;
  for (const auto& [edge, count] : edges) *boundary += count != 2;
  return mesh.NumVertices() - static_cast<int>(edges.size()) + mesh.NumFaces();
}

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
  int boundary = 0;
  EXPECT_EQ(EulerCharacteristic(back, &boundary), 2);
  EXPECT_EQ(boundary, 0);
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
