#include "facies/model/implicit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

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
}

}  // namespace
}  // namespace facies
