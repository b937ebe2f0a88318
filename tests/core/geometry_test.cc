#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "facies/core/adjacency.h"
#include "facies/core/bounding_box.h"
#include "facies/core/normals.h"
#include "facies/core/triangulation.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::ElementsAre;

std::vector<int32_t> ToVector(std::span<const int32_t> s) { return {s.begin(), s.end()}; }

TEST(TriangulateTest, QuadsBecomeFansThatKeepTheFirstCorner) {
  const Mesh cube = test::MakeCube();
  const TriangulatedMesh t = Triangulate(cube);
  ASSERT_EQ(t.triangles.rows(), 12);
  // Face 0 is (0, 2, 3, 1): triangles (0, 2, 3) and (0, 3, 1).
  EXPECT_EQ(t.triangles.row(0), Eigen::RowVector3i(0, 2, 3));
  EXPECT_EQ(t.triangles.row(1), Eigen::RowVector3i(0, 3, 1));
  EXPECT_EQ(t.face_of_triangle[1], 0);
  EXPECT_EQ(t.face_of_triangle[11], 5);
  EXPECT_EQ(t.first_corner[3], 4);
}

TEST(NormalsTest, CubeCornersPointDiagonallyOutward) {
  const Mesh cube = test::MakeCube();
  const Positions normals = ComputeVertexNormals(cube.positions, Triangulate(cube).triangles);
  for (int v = 0; v < 8; ++v) {
    const Vec3f expected = cube.positions.row(v).normalized();
    // Fans weight the corner's faces by triangle area, so the sum is not exactly diagonal;
    // but each normal points outward into the corner's octant and has unit length.
    EXPECT_NEAR(normals.row(v).norm(), 1.0f, 1e-6f);
    EXPECT_GT(normals.row(v).dot(expected), 0.5f) << "vertex " << v;
  }
}

TEST(NormalsTest, WeightsTrianglesByArea) {
  // Vertex 0 is shared by a large triangle in the z = 0 plane and a small one in x = 0.
  Positions p(5, 3);
  p << 0, 0, 0, 4, 0, 0, 0, 4, 0, 0, 0, 1, 0, 1, 0;
  Triangles t(2, 3);
  t << 0, 1, 2, 0, 3, 4;  // normals +z (area 8) and -x (area 0.5)
  const Positions n = ComputeVertexNormals(p, t);
  const Vec3f expected = Vec3f(-0.5f * 2, 0, 8 * 2).normalized();  // sums of cross products
  EXPECT_TRUE(n.row(0).isApprox(expected.transpose(), 1e-6f)) << n.row(0);
  EXPECT_TRUE(n.row(1).isApprox(Eigen::RowVector3f(0, 0, 1)));
}

TEST(NormalsTest, ReusesTheOutputWithoutAllocating) {
  const Mesh cube = test::MakeCube();
  const Triangles triangles = Triangulate(cube).triangles;
  Positions normals;
  ComputeVertexNormals(cube.positions, triangles, &normals);
  const float* data = normals.data();
  ComputeVertexNormals(cube.positions, triangles, &normals);
  EXPECT_EQ(normals.data(), data);
}

TEST(NormalsTest, VerticesInNoTriangleGetZero) {
  Positions p = Positions::Zero(4, 3);
  p.row(1) << 1, 0, 0;
  p.row(2) << 0, 1, 0;
  Triangles t(1, 3);
  t << 0, 1, 2;
  EXPECT_EQ(ComputeVertexNormals(p, t).row(3), Eigen::RowVector3f::Zero());
}

TEST(BoundingBoxTest, HoldsEveryPoint) {
  const Box3f box = BoundingBox(test::MakeTriangles().positions);
  EXPECT_EQ(box.min(), Vec3f(0, 0, 0));
  EXPECT_EQ(box.max(), Vec3f(6, 6, 5));
  EXPECT_TRUE(BoundingBox(Positions(0, 3)).isEmpty());
}

TEST(AdjacencyTest, CubeConnectivity) {
  const Mesh cube = test::MakeCube();
  const Adjacency faces = VertexFaces(cube);
  ASSERT_EQ(faces.NumItems(), 8);
  EXPECT_THAT(ToVector(faces[0]), ElementsAre(0, 2, 4));
  const Adjacency neighbors = VertexNeighbors(cube);
  EXPECT_THAT(ToVector(neighbors[0]), ElementsAre(1, 2, 4));
  EXPECT_THAT(ToVector(neighbors[7]), ElementsAre(3, 5, 6));
  const auto edges = EdgeList(cube);
  EXPECT_EQ(edges.size(), 12u);
  for (const auto& [a, b] : edges) {
    // Cube edges join vertices whose indices differ in one bit.
    EXPECT_LT(a, b);
    EXPECT_EQ(__builtin_popcount(a ^ b), 1) << a << "-" << b;
  }
}

TEST(AdjacencyTest, QuadDiagonalsAreNotEdges) {
  const Mesh cube = test::MakeCube();
  const auto edges = EdgeList(cube);
  EXPECT_EQ(std::count(edges.begin(), edges.end(), std::make_pair(0, 3)), 0);
}

TEST(ConnectedComponentsTest, CountsSeparatePiecesAndLooseVertices) {
  Mesh mesh = test::MakeTriangles();
  std::vector<int32_t> labels;
  EXPECT_EQ(ConnectedComponents(mesh, &labels), 2);
  EXPECT_THAT(labels, ElementsAre(0, 0, 0, 0, 1, 1, 1));
  mesh.positions.conservativeResize(8, 3);
  mesh.positions.row(7) << 9, 9, 9;
  EXPECT_EQ(ConnectedComponents(mesh, &labels), 3);
  EXPECT_EQ(labels[7], 2);
}

}  // namespace
}  // namespace facies
