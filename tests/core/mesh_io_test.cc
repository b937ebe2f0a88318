#include "facies/core/io/mesh_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_meshes.h"

namespace facies {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;

TEST(MeshIoTest, FormatNames) {
  EXPECT_EQ(MeshFormatFromString(".GLB"), MeshFormat::kGlb);
  EXPECT_EQ(MeshFormatFromString("ply"), MeshFormat::kPly);
  EXPECT_EQ(MeshFormatFromString("stl"), std::nullopt);
  for (MeshFormat f : {MeshFormat::kObj, MeshFormat::kPly, MeshFormat::kGltf, MeshFormat::kGlb}) {
    EXPECT_EQ(MeshFormatFromString(ToString(f)), f);
  }
  EXPECT_EQ(ErrorOf([] { MeshFormatForPath("out/x.stl"); }),
            "out/x.stl: unknown mesh format '.stl' (expected .obj, .ply, .gltf or .glb)");
}

TEST(MeshIoTest, ReadingPicksTheFormatByContent) {
  test::TempDir dir;
  const Mesh cube = test::MakeCube();
  WriteMesh(cube, dir / "a.glb");
  WriteMesh(cube, dir / "b.ply");
  std::filesystem::rename(dir / "a.glb", dir / "a.obj");  // misnamed
  std::filesystem::rename(dir / "b.ply", dir / "b.dat");
  EXPECT_EQ(DetectMeshFormat(dir / "a.obj"), MeshFormat::kGlb);
  EXPECT_EQ(DescribeDifference(cube, ReadMesh(dir / "a.obj")), "");
  EXPECT_EQ(ReadMesh(dir / "b.dat").NumFaces(), 6);
}

TEST(MeshIoTest, EveryFormatToEveryOther) {
  test::TempDir dir;
  Mesh cube = test::MakeCube();
  cube.morph_targets.clear();  // only glTF keeps them
  const char* names[] = {"m.obj", "m.ply", "m.gltf", "m.glb"};
  for (const char* from : names) {
    WriteMesh(cube, dir / from);
    const Mesh read = ReadMesh(dir / from);
    for (const char* to : names) {
      const std::string out = std::string("out_") + to;
      WriteMesh(read, dir / out);
      EXPECT_EQ(DescribeDifference(cube, ReadMesh(dir / out)), "") << from << " -> " << to;
    }
  }
}

TEST(MeshIoTest, RolesAndLooksTravelInEveryFormat) {
  test::TempDir dir;
  Mesh cube = test::MakeCube();
  cube.morph_targets.clear();
  cube.parts[0].role = PartRole::kEyeball;
  cube.parts[0].side = Side::kLeft;
  cube.parts[1].role = PartRole::kFace;
  cube.materials[1].look = Look::kSclera;
  for (const char* name : {"m.obj", "m.ply", "m.gltf", "m.glb"}) {
    WriteMesh(cube, dir / name);
    const Mesh read = ReadMesh(dir / name);
    EXPECT_EQ(DescribeDifference(cube, read), "") << name;
    EXPECT_EQ(read.FindPart(PartRole::kEyeball, Side::kLeft), &read.parts[0]) << name;
    EXPECT_EQ(read.materials[1].look, Look::kSclera) << name;
    EXPECT_EQ(read.materials[0].look, Look::kNone) << name;
  }
}

TEST(MeshIoTest, MissingEmptyAndDirectoryInputs) {
  test::TempDir dir;
  EXPECT_EQ(ErrorOf([&] { ReadMesh(dir / "missing.obj"); }),
            (dir / "missing.obj").string() + ": no such file");
  EXPECT_EQ(ErrorOf([&] { ReadMesh(dir.path()); }),
            dir.path().string() + ": is a directory, expected a regular file");
  for (const char* name : {"empty.obj", "empty.ply", "empty.glb"}) {
    test::WriteText(dir / name, "");
    EXPECT_EQ(ErrorOf([&] { ReadMesh(dir / name); }),
              (dir / name).string() + ": the file is empty");
  }
}

TEST(MeshIoTest, OutputFolderMustExistAndNothingIsLeftBehind) {
  test::TempDir dir;
  const Mesh cube = test::MakeCube();
  for (const char* name : {"nowhere/x.obj", "nowhere/x.ply", "nowhere/x.glb"}) {
    EXPECT_THAT(ErrorOf([&] { WriteMesh(cube, dir / name); }), HasSubstr("does not exist")) << name;
  }
  EXPECT_THAT(ErrorOf([&] { WriteMesh(cube, dir.path()); }), HasSubstr("unknown mesh format"));
  Mesh bad = cube;
  bad.corner_vertices[0] = 99;
  for (const char* name : {"bad.obj", "bad.ply", "bad.glb"}) {
    EXPECT_THAT(ErrorOf([&] { WriteMesh(bad, dir / name); }), HasSubstr("names vertex 99"));
  }
  EXPECT_EQ(dir.CountEntries(), 0);
}

}  // namespace
}  // namespace facies
