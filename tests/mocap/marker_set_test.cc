#include "facies/mocap/marker_set.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <set>
#include <string>

#include "facies/core/normals.h"
#include "support/default_rig.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// The fuzzer's mesh (fuzz/marker_set_fuzzer.cc): five vertices, a quad (face 0) and a triangle
// (face 1), landmarks nose_tip and chin.
Mesh SmallMesh(double meters_per_unit = 0.0) {
  Mesh mesh;
  mesh.positions.resize(5, 3);
  for (int i = 0; i < 5; ++i) mesh.positions.row(i) << float(i & 1), float((i >> 1) & 1), 0.5f * i;
  mesh.AddFace({0, 1, 3, 2});
  mesh.AddFace({1, 4, 3});
  mesh.landmarks = {{"nose_tip", 4}, {"chin", 0}};
  mesh.meters_per_unit = meters_per_unit;
  return mesh;
}

MarkerSet FromJson(const std::string& markers, const Mesh& mesh = SmallMesh()) {
  return MarkerSetFromJson(R"({"facies_markers": 1, "markers": [)" + markers + "]}", "m.json",
                           mesh);
}

std::string ErrorOf(const std::string& markers) {
  return test::ErrorOf([&] { FromJson(markers); });
}

TEST(MarkerSet, ResolvesEachKindOfPlacement) {
  const MarkerSet set = FromJson(R"(
    {"name": "NOSE", "landmark": "nose_tip", "height_mm": 3},
    {"name": "V2", "vertex": 2, "rigid": true},
    {"name": "QUAD", "face": 0, "weights": [0.1, 0.2, 0.3, 0.4006]},
    {"name": "TRI", "face": 1, "weights": [0, 0.5, 0.5], "note": "ignored"},
    {"name": "BAND", "point": [1, -2, 3.5], "rigid": true})");
  ASSERT_EQ(set.markers.size(), 5u);
  const MarkerPlacement& nose = set.markers[0];
  EXPECT_EQ(nose.name, "NOSE");
  EXPECT_THAT(nose.vertices, ElementsAre(4));
  EXPECT_THAT(nose.weights, ElementsAre(1.0f));
  EXPECT_FLOAT_EQ(nose.height, 0.3f);  // 3 mm in centimetres: the mesh does not say its unit
  EXPECT_FALSE(nose.rigid);
  EXPECT_THAT(set.markers[1].vertices, ElementsAre(2));
  EXPECT_TRUE(set.markers[1].rigid);
  EXPECT_EQ(set.markers[1].height, 0.0f);
  const MarkerPlacement& quad = set.markers[2];
  EXPECT_THAT(quad.vertices, ElementsAre(0, 1, 3, 2));  // the face's corners, in order
  ASSERT_EQ(quad.weights.size(), 4u);
  EXPECT_NEAR(quad.weights[0] + quad.weights[1] + quad.weights[2] + quad.weights[3], 1.0f, 1e-6);
  EXPECT_NEAR(quad.weights[3], 0.4006 / 1.0006, 1e-6);  // normalised
  EXPECT_THAT(set.markers[3].vertices, ElementsAre(1, 4, 3));
  const MarkerPlacement& band = set.markers[4];
  EXPECT_TRUE(band.vertices.empty());
  EXPECT_TRUE(band.point.isApprox(Vec3f(1, -2, 3.5f)));
  EXPECT_EQ(set.Find("TRI"), &set.markers[3]);
  EXPECT_EQ(set.Find("tri"), nullptr);
}

TEST(MarkerSet, HeightIsInMillimetresWhateverTheMeshUnit) {
  const std::string marker = R"({"name": "A", "vertex": 0, "height_mm": 2})";
  EXPECT_FLOAT_EQ(FromJson(marker, SmallMesh(0.01)).markers[0].height, 0.2f);
  EXPECT_FLOAT_EQ(FromJson(marker, SmallMesh(1.0)).markers[0].height, 0.002f);
  EXPECT_FLOAT_EQ(FromJson(marker, SmallMesh(0.001)).markers[0].height, 2.0f);
}

TEST(MarkerSet, ErrorsNameTheFileAndField) {
  EXPECT_EQ(ErrorOf(R"({"name": "N", "landmark": "nose_tpi"})"),
            "m.json: markers[0] (marker 'N').landmark: unknown landmark 'nose_tpi'; did you mean "
            "'nose_tip'?");
  EXPECT_EQ(ErrorOf(R"({"name": "A", "vertex": 0}, {"name": "B", "vertex": 5})"),
            "m.json: markers[1] (marker 'B').vertex: expected a whole number in [0, 4], got 5");
  EXPECT_EQ(ErrorOf(R"({"name": "A", "vertex": 1.0})"),
            "m.json: markers[0] (marker 'A').vertex: expected a whole number in [0, 4], got 1.0");
  EXPECT_EQ(ErrorOf(R"({"name": "A", "face": 2, "weights": [1]})"),
            "m.json: markers[0] (marker 'A').face: expected a whole number in [0, 1], got 2");
  EXPECT_EQ(ErrorOf(R"({"name": "A", "face": 1, "weights": [0.5, 0.5]})"),
            "m.json: markers[0] (marker 'A').weights: expected an array of 3 weights (face 1 has "
            "3 corners), got [0.5,0.5]");
  EXPECT_EQ(ErrorOf(R"({"name": "A", "face": 1})"),
            "m.json: markers[0] (marker 'A').weights: missing (expected one weight per corner of "
            "the face)");
  EXPECT_EQ(ErrorOf(R"({"name": "A", "face": 1, "weights": [0.5, 0.6, -0.1]})"),
            "m.json: markers[0] (marker 'A').weights[2]: expected weights in [0, 1], got -0.1");
  EXPECT_EQ(ErrorOf(R"({"name": "A", "face": 1, "weights": [0.5, 0.5, 0.1]})"),
            "m.json: markers[0] (marker 'A').weights: the weights sum to 1.1, expected 1 (within "
            "0.001)");
  EXPECT_EQ(ErrorOf(R"({"name": "A", "vertex": 1, "weights": [1]})"),
            "m.json: markers[0] (marker 'A').weights: only a \"face\" marker has weights");
  EXPECT_EQ(ErrorOf(R"({"name": "A", "point": [0, 0, 0]})"),
            "m.json: markers[0] (marker 'A').point: a \"point\" marker must be \"rigid\": true (it "
            "moves with the skull only)");
  EXPECT_EQ(ErrorOf(R"({"name": "A", "point": [0, 0], "rigid": true})"),
            "m.json: markers[0] (marker 'A').point: expected [x, y, z], got [0,0]");
  EXPECT_EQ(ErrorOf(R"({"name": "A", "point": [0, 0, 1e7], "rigid": true})"),
            "m.json: markers[0] (marker 'A').point: expected coordinates within +-1e+06, got "
            "[0,0,10000000.0]");
  EXPECT_EQ(ErrorOf(R"({"name": "A", "vertex": 1, "landmark": "chin"})"),
            "m.json: markers[0] (marker 'A'): has more than one of \"landmark\", \"vertex\", "
            "\"face\" and \"point\" (expected exactly one)");
  EXPECT_EQ(ErrorOf(R"({"name": "A", "rigid": true})"),
            "m.json: markers[0] (marker 'A'): expected one of \"landmark\", \"vertex\", \"face\" "
            "(with \"weights\") or \"point\"");
  EXPECT_EQ(ErrorOf(R"({"name": "A", "vertex": 0}, {"name": "A", "vertex": 1})"),
            "m.json: markers[1].name: 'A' is also markers[0]'s name (names must be unique)");
  EXPECT_EQ(ErrorOf(R"({"name": "", "vertex": 0})"),
            "m.json: markers[0].name: expected a marker name of 1 to 100 characters, got \"\"");
  EXPECT_EQ(ErrorOf(R"({"vertex": 0})"), "m.json: markers[0].name: missing (expected a string)");
  EXPECT_EQ(ErrorOf(R"({"name": "A", "vertex": 0, "height_mm": 25})"),
            "m.json: markers[0] (marker 'A').height_mm: expected millimetres in [0, 20], got 25");
  EXPECT_EQ(ErrorOf(R"({"name": "A", "vertex": 0, "rigid": 1})"),
            "m.json: markers[0] (marker 'A').rigid: expected true or false, got 1");
  EXPECT_EQ(ErrorOf(R"("A")"), "m.json: markers[0]: expected an object with \"name\", got \"A\"");
  EXPECT_EQ(ErrorOf(""), "m.json: markers: no markers (expected at least one)");
  const Mesh mesh = SmallMesh();
  auto document_error = [&](const std::string& text) {
    return test::ErrorOf([&] { MarkerSetFromJson(text, "m.json", mesh); });
  };
  EXPECT_EQ(document_error(R"({"markers": []})"),
            "m.json: expected a facies marker set ({\"facies_markers\": 1, \"markers\": [...]}, "
            "docs/formats.md)");
  EXPECT_EQ(document_error(R"({"facies_markers": 3, "markers": []})"),
            "m.json: facies_markers: written by a newer facies (version 3; this one reads up to "
            "1): upgrade facies");
  EXPECT_EQ(document_error(R"({"facies_markers": 1})"),
            "m.json: markers: missing (expected an array of markers)");
  EXPECT_EQ(document_error(R"({"facies_markers": 1, "markers": )"), "m.json: not valid JSON");
  test::TempDir dir;
  const std::filesystem::path missing = dir / "none.json";
  EXPECT_THAT(test::ErrorOf([&] { ReadMarkerSet(missing, mesh); }), HasSubstr(missing.string()));
}

// Where a marker sits on the rest mesh (before its height).
Vec3f PositionOf(const MarkerPlacement& marker, const Mesh& mesh) {
  if (marker.vertices.empty()) return marker.point;
  Vec3f p = Vec3f::Zero();
  for (size_t i = 0; i < marker.vertices.size(); ++i)
    p += marker.weights[i] * mesh.positions.row(marker.vertices[i]).transpose();
  return p;
}

TEST(MarkerSet, DefaultLayoutFitsTheBuiltinHead) {
  const Mesh& head = test::BuiltinHead();
  EXPECT_EQ(DefaultMarkerSetPath().filename(), "face30.json");
  EXPECT_TRUE(std::filesystem::is_regular_file(DefaultMarkerSetPath()));
  const MarkerSet set = DefaultMarkerSet(head);
  ASSERT_EQ(set.markers.size(), 30u);
  std::set<std::string> names;
  std::set<int32_t> face_vertices;
  for (const int32_t f : head.GetPart("face").faces) {
    for (const int32_t v : head.Face(f)) face_vertices.insert(v);
  }
  const Positions normals = ComputePolygonVertexNormals(head);
  std::vector<Vec3f> rigid;
  for (const MarkerPlacement& marker : set.markers) {
    SCOPED_TRACE(marker.name);
    EXPECT_TRUE(names.insert(marker.name).second);
    for (const char c : marker.name) EXPECT_TRUE(std::isupper(c) || std::isdigit(c));
    const Vec3f p = PositionOf(marker, head);
    if (marker.rigid) rigid.push_back(p);
    if (marker.vertices.empty()) {
      EXPECT_TRUE(marker.rigid);
      continue;
    }
    EXPECT_NEAR(marker.height, 0.15f, 0.051f);  // 1.5 to 2 mm, in centimetres
    // On the facial skin, facing forward: none on the back or the top of the head.
    Vec3f normal = Vec3f::Zero();
    for (size_t i = 0; i < marker.vertices.size(); ++i) {
      EXPECT_TRUE(face_vertices.count(marker.vertices[i])) << marker.vertices[i];
      normal += marker.weights[i] * normals.row(marker.vertices[i]).transpose();
    }
    EXPECT_GT(p.z(), 5.0f);
    EXPECT_GT(normal.normalized().z(), 0.25f);
    EXPECT_LT(std::abs(p.x()), 7.0f);
    // Sides: L on the subject's left (+x) with a mirror R, centre markers on the midline.
    const char side = marker.name[0];
    if (side == 'L' || side == 'R') {
      EXPECT_GT((side == 'L' ? 1 : -1) * p.x(), 0.5f);
      const MarkerPlacement* mirror = set.Find((side == 'L' ? "R" : "L") + marker.name.substr(1));
      ASSERT_NE(mirror, nullptr);
      const Vec3f q = PositionOf(*mirror, head);
      EXPECT_TRUE(Vec3f(-q.x(), q.y(), q.z()).isApprox(p, 1e-3f)) << q.transpose();
    } else {
      EXPECT_NEAR(p.x(), 0.0f, 1e-3f);
    }
  }
  // The head pose is well conditioned: 3 or more rigid markers, and any three of them (one
  // lost) span a triangle of some size.
  ASSERT_GE(rigid.size(), 3u);
  for (size_t a = 0; a < rigid.size(); ++a) {
    for (size_t b = a + 1; b < rigid.size(); ++b) {
      for (size_t c = b + 1; c < rigid.size(); ++c) {
        EXPECT_GT(0.5f * (rigid[b] - rigid[a]).cross(rigid[c] - rigid[a]).norm(), 10.0f)
            << a << " " << b << " " << c;  // cm^2
      }
    }
  }
}

}  // namespace
}  // namespace facies
