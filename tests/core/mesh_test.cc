#include "facies/core/mesh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "support/test_meshes.h"

namespace facies {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;

TEST(MeshTest, FacesAreKeptAsAuthored) {
  Mesh mesh;
  mesh.positions = Positions::Zero(5, 3);
  EXPECT_EQ(mesh.AddFace({0, 1, 2, 3}), 0);
  EXPECT_EQ(mesh.AddFace({1, 4, 2}), 1);
  EXPECT_EQ(mesh.NumFaces(), 2);
  EXPECT_EQ(mesh.NumCorners(), 7);
  EXPECT_EQ(mesh.FaceSize(0), 4);
  EXPECT_THAT(std::vector<int32_t>(mesh.Face(1).begin(), mesh.Face(1).end()),
              ::testing::ElementsAre(1, 4, 2));
}

TEST(MeshTest, UvLayouts) {
  Mesh cube = test::MakeCube();
  EXPECT_EQ(cube.uv_layout(), UvLayout::kPerCorner);
  EXPECT_EQ(cube.CornerUv(5), Vec2f(cube.uvs.row(cube.corner_uvs[5])));
  Mesh triangles = test::MakeTriangles();
  EXPECT_EQ(triangles.uv_layout(), UvLayout::kPerVertex);
  // Corner 4 is the second face's second corner: vertex 3.
  EXPECT_EQ(triangles.CornerUv(4), Vec2f(0.375f, 0.5f));
  triangles.uvs.resize(0, 2);
  EXPECT_EQ(triangles.uv_layout(), UvLayout::kNone);
}

TEST(MeshTest, FindsPartsAndLandmarksByName) {
  const Mesh cube = test::MakeCube();
  EXPECT_EQ(cube.GetPart("sides").faces.size(), 4u);
  EXPECT_EQ(cube.FindPart("nope"), nullptr);
  EXPECT_THAT(ErrorOf([&] { cube.GetPart("nope"); }), HasSubstr("no part named 'nope'"));
  EXPECT_EQ(cube.GetLandmark("corner_max").vertex, 7);
  EXPECT_THAT(ErrorOf([&] { cube.GetLandmark("nose"); }), HasSubstr("no landmark named 'nose'"));
  ASSERT_NE(cube.FindMorphTarget("grow"), nullptr);
}

TEST(MeshTest, ValidateAcceptsGoodMeshes) {
  EXPECT_EQ(ErrorOf([] { test::MakeCube().Validate("cube"); }), "");
  EXPECT_EQ(ErrorOf([] { test::MakeTriangles().Validate("tris"); }), "");
}

TEST(MeshTest, ValidateNamesWhatIsWrong) {
  Mesh bad_index = test::MakeCube();
  bad_index.corner_vertices[3] = 8;
  EXPECT_THAT(ErrorOf([&] { bad_index.Validate("cube.obj"); }),
              HasSubstr("cube.obj: face 0 names vertex 8, but the mesh has 8 vertices"));

  Mesh nan = test::MakeCube();
  nan.positions(2, 1) = std::nanf("");
  EXPECT_THAT(ErrorOf([&] { nan.Validate("x"); }),
              HasSubstr("vertex 2 has a non-finite coordinate"));

  Mesh degenerate = test::MakeTriangles();
  degenerate.AddFace({0, 1});
  EXPECT_THAT(ErrorOf([&] { degenerate.Validate("x"); }), HasSubstr("face 3 has 2 corners"));

  Mesh unsorted = test::MakeCube();
  unsorted.parts[0].vertices = {3, 1};
  EXPECT_THAT(ErrorOf([&] { unsorted.Validate("x"); }), HasSubstr("sorted and unique"));

  Mesh target = test::MakeCube();
  target.morph_targets[0].deltas.resize(5, 3);
  EXPECT_THAT(ErrorOf([&] { target.Validate("x"); }),
              HasSubstr("morph target 'grow' has 5 offsets for 8 vertices"));

  Mesh material = test::MakeCube();
  material.face_materials[1] = 2;
  EXPECT_THAT(ErrorOf([&] { material.Validate("x"); }), HasSubstr("face 1 names material 2"));
}

TEST(MeshTest, DescribeDifferenceFindsTheFirstDifference) {
  const Mesh a = test::MakeCube();
  Mesh b = a;
  EXPECT_EQ(DescribeDifference(a, b), "");
  b.positions(3, 0) = std::nextafter(b.positions(3, 0), 1.0f);
  EXPECT_THAT(DescribeDifference(a, b), HasSubstr("vertex 3"));
  b = a;
  b.landmarks[1].vertex = 6;
  EXPECT_EQ(DescribeDifference(a, b), "landmarks differ");
  b = a;
  b.uvs(b.corner_uvs[2], 1) += 0.5f;
  EXPECT_THAT(DescribeDifference(a, b), HasSubstr("UV of corner 2"));
}

}  // namespace
}  // namespace facies
