#include "facies/core/io/obj.h"

#include <tiny_obj_loader.h>

#include <charconv>
#include <map>
#include <sstream>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/limits.h"
#include "io/metadata.h"
#include "io/text_lines.h"

namespace facies {
namespace fs = std::filesystem;
namespace {

constexpr std::string_view kRecordPrefix = "# facies ";

// What tinyobjloader does not check: its number parser turns "nan", "inf" or any other word
// in a `v` or `vt` line into 0 without a word, so those lines are checked here. Also picks up
// facies' own record.
// Each index of an 'f' line as written: an integer (negative: relative) whose magnitude fits
// tinyobjloader's int, so that it can neither wrap nor be misreported.
void CheckFaceIndices(std::string_view line, std::string_view source, int number) {
  size_t i = 1;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    size_t end = i;
    while (end < line.size() && line[end] != ' ' && line[end] != '\t') ++end;
    const std::string_view corner = line.substr(i, end - i);
    for (size_t start = 0; start <= corner.size() && !corner.empty();) {
      size_t slash = corner.find('/', start);
      if (slash == std::string_view::npos) slash = corner.size();
      const std::string_view index = corner.substr(start, slash - start);
      if (!index.empty()) {
        int64_t value = 0;
        const auto result = std::from_chars(index.data(), index.data() + index.size(), value);
        const bool whole = result.ec == std::errc() && result.ptr == index.data() + index.size();
        if (!whole || value == 0 || value > INT32_MAX || value < -INT32_MAX) {
          throw Error(std::string(source) + ":" + std::to_string(number) + ": face index '" +
                      Excerpt(index, 24) + "' " +
                      (whole || result.ec == std::errc::result_out_of_range ? "is out of range"
                                                                            : "is not an integer") +
                      " (expected 1.." + std::to_string(INT32_MAX) +
                      ", or negative to count back)");
        }
      }
      start = slash + 1;
    }
    i = end;
  }
}

std::string ScanText(std::string_view text, std::string_view source) {
  std::string record;
  int64_t vertices = 0;
  internal::ForEachLine(text, [&](std::string_view line, int number) {
    if (line.starts_with(kRecordPrefix)) {
      record = line.substr(kRecordPrefix.size());
      return true;
    }
    line = internal::TrimLeft(line);
    if (line.starts_with("f ") || line.starts_with("f\t")) {
      CheckFaceIndices(line, source, number);
      return true;
    }
    if (!(line.starts_with("v ") || line.starts_with("vt ") || line.starts_with("v\t") ||
          line.starts_with("vt\t"))) {
      return true;
    }
    if (line[1] != 't' && ++vertices > limits::kMaxMeshVertices) {
      throw Error(std::string(source) + ":" + std::to_string(number) + ": more than " +
                  std::to_string(limits::kMaxMeshVertices) + " vertices, the most facies reads");
    }
    for (char c : line.substr(line[1] == 't' ? 2 : 1)) {
      const bool numeric = (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' ||
                           c == 'E' || c == ' ' || c == '\t';
      if (!numeric) {
        throw Error(std::string(source) + ":" + std::to_string(number) + ": expected numbers in '" +
                    std::string(line.substr(0, line[1] == 't' ? 2 : 1)) + "', got '" +
                    Excerpt(line) + "'");
      }
    }
    return true;
  });
  return record;
}

// The line of the face'th `f` statement (0-based), for error messages.
int LineOfFace(std::string_view text, size_t face) {
  int found = 0;
  size_t seen = 0;
  internal::ForEachLine(text, [&](std::string_view line, int number) {
    line = internal::TrimLeft(line);
    if (line.starts_with("f ") || line.starts_with("f\t")) {
      if (seen++ == face) {
        found = number;
        return false;
      }
    }
    return true;
  });
  return found;
}

void AddIndex(std::vector<int32_t>* indices, int32_t index) {
  if (indices->empty() || indices->back() != index) indices->push_back(index);
}

}  // namespace

Mesh ReadObjFromString(std::string_view text, std::string_view source, const fs::path& mtl_dir) {
  if (text.empty()) throw Error(std::string(source) + ": the file is empty");
  const std::string record = ScanText(text, source);

  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  std::istringstream stream{std::string(text)};
  const std::string mtl_base = mtl_dir.empty() ? std::string() : mtl_dir.string() + "/";
  tinyobj::MaterialFileReader material_reader(mtl_base);
  const bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &stream,
                                   mtl_dir.empty() ? nullptr : &material_reader,
                                   /*triangulate=*/false, /*default_vcols_fallback=*/false);
  if (!ok) {
    std::string reason = err.empty() ? "not a valid OBJ file" : err;
    while (!reason.empty() && (reason.back() == '\n' || reason.back() == '.')) reason.pop_back();
    throw Error(std::string(source) + ": " + reason);
  }

  Mesh mesh;
  const size_t num_vertices = attrib.vertices.size() / 3;
  if (num_vertices == 0) throw Error(std::string(source) + ": no vertices (expected 'v' lines)");
  mesh.positions = Eigen::Map<const Positions>(attrib.vertices.data(), num_vertices, 3);
  const size_t num_uvs = attrib.texcoords.size() / 2;
  if (num_uvs > 0) mesh.uvs = Eigen::Map<const Uvs>(attrib.texcoords.data(), num_uvs, 2);

  std::map<std::string, Part> groups;
  std::vector<std::string> group_order;
  bool any_uv = false, missing_uv = false;
  for (const tinyobj::shape_t& shape : shapes) {
    const tinyobj::mesh_t& m = shape.mesh;
    Part* group = nullptr;
    if (!shape.name.empty() && !m.num_face_vertices.empty()) {
      if (!groups.count(shape.name)) group_order.push_back(shape.name);
      group = &groups[shape.name];
      group->name = shape.name;
    }
    size_t corner = 0;
    for (size_t f = 0; f < m.num_face_vertices.size(); ++f) {
      const int face = mesh.NumFaces();
      const int size = m.num_face_vertices[f];
      for (int k = 0; k < size; ++k, ++corner) {
        const tinyobj::index_t& index = m.indices[corner];
        if (index.vertex_index < 0 || static_cast<size_t>(index.vertex_index) >= num_vertices) {
          throw Error(std::string(source) + ":" + std::to_string(LineOfFace(text, face)) +
                      ": face names vertex " + std::to_string(index.vertex_index + 1) +
                      ", but the file has " + std::to_string(num_vertices) + " vertices");
        }
        if (index.texcoord_index >= 0 && static_cast<size_t>(index.texcoord_index) >= num_uvs) {
          throw Error(std::string(source) + ":" + std::to_string(LineOfFace(text, face)) +
                      ": face names texture coordinate " +
                      std::to_string(index.texcoord_index + 1) + ", but the file has " +
                      std::to_string(num_uvs));
        }
        mesh.corner_vertices.push_back(index.vertex_index);
        mesh.corner_uvs.push_back(index.texcoord_index);
        (index.texcoord_index >= 0 ? any_uv : missing_uv) = true;
      }
      mesh.face_offsets.push_back(static_cast<int32_t>(mesh.corner_vertices.size()));
      mesh.face_materials.push_back(m.material_ids[f]);
      if (size < 3) {
        throw Error(std::string(source) + ":" + std::to_string(LineOfFace(text, face)) +
                    ": a face needs at least 3 vertices, this one has " + std::to_string(size));
      }
      if (group != nullptr) AddIndex(&group->faces, face);
    }
  }
  if (!any_uv) {
    mesh.corner_uvs.clear();
    mesh.uvs.resize(0, 2);
  } else if (missing_uv) {
    // Corners without a `vt` share one (0, 0) texture coordinate, so that the layout stays
    // per-corner.
    mesh.uvs.conservativeResize(mesh.uvs.rows() + 1, 2);
    mesh.uvs.row(mesh.uvs.rows() - 1).setZero();
    for (int32_t& uv : mesh.corner_uvs) {
      if (uv < 0) uv = static_cast<int32_t>(mesh.uvs.rows() - 1);
    }
  }
  for (const tinyobj::material_t& m : materials) {
    mesh.materials.push_back({m.name, Vec3f(m.diffuse[0], m.diffuse[1], m.diffuse[2]),
                              Vec3f(m.specular[0], m.specular[1], m.specular[2]), m.shininess,
                              m.dissolve, m.diffuse_texname});
  }
  bool any_material = false;
  for (int32_t& id : mesh.face_materials) {
    if (id >= static_cast<int>(mesh.materials.size())) id = -1;  // usemtl of a missing library
    any_material = any_material || id >= 0;
  }
  if (!any_material) mesh.face_materials.clear();

  if (!record.empty()) {
    internal::ApplyMetadata(internal::ParseMetadata(record, source), source, &mesh);
  } else {
    for (const std::string& name : group_order) {
      Part& part = groups[name];
      for (int32_t f : part.faces) {
        for (int32_t v : mesh.Face(f)) part.vertices.push_back(v);
      }
      std::sort(part.vertices.begin(), part.vertices.end());
      part.vertices.erase(std::unique(part.vertices.begin(), part.vertices.end()),
                          part.vertices.end());
      mesh.parts.push_back(std::move(part));
    }
  }
  mesh.Validate(source);
  return mesh;
}

Mesh ReadObj(const fs::path& path) {
  const std::string text = ReadFileToString(path);
  return ReadObjFromString(text, path.string(),
                           path.has_parent_path() ? path.parent_path() : fs::path("."));
}

namespace {

// Shortest decimal that reads back as the same float (std::to_chars).
void AppendFloat(std::string* out, float value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr);
}

void AppendInt(std::string* out, int value) {
  char buffer[16];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr);
}

std::string MtlText(const Mesh& mesh) {
  std::string out = "# written by facies\n";
  for (const Material& m : mesh.materials) {
    out += "newmtl " + m.name + "\nKd";
    for (int i = 0; i < 3; ++i) (out += ' '), AppendFloat(&out, m.diffuse[i]);
    out += "\nKs";
    for (int i = 0; i < 3; ++i) (out += ' '), AppendFloat(&out, m.specular[i]);
    out += "\nNs ";
    AppendFloat(&out, m.shininess);
    out += "\nd ";
    AppendFloat(&out, m.opacity);
    out += "\nillum 2\n";
    if (!m.diffuse_map.empty()) out += "map_Kd " + m.diffuse_map + "\n";
  }
  return out;
}

// The first part holding each face, which names its OBJ group (-1: none).
std::vector<int> GroupOfFace(const Mesh& mesh) {
  std::vector<int> group(mesh.NumFaces(), -1);
  for (int p = static_cast<int>(mesh.parts.size()) - 1; p >= 0; --p) {
    for (int32_t f : mesh.parts[p].faces) group[f] = p;
  }
  return group;
}

}  // namespace

std::vector<std::string> WriteObj(const Mesh& mesh, const fs::path& path) {
  mesh.Validate(path.string());
  std::vector<std::string> notes;
  if (!mesh.morph_targets.empty()) {
    notes.push_back("OBJ has no morph targets: " + std::to_string(mesh.morph_targets.size()) +
                    " were not written (use .glb to keep them)");
  }
  std::string out;
  out.reserve(static_cast<size_t>(mesh.NumVertices()) * 40 + mesh.corner_vertices.size() * 14);
  out += "# written by facies\n";
  out += std::string(kRecordPrefix) + internal::MetadataToJson(mesh, false).dump() + "\n";
  const fs::path mtl_path = fs::path(path).replace_extension(".mtl");
  if (!mesh.materials.empty()) out += "mtllib " + mtl_path.filename().string() + "\n";
  for (int v = 0; v < mesh.NumVertices(); ++v) {
    out += 'v';
    for (int i = 0; i < 3; ++i) (out += ' '), AppendFloat(&out, mesh.positions(v, i));
    out += '\n';
  }
  for (Eigen::Index t = 0; t < mesh.uvs.rows(); ++t) {
    out += "vt ";
    AppendFloat(&out, mesh.uvs(t, 0));
    out += ' ';
    AppendFloat(&out, mesh.uvs(t, 1));
    out += '\n';
  }
  const UvLayout layout = mesh.uv_layout();
  const std::vector<int> group_of_face = GroupOfFace(mesh);
  int group = -2, material = -2;
  for (int f = 0; f < mesh.NumFaces(); ++f) {
    if (group_of_face[f] != group) {
      group = group_of_face[f];
      out += "g " + (group >= 0 ? mesh.parts[group].name : std::string("default")) + "\n";
    }
    const int face_material = mesh.face_materials.empty() ? -1 : mesh.face_materials[f];
    if (face_material != material && face_material >= 0) {
      out += "usemtl " + mesh.materials[face_material].name + "\n";
    }
    material = face_material;
    out += 'f';
    for (int c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) {
      out += ' ';
      AppendInt(&out, mesh.corner_vertices[c] + 1);
      if (layout != UvLayout::kNone) {
        out += '/';
        AppendInt(
            &out,
            (layout == UvLayout::kPerCorner ? mesh.corner_uvs[c] : mesh.corner_vertices[c]) + 1);
      }
    }
    out += '\n';
  }
  if (!mesh.materials.empty()) WriteFileAtomically(mtl_path, MtlText(mesh));
  WriteFileAtomically(path, out);
  return notes;
}

}  // namespace facies
