// Reading example shapes and comparing shapes.
#include "facies/rig/example_shapes.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "facies/core/error.h"
#include "facies/core/io/mesh_io.h"
#include "facies/rig/shape_metrics.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

std::string Floats(const std::vector<float>& values) {
  std::string bytes(values.size() * sizeof(float), '\0');
  std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}

std::string ErrorOf(std::string_view index, std::string_view data, int vertices) {
  try {
    ParseExampleShapes(index, data, "shapes.json", vertices);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(ExampleShapesTest, ReadsAShapeIndexAndItsData) {
  const std::vector<float> data = {1, 2, 3, 4, 5, 6, -1, -2, -3, -4, -5, -6};
  const auto shapes = ParseExampleShapes(R"({"shape": [2, 2, 3], "shapes": ["a_L", "b"]})",
                                         Floats(data), "shapes.json", 2);
  ASSERT_EQ(shapes.size(), 2u);
  EXPECT_EQ(shapes[0].label, "a_L");
  EXPECT_EQ(shapes[1].offsets(1, 2), -6.0f);
  EXPECT_EQ(shapes[0].offsets(1, 0), 4.0f);
}

TEST(ExampleShapesTest, RefusesWhatDoesNotFit) {
  const std::string six = Floats(std::vector<float>(6, 0.0f));
  EXPECT_NE(ErrorOf(R"({"shape": [1, 3, 3], "shapes": ["a"]})", six, 2)
                .find("shape[1]: the shapes have 3 vertices, the head has 2"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"shape": [1, 2, 3], "shapes": ["a"]})", six + "x", 2)
                .find("the data file has 25 bytes, expected 24"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"shape": [2, 2, 3], "shapes": ["a"]})", six + six, 2)
                .find("shapes: expected an array of 2 names"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"shape": [2, 2, 3], "shapes": ["a", "a"]})", six + six, 2)
                .find("shapes[1]: 'a' is named twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"shape": [0, 2, 3], "shapes": []})", "", 2)
                .find("shape[0]: expected a whole number in [1, 10000], got 0"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf(R"({"shape": [1, 2, 3], "shapes": ["a"]})", Floats({0, 0, 0, 0, std::nanf(""), 0}), 2)
          .find("shapes[0]: a non-finite offset"),
      std::string::npos);
  EXPECT_NE(ErrorOf("[1, 2", "", 2).find("not valid JSON"), std::string::npos);
}

TEST(ExampleShapesTest, ReadsAFolderOfPosedMeshes) {
  const Mesh rest = test::MakeCube();
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "examples";
  std::filesystem::create_directories(dir);
  Mesh posed = rest;
  posed.positions.row(0) += Vec3f(0.5f, 0, 0).transpose();
  WriteMesh(posed, dir / "jawOpen.obj");
  const auto shapes = ReadExampleShapes(dir, rest);
  ASSERT_EQ(shapes.size(), 1u);
  EXPECT_EQ(shapes[0].label, "jawOpen");
  EXPECT_NEAR(shapes[0].offsets(0, 0), 0.5f, 1e-6f);
  EXPECT_NEAR(shapes[0].offsets.bottomRows(rest.NumVertices() - 1).norm(), 0.0f, 1e-6f);
  Mesh other = rest;
  other.positions.conservativeResize(rest.NumVertices() - 1, 3);
  EXPECT_THROW(ReadExampleShapes(dir, other), Error);
}

TEST(ShapeMetricsTest, MeasuresDirectionSizeLandmarksAndNormals) {
  ShapeArea area;
  area.vertices = {0, 1, 2, 3};
  area.landmarks = {1};
  area.landmark_names = {"tip"};
  area.normals = Positions::Zero(4, 3);
  area.normals.col(2).setOnes();  // every normal +z
  area.mm_per_unit = 10.0f;
  Positions target = Positions::Zero(4, 3);
  target.row(1) << 0.0f, 0.3f, 0.1f;  // 3.2 mm, out of the face
  target.row(2) << 0.0f, 0.1f, 0.1f;
  ShapeComparison same = CompareShapes(area, target, target);
  EXPECT_NEAR(same.cosine, 1.0, 1e-9);
  EXPECT_NEAR(same.magnitude, 1.0, 1e-9);
  EXPECT_EQ(same.landmarks_moved, 1);
  EXPECT_EQ(same.landmarks_within, 1);
  EXPECT_EQ(same.normal_vertices, 2);
  EXPECT_NEAR(same.normal_agreement, 1.0, 1e-9);
  EXPECT_TRUE(same.Passes());
  // Twice as far: magnitude 2, the landmark 3.2 mm off (tolerance 1.5 mm).
  const ShapeComparison far = CompareShapes(area, 2 * target, target);
  EXPECT_NEAR(far.magnitude, 2.0, 1e-9);
  EXPECT_EQ(far.landmarks_within, 0);
  EXPECT_EQ(far.worst_landmark, "tip");
  EXPECT_NEAR(far.worst_landmark_mm, 10 * target.row(1).norm(), 1e-5);
  EXPECT_FALSE(far.Passes());
  // Sunk into the face instead of out of it: the normal sign disagrees.
  Positions sunk = target;
  sunk.col(2) *= -1.0f;
  EXPECT_NEAR(CompareShapes(area, sunk, target).normal_agreement, 0.0, 1e-9);
}

}  // namespace
}  // namespace facies
