#include "facies/core/io/ply.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_meshes.h"

namespace facies {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;

class PlyRoundTrip : public ::testing::TestWithParam<PlyEncoding> {};

TEST_P(PlyRoundTrip, KeepsEverythingButMorphTargets) {
  test::TempDir dir;
  Mesh cube = test::MakeCube();
  EXPECT_EQ(WritePly(cube, dir / "cube.ply", GetParam()).size(), 1u);
  const Mesh back = ReadPly(dir / "cube.ply");
  cube.morph_targets.clear();
  EXPECT_EQ(DescribeDifference(cube, back), "");
  const Mesh triangles = test::MakeTriangles();
  WritePly(triangles, dir / "t.ply", GetParam());
  EXPECT_EQ(DescribeDifference(triangles, ReadPly(dir / "t.ply")), "");
}

INSTANTIATE_TEST_SUITE_P(Encodings, PlyRoundTrip,
                         ::testing::Values(PlyEncoding::kAscii, PlyEncoding::kBinaryLittleEndian));

TEST(PlyTest, ReadsOtherToolsFiles) {
  // Doubles, an unknown element, normals and a big-endian body.
  const std::string ascii =
      "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 3\n"
      "property double x\nproperty double y\nproperty double z\nproperty float nx\n"
      "element edge 1\nproperty int a\nproperty int b\n"
      "element face 1\nproperty list uchar uint vertex_index\nend_header\n"
      "0 0 0 1\n1 0 0 1\n0 1 0 1\n\n0 1\n3 0 1 2\n";
  const Mesh mesh = ReadPlyFromString(ascii, "a.ply");
  EXPECT_EQ(mesh.NumVertices(), 3);
  EXPECT_EQ(mesh.positions(1, 0), 1.0f);
  EXPECT_EQ(mesh.NumFaces(), 1);

  std::string big =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  auto put_be = [&big](uint32_t bits) {
    for (int shift = 24; shift >= 0; shift -= 8) big.push_back(static_cast<char>(bits >> shift));
  };
  const float coords[9] = {0, 0, 0, 2, 0, 0, 0, 3, 0};
  for (float c : coords) {
    uint32_t bits;
    std::memcpy(&bits, &c, 4);
    put_be(bits);
  }
  big.push_back(3);
  for (uint32_t i : {0u, 1u, 2u}) put_be(i);
  const Mesh be = ReadPlyFromString(big, "be.ply");
  EXPECT_EQ(be.positions(2, 1), 3.0f);
}

TEST(PlyTest, HeaderErrorsNameTheLine) {
  EXPECT_EQ(ErrorOf([] {
              ReadPlyFromString("ply\nformat ascii 1.0\nelement vertex x\nend_header\n", "h.ply");
            }),
            "h.ply:3: expected 'element <name> <count>', got 'element vertex x'");
  // A count with anything after its digits (the fuzzer's crash: "8_indices").
  EXPECT_EQ(ErrorOf([] {
              ReadPlyFromString("ply\nformat ascii 1.0\nelement vertex 8_indices\nend_header\n",
                                "h.ply");
            }),
            "h.ply:3: expected 'element <name> <count>', got 'element vertex 8_indices'");
  // A list where one number is used: the crash's second half (a list of none).
  EXPECT_THAT(ErrorOf([] {
                ReadPlyFromString(
                    "ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar "
                    "float x\nproperty float y\nproperty float z\nend_header\n0 1 "
                    "2\n",
                    "h.ply");
              }),
              HasSubstr(": vertex 0 (x): expected one value, got a list of 0"));
  EXPECT_EQ(ErrorOf([] {
              ReadPlyFromString(
                  "ply\nformat ascii 1.0\nelement vertex 1\nproperty quux x\nend_header\n",
                  "h.ply");
            }),
            "h.ply:4: unknown type 'quux'");
  EXPECT_THAT(
      ErrorOf([] { ReadPlyFromString("ply\nformat ascii 1.0\nelement vertex 1\n", "h.ply"); }),
      HasSubstr("no 'end_header'"));
  EXPECT_THAT(ErrorOf([] { ReadPlyFromString("solid cube\n", "stl.ply"); }),
              HasSubstr("not a PLY file"));
}

TEST(PlyTest, BodyErrorsNameTheLineOrItem) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  EXPECT_EQ(
      ErrorOf([&] { ReadPlyFromString(header + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", "b.ply"); }),
      "b.ply:11: vertex 1 (y): expected a number, got 'zero'");
  EXPECT_THAT(
      ErrorOf([&] { ReadPlyFromString(header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "b.ply"); }),
      HasSubstr("b.ply: face 0 names vertex 7, but the mesh has 3 vertices"));
  EXPECT_THAT(
      ErrorOf([&] { ReadPlyFromString(header + "0 0 0\n1 0 0\n0 1 nan\n3 0 1 2\n", "b.ply"); }),
      HasSubstr("vertex 2 has a non-finite coordinate"));
  EXPECT_THAT(ErrorOf([&] { ReadPlyFromString(header + "0 0 0\n1 0 0\n", "b.ply"); }),
              HasSubstr("truncated"));
}

TEST(PlyTest, TruncatedBinaryFileIsRefused) {
  test::TempDir dir;
  WritePly(test::MakeCube(), dir / "cube.ply", PlyEncoding::kBinaryLittleEndian);
  const std::string bytes = test::ReadBytes(dir / "cube.ply");
  for (size_t cut : {bytes.size() - 1, bytes.size() - 50, bytes.size() / 2}) {
    const std::string message =
        ErrorOf([&] { ReadPlyFromString(bytes.substr(0, cut), "cut.ply"); });
    EXPECT_THAT(message, HasSubstr("cut.ply")) << cut;
    EXPECT_THAT(message,
                ::testing::AnyOf(HasSubstr("truncated"), HasSubstr("more than the file can hold")));
  }
}

TEST(PlyTest, HugeCountsAreRefusedBeforeAllocating) {
  const std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n\x01\x02";
  EXPECT_THAT(ErrorOf([&] { ReadPlyFromString(bytes, "huge.ply"); }),
              HasSubstr("declares 4000000000 items, more than the file can hold"));
}

}  // namespace
}  // namespace facies
