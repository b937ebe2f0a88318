#include "facies/core/io/gltf.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "support/test_meshes.h"

namespace facies {
namespace {

using nlohmann::json;
using test::ErrorOf;
using ::testing::HasSubstr;

MorphAnimation MakeAnimation(Interpolation interpolation) {
  MorphAnimation animation;
  animation.name = "pulse";
  animation.interpolation = interpolation;
  animation.times = {0.0f, 0.5f, 1.25f};
  animation.weights.resize(3, 1);
  animation.weights << 0.0f, 1.0f, 0.25f;
  if (interpolation == Interpolation::kCubicSpline) {
    animation.in_tangents.resize(3, 1);
    animation.in_tangents << 0.0f, 0.5f, -1.0f;
    animation.out_tangents.resize(3, 1);
    animation.out_tangents << 2.0f, 0.0f, 0.0f;
  }
  return animation;
}

TEST(GltfTest, GlbAndGltfRoundTripExactly) {
  test::TempDir dir;
  const Mesh cube = test::MakeCube();
  for (const char* name : {"cube.glb", "cube.gltf"}) {
    WriteGltf(cube, dir / name);
    EXPECT_EQ(DescribeDifference(cube, ReadGltf(dir / name).mesh), "") << name;
  }
  const Mesh triangles = test::MakeTriangles();
  WriteGltf(triangles, dir / "t.glb");
  const Mesh back = ReadGltf(dir / "t.glb").mesh;
  EXPECT_EQ(DescribeDifference(triangles, back), "");
  EXPECT_EQ(back.uv_layout(), UvLayout::kPerVertex);
}

TEST(GltfTest, AnimationsOfWeightsRoundTrip) {
  test::TempDir dir;
  for (Interpolation interpolation :
       {Interpolation::kStep, Interpolation::kLinear, Interpolation::kCubicSpline}) {
    const GltfScene scene{test::MakeCube(), {MakeAnimation(interpolation)}};
    WriteGltf(scene, dir / "anim.glb");
    const GltfScene back = ReadGltf(dir / "anim.glb");
    ASSERT_EQ(back.animations.size(), 1u);
    EXPECT_EQ(back.animations[0], scene.animations[0]) << ToString(interpolation);
  }
}

TEST(GltfTest, AnimationOfTheWrongShapeIsRefused) {
  test::TempDir dir;
  GltfScene scene{test::MakeCube(), {MakeAnimation(Interpolation::kLinear)}};
  scene.animations[0].weights.resize(3, 2);
  EXPECT_THAT(ErrorOf([&] { WriteGltf(scene, dir / "a.glb"); }),
              HasSubstr("weights is 3 by 2, expected 3 keys by 1 morph targets"));
  scene.animations[0] = MakeAnimation(Interpolation::kLinear);
  scene.animations[0].times[2] = 0.5f;
  EXPECT_THAT(ErrorOf([&] { WriteGltf(scene, dir / "a.glb"); }),
              HasSubstr("key times must increase"));
  EXPECT_EQ(dir.CountEntries(), 0);
}

// The JSON of a .gltf written by facies, for checking and editing.
json WrittenJson(const test::TempDir& dir, const Mesh& mesh) {
  WriteGltf(mesh, dir / "m.gltf");
  return json::parse(test::ReadBytes(dir / "m.gltf"));
}

TEST(GltfTest, StructureIsWhatEnginesExpect) {
  test::TempDir dir;
  const Mesh cube = test::MakeCube();
  const json gltf = WrittenJson(dir, cube);
  EXPECT_EQ(gltf["asset"]["version"], "2.0");
  const json& mesh = gltf["meshes"][0];
  // One primitive per run of materials: faces 0-1 red, 2-3 glass, 4-5 red.
  ASSERT_EQ(mesh["primitives"].size(), 3u);
  EXPECT_EQ(mesh["extras"]["targetNames"], json({"grow"}));
  EXPECT_EQ(mesh["weights"].size(), 1u);
  EXPECT_EQ(gltf["nodes"][0]["scale"], json({0.01, 0.01, 0.01}));
  const json& primitive = mesh["primitives"][0];
  EXPECT_EQ(primitive["targets"].size(), 1u);
  const json& position = gltf["accessors"][primitive["attributes"]["POSITION"].get<int>()];
  // 24 corners, each with its own UV row: 24 glTF vertices after splitting at seams.
  EXPECT_EQ(position["count"], 24);
  EXPECT_EQ(position["min"], json({-0.5, -0.5, -0.5}));
  EXPECT_EQ(position["max"], json({0.5, 0.5, 0.5}));
  const json& target = gltf["accessors"][primitive["targets"][0]["POSITION"].get<int>()];
  EXPECT_EQ(target["count"], 24);
  EXPECT_TRUE(target.contains("min") && target.contains("max"));
  size_t triangles = 0;
  for (const json& p : mesh["primitives"])
    triangles += gltf["accessors"][p["indices"].get<int>()]["count"].get<size_t>() / 3;
  EXPECT_EQ(triangles, 12u);
  EXPECT_EQ(gltf["materials"][1]["alphaMode"], "BLEND");
}

// Two separate quads with a material each (so two primitives) and targets that move one
// vertex of the first quad, all of both, and nothing.
Mesh TwoQuads() {
  Mesh mesh;
  mesh.positions.resize(8, 3);
  for (int v = 0; v < 8; ++v) {
    mesh.positions.row(v) << static_cast<float>(v & 1) + (v >= 4 ? 3.0f : 0.0f),
        static_cast<float>((v >> 1) & 1), 0.0f;
  }
  mesh.AddFace({0, 1, 3, 2});
  mesh.AddFace({4, 5, 7, 6});
  mesh.materials = {{"a", Vec3f(1, 0, 0), Vec3f(0, 0, 0), 8.0f, 1.0f, ""},
                    {"b", Vec3f(0, 0, 1), Vec3f(0, 0, 0), 8.0f, 1.0f, ""}};
  mesh.face_materials = {0, 1};
  MorphTarget corner{"corner", Positions::Zero(8, 3)};
  corner.deltas.row(3) << 0.25f, -0.5f, 1.75f;
  MorphTarget lift{"lift", Positions::Zero(8, 3)};
  for (int v = 0; v < 8; ++v) lift.deltas.row(v) << 0.0f, 0.0f, 0.125f * static_cast<float>(v + 1);
  mesh.morph_targets = {corner, lift, {"still", Positions::Zero(8, 3)}};
  return mesh;
}

TEST(GltfTest, MorphTargetsAreStoredTheSmallestWay) {
  test::TempDir dir;
  const Mesh mesh = TwoQuads();
  const json gltf = WrittenJson(dir, mesh);
  const json& primitives = gltf["meshes"][0]["primitives"];
  ASSERT_EQ(primitives.size(), 2u);
  auto accessor = [&](int primitive, int target) -> const json& {
    return gltf["accessors"][primitives[primitive]["targets"][target]["POSITION"].get<int>()];
  };
  // corner: one moved vertex, sparse (a 1-byte index and 12 bytes, against 8 x 12 dense), on
  // the first quad's primitive only; the second quad gets the all-zero accessor.
  const json& corner = accessor(0, 0);
  EXPECT_FALSE(corner.contains("bufferView"));
  EXPECT_EQ(corner["sparse"]["count"], 1);
  EXPECT_EQ(corner["sparse"]["indices"]["componentType"], 5121);
  EXPECT_EQ(corner["min"], json({0.0, -0.5, 0.0}));
  EXPECT_EQ(corner["max"], json({0.25, 0.0, 1.75}));
  const json& zero = accessor(1, 0);
  EXPECT_FALSE(zero.contains("bufferView") || zero.contains("sparse"));
  EXPECT_EQ(zero["count"], 8);
  EXPECT_EQ(zero["min"], json({0.0, 0.0, 0.0}));
  // lift moves every vertex: dense, the same accessor on both primitives.
  EXPECT_TRUE(accessor(0, 1).contains("bufferView"));
  EXPECT_FALSE(accessor(0, 1).contains("sparse"));
  EXPECT_EQ(primitives[0]["targets"][1], primitives[1]["targets"][1]);
  // still moves nothing: no bytes at all, on every primitive (glTF needs the same number of
  // targets on each).
  EXPECT_EQ(primitives[0]["targets"][2], primitives[1]["targets"][0]);
  EXPECT_EQ(primitives[1]["targets"][2], primitives[1]["targets"][0]);
  // 16-bit indices for a small mesh.
  EXPECT_EQ(gltf["accessors"][primitives[0]["indices"].get<int>()]["componentType"], 5123);
  // And it all reads back exactly, as GLB too.
  EXPECT_EQ(DescribeDifference(mesh, ReadGltf(dir / "m.gltf").mesh), "");
  WriteGltf(mesh, dir / "m.glb");
  EXPECT_EQ(DescribeDifference(mesh, ReadGltf(dir / "m.glb").mesh), "");
}

TEST(GltfTest, QuantizedMorphTargetsAreWithinHalfAStep) {
  test::TempDir dir;
  const Mesh mesh = TwoQuads();
  GltfWriteOptions options;
  options.quantize_morph_targets = true;
  WriteGltf(mesh, dir / "q.gltf", options);
  const json gltf = json::parse(test::ReadBytes(dir / "q.gltf"));
  EXPECT_EQ(gltf["extensionsRequired"], json({"KHR_mesh_quantization"}));
  EXPECT_EQ(gltf["extensionsUsed"], json({"KHR_mesh_quantization"}));
  // The largest displacement is 1.75: the smallest power of two with 1.75 <= 32767 x step.
  const double step = gltf["meshes"][0]["extras"]["facies"]["quantizationStep"];
  EXPECT_EQ(step, std::ldexp(1.0, -14));
  EXPECT_EQ(gltf["nodes"][0]["scale"], json({step, step, step}));
  const json& primitive = gltf["meshes"][0]["primitives"][0];
  const json& corner = gltf["accessors"][primitive["targets"][0]["POSITION"].get<int>()];
  EXPECT_EQ(corner["componentType"], 5122);  // SHORT, not normalised
  EXPECT_EQ(corner["max"][2], std::round(1.75 / step));
  // Packed 6-byte values and 1-byte indices beat 8-byte dense elements even when every vertex
  // moves.
  EXPECT_TRUE(gltf["accessors"][primitive["targets"][1]["POSITION"].get<int>()].contains("sparse"));
  auto expect_close = [](const Mesh& back, const Mesh& mesh, double step) {
    EXPECT_EQ(back.positions, mesh.positions);  // a power-of-two step is exact
    EXPECT_EQ(back.meters_per_unit, mesh.meters_per_unit);
    ASSERT_EQ(back.morph_targets.size(), mesh.morph_targets.size());
    for (size_t t = 0; t < mesh.morph_targets.size(); ++t) {
      EXPECT_LE((back.morph_targets[t].deltas - mesh.morph_targets[t].deltas).cwiseAbs().maxCoeff(),
                step / 2)
          << t;
    }
  };
  expect_close(ReadGltf(dir / "q.gltf").mesh, mesh, step);

  // A grid of 20 x 20 vertices (2-byte sparse indices) that one target moves entirely: dense
  // SHORTs, each padded to 8 bytes (vertex attributes are 4-byte aligned).
  Mesh grid;
  grid.positions.resize(400, 3);
  for (int v = 0; v < 400; ++v) grid.positions.row(v) << v % 20, v / 20, 0.0f;
  for (int y = 0; y + 1 < 20; ++y) {
    for (int x = 0; x + 1 < 20; ++x)
      grid.AddFace({20 * y + x, 20 * y + x + 1, 20 * y + x + 21, 20 * y + x + 20});
  }
  MorphTarget wave{"wave", Positions::Zero(400, 3)};
  for (int v = 0; v < 400; ++v) wave.deltas(v, 2) = std::sin(0.1f * static_cast<float>(v)) + 2;
  grid.morph_targets.push_back(wave);
  WriteGltf(grid, dir / "grid.gltf", options);
  const json grid_gltf = json::parse(test::ReadBytes(dir / "grid.gltf"));
  const json& dense =
      grid_gltf["accessors"]
               [grid_gltf["meshes"][0]["primitives"][0]["targets"][0]["POSITION"].get<int>()];
  EXPECT_EQ(grid_gltf["bufferViews"][dense["bufferView"].get<int>()]["byteStride"], 8);
  expect_close(ReadGltf(dir / "grid.gltf").mesh, grid,
               grid_gltf["meshes"][0]["extras"]["facies"]["quantizationStep"]);
}

TEST(GltfTest, BadSparseAccessorsAreRefused) {
  test::TempDir dir;
  json gltf = WrittenJson(dir, TwoQuads());
  const int corner = gltf["meshes"][0]["primitives"][0]["targets"][0]["POSITION"];
  gltf["accessors"][corner]["sparse"]["count"] = 9;
  test::WriteText(dir / "bad.gltf", gltf.dump());
  EXPECT_THAT(ErrorOf([&] { ReadGltf(dir / "bad.gltf"); }),
              HasSubstr("accessor " + std::to_string(corner) +
                        " (primitive 0 morph target 0 POSITION): sparse.count is 9, expected 1 "
                        "to 8"));
  gltf["accessors"][corner]["sparse"]["count"] = 1;
  gltf["accessors"][corner]["sparse"]["indices"]["componentType"] = 5126;
  test::WriteText(dir / "bad.gltf", gltf.dump());
  EXPECT_THAT(ErrorOf([&] { ReadGltf(dir / "bad.gltf"); }),
              HasSubstr("sparse indices of component type 5126"));
}

TEST(GltfTest, ReadsFilesFromOtherToolsAsTriangles) {
  test::TempDir dir;
  json gltf = WrittenJson(dir, test::MakeCube());
  for (json& primitive : gltf["meshes"][0]["primitives"]) {
    primitive["attributes"].erase("_VERTEX_ID");
    primitive["attributes"].erase("_FACIES_UV");
  }
  gltf["meshes"][0]["extras"].erase("facies");
  test::WriteText(dir / "foreign.gltf", gltf.dump());
  const Mesh mesh = ReadGltf(dir / "foreign.gltf").mesh;
  EXPECT_EQ(mesh.NumVertices(), 24);
  EXPECT_EQ(mesh.NumFaces(), 12);
  EXPECT_EQ(mesh.uv_layout(), UvLayout::kPerVertex);
  EXPECT_EQ(mesh.morph_targets.at(0).name, "grow");
  EXPECT_EQ(mesh.meters_per_unit, 0.01);
}

TEST(GltfTest, MorphTargetWithTheWrongVertexCountNamesTheAccessor) {
  test::TempDir dir;
  json gltf = WrittenJson(dir, test::MakeCube());
  const int target = gltf["meshes"][0]["primitives"][0]["targets"][0]["POSITION"];
  gltf["accessors"][target]["count"] = 20;
  test::WriteText(dir / "bad.gltf", gltf.dump());
  EXPECT_EQ(ErrorOf([&] { ReadGltf(dir / "bad.gltf"); }),
            (dir / "bad.gltf").string() + ": accessor " + std::to_string(target) +
                " (primitive 0 morph target 0 POSITION) has 20 elements, but the primitive has 24 "
                "vertices");
}

TEST(GltfTest, AccessorsPastTheirBufferAreRefused) {
  test::TempDir dir;
  json gltf = WrittenJson(dir, test::MakeCube());
  const int position = gltf["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
  gltf["accessors"][position]["count"] = 1000;
  test::WriteText(dir / "long.gltf", gltf.dump());
  EXPECT_THAT(ErrorOf([&] { ReadGltf(dir / "long.gltf"); }),
              HasSubstr("accessor " + std::to_string(position) +
                        " (primitive 0 POSITION): 1000 elements run past the end of buffer view"));
  json indices = WrittenJson(dir, test::MakeCube());
  indices["meshes"][0]["primitives"][0]["indices"] = 999;
  test::WriteText(dir / "idx.gltf", indices.dump());
  EXPECT_THAT(
      ErrorOf([&] { ReadGltf(dir / "idx.gltf"); }),
      HasSubstr("idx.gltf: not a valid glTF file: primitive indices accessor out of bounds"));
}

TEST(GltfTest, NonFiniteCoordinatesAreRefused) {
  test::TempDir dir;
  WriteGltf(test::MakeCube(), dir / "cube.glb");
  std::string bytes = test::ReadBytes(dir / "cube.glb");
  // GLB: 12-byte header, then the JSON chunk (length, type, text), then the BIN chunk.
  uint32_t json_length;
  std::memcpy(&json_length, bytes.data() + 12, 4);
  const json gltf = json::parse(bytes.substr(20, json_length));
  const int position = gltf["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
  const json& view = gltf["bufferViews"][gltf["accessors"][position]["bufferView"].get<int>()];
  const size_t offset = 20 + json_length + 8 + view.value("byteOffset", 0) + 4 * 3 * 5 + 4;
  const float nan = NAN;
  std::memcpy(bytes.data() + offset, &nan, 4);  // y of glTF vertex 5
  EXPECT_THAT(ErrorOf([&] { ReadGltfFromMemory(bytes, "nan.glb"); }),
              HasSubstr("nan.glb: accessor " + std::to_string(position) +
                        " (primitive 0 POSITION): vertex 5 has a non-finite coordinate"));
}

TEST(GltfTest, TruncatedGlbIsRefused) {
  test::TempDir dir;
  WriteGltf(test::MakeCube(), dir / "cube.glb");
  const std::string bytes = test::ReadBytes(dir / "cube.glb");
  for (size_t cut : {size_t{10}, size_t{100}, bytes.size() / 2, bytes.size() - 4}) {
    EXPECT_THAT(ErrorOf([&] { ReadGltfFromMemory(bytes.substr(0, cut), "cut.glb"); }),
                HasSubstr("cut.glb: "))
        << cut;
  }
}

TEST(GltfTest, FilesWithoutAMeshAreRefused) {
  EXPECT_EQ(ErrorOf([] { ReadGltfFromMemory(R"({"asset":{"version":"2.0"}})", "none.gltf"); }),
            "none.gltf: the file has no mesh");
  EXPECT_THAT(ErrorOf([] { ReadGltfFromMemory("{not json", "junk.gltf"); }),
              HasSubstr("junk.gltf: not a valid glTF file"));
}

}  // namespace
}  // namespace facies
