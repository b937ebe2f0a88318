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

TEST(ObjTest, RecordRolesAreReadAndBadOnesNamed) {
  const std::string mesh = "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl white\nf 1 2 3\n";
  auto with = [&](const std::string& record) { return "# facies " + record + "\n" + mesh; };
  // Without roles in the record, parts and materials have none (the kit's names give them in
  // the model module's AssignIctRoles).
  const Mesh plain = ReadObjFromString(
      with(R"({"facies":1,"parts":[{"name":"eyeball_left","vertices":[[0,2]]}]})"), "p.obj");
  EXPECT_EQ(plain.parts[0].role, PartRole::kNone);
  const Mesh read = ReadObjFromString(
      with(
          R"({"facies":1,"parts":[{"name":"e","vertices":[[0,2]],"role":"iris","side":"right"}]})"),
      "r.obj");
  EXPECT_EQ(read.parts[0].role, PartRole::kIris);
  EXPECT_EQ(read.parts[0].side, Side::kRight);
  EXPECT_EQ(
      ErrorOf([&] {
        ReadObjFromString(with(R"({"facies":1,"parts":[{"name":"e","role":"eye"}]})"), "b.obj");
      }),
      "b.obj: facies record: parts[0].role: expected one of " + PartRoleNames() + ", got \"eye\"");
  EXPECT_EQ(ErrorOf([&] {
              ReadObjFromString(with(R"({"facies":1,"parts":[{"name":"e","side":1}]})"), "s.obj");
            }),
            "s.obj: facies record: parts[0].side: expected one of none, left, right, got 1");
  // Looks are keyed by material name; this OBJ's material has no MTL, so it is not one.
  EXPECT_EQ(
      ErrorOf([&] { ReadObjFromString(with(R"({"facies":1,"looks":{"x":"skin"}})"), "l.obj"); }),
      "l.obj: facies record: looks.x: expected the name of one of the mesh's materials");
  EXPECT_EQ(ErrorOf([&] { ReadObjFromString(with(R"({"facies":1,"looks":["skin"]})"), "a.obj"); }),
            "a.obj: facies record: looks: expected an object of material names and looks, got "
            "[\"skin\"]");
}

}  // namespace
}  // namespace facies
