#include "facies/model/ict_head.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "facies/core/io/gltf.h"
#include "facies/core/io/obj.h"
#include "facies/core/io/ply.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

const std::filesystem::path kData = FACIES_TEST_DATA_DIR;

// Loaded once: every test reads the same head.
const Mesh& Head() {
  static const Mesh head = LoadBuiltinHead(kData);
  return head;
}

TEST(IctHeadTest, HasTheKitsCountsAndUnits) {
  const Mesh& head = Head();
  EXPECT_EQ(head.NumVertices(), 26719);
  EXPECT_EQ(head.NumFaces(), 26384);
  EXPECT_EQ(head.uv_layout(), UvLayout::kPerCorner);
  EXPECT_EQ(head.materials.size(), 12u);
  EXPECT_EQ(head.meters_per_unit, 0.01);
  int quads = 0;
  for (int f = 0; f < head.NumFaces(); ++f) quads += head.FaceSize(f) == 4;
  EXPECT_EQ(quads, 25836);
}

TEST(IctHeadTest, StoredHeadEqualsTheKit) {
  // data/head.glb is baked from the kit's OBJ (tools/bake_builtin_head); it must not drift.
  const Mesh kit = BuildHeadFromKit(kData / "ict-facekit");
  EXPECT_EQ(DescribeDifference(kit, Head()), "");
}

TEST(IctHeadTest, PartsFollowTheKitsTable) {
  const Mesh& head = Head();
  ASSERT_EQ(head.parts.size(), kIctParts.size() + 1);  // + the rigid skull vertices
  EXPECT_EQ(head.GetPart(ict_part::kRigid).vertices.size(), 1487u);
  for (const IctPartRange& range : kIctParts) {
    const Part& part = head.GetPart(range.name);
    EXPECT_EQ(part.vertices.front(), range.first_vertex) << range.name;
    EXPECT_EQ(part.vertices.back(), range.last_vertex) << range.name;
    if (range.first_face >= 0) {
      EXPECT_EQ(static_cast<int>(part.faces.size()), range.last_face - range.first_face + 1);
    }
  }
  // Nested parts split their parent exactly.
  auto faces = [&](std::string_view name) {
    const auto& f = head.GetPart(name).faces;
    return std::set<int32_t>(f.begin(), f.end());
  };
  std::set<int32_t> teeth = faces(ict_part::kUpperTeeth);
  for (int32_t f : faces(ict_part::kLowerTeeth)) EXPECT_TRUE(teeth.insert(f).second);
  EXPECT_EQ(teeth, faces(ict_part::kTeeth));
  std::set<int32_t> eye = faces(ict_part::kScleraLeft);
  for (int32_t f : faces(ict_part::kIrisLeft)) EXPECT_TRUE(eye.insert(f).second);
  EXPECT_EQ(eye, faces(ict_part::kEyeballLeft));
  // The top-level parts cover every face once.
  int covered = 0;
  for (const IctPartRange& range : kIctParts) {
    if (range.first_face >= 0) covered += range.last_face - range.first_face + 1;
  }
  EXPECT_EQ(covered, head.NumFaces());
}

TEST(IctHeadTest, EveryPartAndMaterialHasItsRole) {
  const Mesh& head = Head();
  for (const Part& part : head.parts) EXPECT_NE(part.role, PartRole::kNone) << part.name;
  for (const Material& m : head.materials) EXPECT_NE(m.look, Look::kNone) << m.name;
  EXPECT_EQ(head.FindPart(PartRole::kEyeball, Side::kLeft), &head.GetPart(ict_part::kEyeballLeft));
  EXPECT_EQ(head.FindPart(PartRole::kSclera, Side::kRight), &head.GetPart(ict_part::kScleraRight));
  EXPECT_EQ(head.FindPart(PartRole::kFace), &head.GetPart(ict_part::kFace));
  EXPECT_EQ(head.FindPart(PartRole::kTeeth), &head.GetPart(ict_part::kTeeth));
  EXPECT_EQ(head.FindPart(PartRole::kSkull), &head.GetPart(ict_part::kRigid));
  EXPECT_EQ(head.GetPart(ict_part::kEyelashesRight).side, Side::kRight);
  for (const IctPartRole& entry : kIctPartRoles) EXPECT_NE(head.FindPart(entry.part), nullptr);
}

TEST(IctHeadTest, RolesAreInferredFromTheKitsNamesOnly) {
  Mesh mesh;
  mesh.parts = {{"iris_left", {}, {}},
                {"face", {}, {}, PartRole::kHeadAndNeck},  // declared: kept
                {"my_eye", {}, {}}};
  for (const char* name : {"M_Teeth", "M_Face", "Skin"}) mesh.materials.emplace_back().name = name;
  mesh.materials[1].look = Look::kCut;
  AssignIctRoles(&mesh);
  EXPECT_EQ(mesh.parts[0].role, PartRole::kIris);
  EXPECT_EQ(mesh.parts[0].side, Side::kLeft);
  EXPECT_EQ(mesh.parts[1].role, PartRole::kHeadAndNeck);
  EXPECT_EQ(mesh.parts[2].role, PartRole::kNone);
  EXPECT_EQ(mesh.materials[0].look, Look::kTeeth);
  EXPECT_EQ(mesh.materials[1].look, Look::kCut);
  EXPECT_EQ(mesh.materials[2].look, Look::kNone);
  // The stored head keeps no roles: they all come from its names.
  Mesh read = ReadGltf(kData / "head.glb").mesh;
  EXPECT_EQ(read.FindPart(PartRole::kFace), nullptr);
  AssignIctRoles(&read);
  EXPECT_EQ(DescribeDifference(read, Head()), "");
}

TEST(IctHeadTest, LandmarksAreNamedAndWhereTheKitSays) {
  const Mesh& head = Head();
  ASSERT_EQ(head.landmarks.size(), 68u);
  std::set<std::string> names;
  for (const Landmark& landmark : head.landmarks) names.insert(landmark.name);
  EXPECT_EQ(names.size(), 68u);
  auto at = [&](IctLandmark landmark) {
    return Vec3f(head.positions.row(head.GetLandmark(IctLandmarkName(landmark)).vertex));
  };
  EXPECT_EQ(IctLandmarkName(kLeftEyeOuterCorner), "left_eye_outer_corner");
  EXPECT_NEAR(at(kLeftEyeOuterCorner).x(), 4.46f, 0.01f);  // +x is the subject's left
  EXPECT_NEAR(at(kRightEyeOuterCorner).x(), -4.46f, 0.01f);
  EXPECT_NEAR(at(kNoseTip).z(), 13.07f, 0.01f);  // the face looks toward +z
  // The lips are closed at rest: the inner lip centres are 0.076 cm apart vertically.
  EXPECT_NEAR(at(kUpperLipInnerCenter).y() - at(kLowerLipInnerCenter).y(), 0.076f, 0.001f);
  EXPECT_GT(at(kUpperLipOuterCenter).y(), at(kLowerLipOuterCenter).y());
  EXPECT_LT(at(kChin).y(), at(kLowerLipOuterCenter).y());
  // Landmarks lie on the face skin.
  for (const Landmark& landmark : head.landmarks) EXPECT_LE(landmark.vertex, 9408) << landmark.name;
}

TEST(IctHeadTest, ObjToGlbToPlyToObjKeepsEveryVertexBitExact) {
  test::TempDir dir;
  const Mesh kit = BuildHeadFromKit(kData / "ict-facekit");
  WriteGltf(kit, dir / "a.glb");
  const Mesh from_glb = ReadGltf(dir / "a.glb").mesh;
  WritePly(from_glb, dir / "b.ply");
  const Mesh from_ply = ReadPly(dir / "b.ply");
  WriteObj(from_ply, dir / "c.obj");
  const Mesh from_obj = ReadObj(dir / "c.obj");
  EXPECT_EQ(DescribeDifference(kit, from_glb), "");
  EXPECT_EQ(DescribeDifference(kit, from_ply), "");
  EXPECT_EQ(DescribeDifference(kit, from_obj), "");
  // And against the kit's own file, read plainly.
  const Mesh original = ReadObj(kData / "ict-facekit" / "generic_neutral_mesh.obj");
  EXPECT_EQ(std::memcmp(original.positions.data(), from_obj.positions.data(),
                        sizeof(float) * original.positions.size()),
            0);
}

TEST(IctHeadTest, MissingDataGivesAClearError) {
  test::TempDir dir;
  EXPECT_EQ(test::ErrorOf([&] { LoadBuiltinHead(dir.path()); }),
            (dir / "head.glb").string() + ": no such file");
}

}  // namespace
}  // namespace facies
