#include "facies/core/io/obj.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_meshes.h"

namespace facies {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;

TEST(ObjTest, RoundTripKeepsEverythingButMorphTargets) {
  test::TempDir dir;
  Mesh cube = test::MakeCube();
  const auto notes = WriteObj(cube, dir / "cube.obj");
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_THAT(notes[0], HasSubstr("1 were not written"));
  EXPECT_TRUE(std::filesystem::exists(dir / "cube.mtl"));
  const Mesh back = ReadObj(dir / "cube.obj");
  cube.morph_targets.clear();
  EXPECT_EQ(DescribeDifference(cube, back), "");
}

TEST(ObjTest, PerVertexUvsAndNoMaterials) {
  test::TempDir dir;
  const Mesh mesh = test::MakeTriangles();
  WriteObj(mesh, dir / "t.obj");
  EXPECT_FALSE(std::filesystem::exists(dir / "t.mtl"));
  EXPECT_EQ(DescribeDifference(mesh, ReadObj(dir / "t.obj")), "");
}

TEST(ObjTest, ReadsGroupsAsPartsAndKeepsPolygons) {
  const std::string text =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n"
      "g left\nf 1 2 3 4\ng right\nf 2 5 3\n";
  const Mesh mesh = ReadObjFromString(text, "groups.obj");
  ASSERT_EQ(mesh.NumFaces(), 2);
  EXPECT_EQ(mesh.FaceSize(0), 4);
  ASSERT_EQ(mesh.parts.size(), 2u);
  EXPECT_EQ(mesh.parts[0].name, "left");
  EXPECT_EQ(mesh.parts[1].faces, std::vector<int32_t>{1});
  EXPECT_EQ(mesh.parts[1].vertices, (std::vector<int32_t>{1, 2, 4}));
  EXPECT_EQ(mesh.uv_layout(), UvLayout::kNone);
}

TEST(ObjTest, NegativeIndicesAreRelative) {
  const Mesh mesh = ReadObjFromString("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n", "rel.obj");
  EXPECT_EQ(std::vector<int32_t>(mesh.Face(0).begin(), mesh.Face(0).end()),
            (std::vector<int32_t>{0, 1, 2}));
}

TEST(ObjTest, FaceNamingAMissingVertexGivesFileAndLine) {
  const std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n# comment\nf 1 2 3\nf 1 2 9\n";
  EXPECT_EQ(ErrorOf([&] { ReadObjFromString(text, "bad.obj"); }),
            "bad.obj:6: face names vertex 9, but the file has 3 vertices");
}

TEST(ObjTest, NonNumericCoordinatesAreRefused) {
  EXPECT_EQ(ErrorOf([] { ReadObjFromString("v 0 0 0\nv nan 1 0\nv 0 1 0\nf 1 2 3\n", "nan.obj"); }),
            "nan.obj:2: expected numbers in 'v', got 'v nan 1 0'");
  EXPECT_THAT(ErrorOf([] { ReadObjFromString("v 0 0 0\nv inf 1 0\n", "inf.obj"); }),
              HasSubstr("inf.obj:2: expected numbers"));
  EXPECT_THAT(
      ErrorOf([] { ReadObjFromString("v 0 0 0\nv 1e999 1 0\nv 0 1 0\nf 1 2 3\n", "big.obj"); }),
      HasSubstr("big.obj: vertex 1 has a non-finite coordinate"));
}

TEST(ObjTest, TextWithoutVerticesIsRefused) {
  EXPECT_EQ(ErrorOf([] { ReadObjFromString("hello world\n", "x.obj"); }),
            "x.obj: no vertices (expected 'v' lines)");
  EXPECT_EQ(ErrorOf([] { ReadObjFromString("", "empty.obj"); }), "empty.obj: the file is empty");
}

TEST(ObjTest, BadRecordNamesTheField) {
  const std::string text =
      "# facies {\"facies\":1,\"parts\":[{\"name\":\"p\",\"vertices\":[[0,7]]}]}\n"
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_EQ(ErrorOf([&] { ReadObjFromString(text, "r.obj"); }),
            "r.obj: facies record: parts[0].vertices[0]: expected indices below 3, got [0,7]");
}

}  // namespace
}  // namespace facies
