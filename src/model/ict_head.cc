#include "facies/model/ict_head.h"

#include <nlohmann/json.hpp>

#include "facies/core/check.h"
#include "facies/core/data_dir.h"
#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/io/gltf.h"
#include "facies/core/io/obj.h"

namespace facies {
namespace {

constexpr std::array<std::string_view, kIctLandmarkCount> kLandmarkNames = {
    "jaw_right_0",
    "jaw_right_1",
    "jaw_right_2",
    "jaw_right_3",
    "jaw_right_4",
    "jaw_right_5",
    "jaw_right_6",
    "jaw_right_7",
    "chin",
    "jaw_left_7",
    "jaw_left_6",
    "jaw_left_5",
    "jaw_left_4",
    "jaw_left_3",
    "jaw_left_2",
    "jaw_left_1",
    "jaw_left_0",
    "right_brow_outer",
    "right_brow_1",
    "right_brow_center",
    "right_brow_3",
    "right_brow_inner",
    "left_brow_inner",
    "left_brow_3",
    "left_brow_center",
    "left_brow_1",
    "left_brow_outer",
    "nose_bridge_top",
    "nose_bridge_1",
    "nose_bridge_2",
    "nose_tip",
    "nose_right_ala",
    "nose_right_base",
    "nose_base",
    "nose_left_base",
    "nose_left_ala",
    "right_eye_outer_corner",
    "right_eye_upper_outer",
    "right_eye_upper_inner",
    "right_eye_inner_corner",
    "right_eye_lower_inner",
    "right_eye_lower_outer",
    "left_eye_inner_corner",
    "left_eye_upper_inner",
    "left_eye_upper_outer",
    "left_eye_outer_corner",
    "left_eye_lower_outer",
    "left_eye_lower_inner",
    "right_mouth_corner",
    "upper_lip_right_outer",
    "upper_lip_right_peak",
    "upper_lip_outer_center",
    "upper_lip_left_peak",
    "upper_lip_left_outer",
    "left_mouth_corner",
    "lower_lip_left_outer",
    "lower_lip_left",
    "lower_lip_outer_center",
    "lower_lip_right",
    "lower_lip_right_outer",
    "right_mouth_inner_corner",
    "upper_lip_inner_right",
    "upper_lip_inner_center",
    "upper_lip_inner_left",
    "left_mouth_inner_corner",
    "lower_lip_inner_left",
    "lower_lip_inner_center",
    "lower_lip_inner_right",
};

// idx_to_landmark_verts of the kit's vertex_indices.json.
constexpr std::array<int, kIctLandmarkCount> kLandmarkVertices = {
    1225, 1888, 1052, 367,  1719, 1722, 2199, 1447, 966,  3661, 4390, 3927, 3924, 2608,
    3272, 4088, 3443, 268,  493,  1914, 2044, 1401, 3615, 4240, 4114, 2734, 2509, 978,
    4527, 4942, 4857, 1140, 2075, 1147, 4269, 3360, 1507, 1542, 1537, 1528, 1518, 1511,
    3742, 3751, 3756, 3721, 3725, 3732, 5708, 5695, 2081, 0,    4275, 6200, 6213, 6346,
    6461, 5518, 5957, 5841, 5702, 5711, 5533, 6216, 6207, 6470, 5517, 5966,
};

void CheckCounts(const Mesh& mesh, const std::string& source) {
  if (mesh.NumVertices() != kIctHeadVertexCount || mesh.NumFaces() != kIctHeadFaceCount) {
    throw Error(source + ": expected the ICT-FaceKit head (" + std::to_string(kIctHeadVertexCount) +
                " vertices, " + std::to_string(kIctHeadFaceCount) + " faces), found " +
                std::to_string(mesh.NumVertices()) + " vertices and " +
                std::to_string(mesh.NumFaces()) + " faces");
  }
}

}  // namespace

std::string_view IctLandmarkName(IctLandmark landmark) {
  FACIES_CHECK(landmark >= 0 && landmark < kIctLandmarkCount);
  return kLandmarkNames[landmark];
}

int IctLandmarkVertex(IctLandmark landmark) {
  FACIES_CHECK(landmark >= 0 && landmark < kIctLandmarkCount);
  return kLandmarkVertices[landmark];
}

Mesh BuildHeadFromKit(const std::filesystem::path& kit_dir) {
  const std::filesystem::path obj = kit_dir / "generic_neutral_mesh.obj";
  Mesh mesh = ReadObj(obj);
  CheckCounts(mesh, obj.string());
  mesh.parts.clear();
  for (const IctPartRange& range : kIctParts) {
    Part part;
    part.name = range.name;
    for (int v = range.first_vertex; v <= range.last_vertex; ++v) part.vertices.push_back(v);
    for (int f = range.first_face; f >= 0 && f <= range.last_face; ++f) part.faces.push_back(f);
    for (int f = 0; range.first_face < 0 && f < mesh.NumFaces(); ++f) {
      bool inside = true;
      for (int32_t v : mesh.Face(f))
        inside = inside && v >= range.first_vertex && v <= range.last_vertex;
      if (inside) part.faces.push_back(f);
    }
    mesh.parts.push_back(std::move(part));
  }
  {
    const std::filesystem::path indices_path = kit_dir / "vertex_indices.json";
    const nlohmann::json indices =
        nlohmann::json::parse(ReadFileToString(indices_path), nullptr, /*allow_exceptions=*/false);
    if (indices.is_discarded() || !indices.contains("idx_to_rigid_verts") ||
        !indices["idx_to_rigid_verts"].is_array()) {
      throw Error(indices_path.string() + ": expected an object with idx_to_rigid_verts");
    }
    Part rigid;
    rigid.name = ict_part::kRigid;
    std::vector<uint8_t> is_rigid(mesh.NumVertices(), 0);
    for (const auto& v : indices["idx_to_rigid_verts"]) {
      if (!v.is_number_integer() || v.get<int>() < 0 || v.get<int>() >= mesh.NumVertices()) {
        throw Error(indices_path.string() + ": idx_to_rigid_verts: expected vertex indices");
      }
      is_rigid[v.get<int>()] = 1;
    }
    for (int v = 0; v < mesh.NumVertices(); ++v) {
      if (is_rigid[v]) rigid.vertices.push_back(v);
    }
    for (int f = 0; f < mesh.NumFaces(); ++f) {
      bool inside = true;
      for (int32_t v : mesh.Face(f)) inside = inside && is_rigid[v];
      if (inside) rigid.faces.push_back(f);
    }
    mesh.parts.push_back(std::move(rigid));
  }
  mesh.landmarks.clear();
  for (int i = 0; i < kIctLandmarkCount; ++i) {
    const auto landmark = static_cast<IctLandmark>(i);
    mesh.landmarks.push_back({std::string(IctLandmarkName(landmark)), IctLandmarkVertex(landmark)});
  }
  // The kit's MTL gives no opacity, but four of its layers are meant to be seen through: the
  // occlusion meshes darken the eye's corners softly, the blend meshes and the tear film are
  // clear. Opaque, they hide the eyes in every glTF viewer.
  for (Material& material : mesh.materials) {
    if (material.name == "M_EyeOcclusion")
      material.diffuse = Vec3f::Zero(), material.opacity = 0.35f;
    if (material.name == "M_EyeBlend") material.opacity = 0.0f;
    if (material.name == "M_LacrimalFluid") material.opacity = 0.1f;
    // Lash cards without their alpha texture read as a black band; half see-through is closer.
    if (material.name == "M_EyeLashes") material.opacity = 0.5f;
  }
  AssignIctRoles(&mesh);
  mesh.meters_per_unit = 0.01;
  mesh.Validate(obj.string());
  return mesh;
}

void AssignIctRoles(Mesh* mesh) {
  for (Part& part : mesh->parts) {
    for (const IctPartRole& entry : kIctPartRoles) {
      if (part.role == PartRole::kNone && part.name == entry.part) {
        part.role = entry.role;
        if (part.side == Side::kNone) part.side = entry.side;
      }
    }
  }
  for (Material& material : mesh->materials) {
    for (const IctMaterialLook& entry : kIctMaterialLooks) {
      if (material.look == Look::kNone && material.name == entry.material)
        material.look = entry.look;
    }
  }
}

Mesh LoadBuiltinHead() { return LoadBuiltinHead(DataDir()); }

Mesh LoadBuiltinHead(const std::filesystem::path& data_dir) {
  const std::filesystem::path path = data_dir / "head.glb";
  Mesh mesh = ReadGltf(path).mesh;
  CheckCounts(mesh, path.string());
  // The stored head keeps the kit's names only; its roles follow from them.
  AssignIctRoles(&mesh);
  return mesh;
}

}  // namespace facies
