#include "facies/core/mesh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "facies/core/check.h"
#include "facies/core/error.h"

namespace facies {
namespace {

template <typename T>
const T* FindByName(const std::vector<T>& items, std::string_view name) {
  for (const T& item : items) {
    if (item.name == name) return &item;
  }
  return nullptr;
}

[[noreturn]] void Fail(std::string_view source, const std::string& what) {
  throw Error(std::string(source) + ": " + what);
}

void CheckSortedIndices(std::string_view source, const std::string& field,
                        const std::vector<int32_t>& indices, int limit) {
  for (size_t i = 0; i < indices.size(); ++i) {
    if (indices[i] < 0 || indices[i] >= limit) {
      Fail(source, field + "[" + std::to_string(i) + "] = " + std::to_string(indices[i]) +
                       " is out of range (expected 0 to " + std::to_string(limit - 1) + ")");
    }
    if (i > 0 && indices[i] <= indices[i - 1]) {
      Fail(source, field + " must be sorted and unique (entry " + std::to_string(i) + ")");
    }
  }
}

bool BitEqual(const Eigen::Ref<const Eigen::MatrixXf>& a,
              const Eigen::Ref<const Eigen::MatrixXf>& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index c = 0; c < a.cols(); ++c) {
    for (Eigen::Index r = 0; r < a.rows(); ++r) {
      float x = a(r, c), y = b(r, c);
      // Bits, not values, are the point: -0 differs from 0, and a NaN equals its own copy.
      if (std::memcmp(&x, &y, sizeof(float)) != 0)  // NOLINT(bugprone-suspicious-memory-comparison)
        return false;
    }
  }
  return true;
}

}  // namespace

std::span<const int32_t> Mesh::Face(int face) const {
  return {corner_vertices.data() + face_offsets[face],
          corner_vertices.data() + face_offsets[face + 1]};
}

int Mesh::AddFace(std::span<const int32_t> vertices) {
  corner_vertices.insert(corner_vertices.end(), vertices.begin(), vertices.end());
  face_offsets.push_back(static_cast<int32_t>(corner_vertices.size()));
  return NumFaces() - 1;
}

int Mesh::AddFace(std::initializer_list<int32_t> vertices) {
  return AddFace(std::span<const int32_t>(vertices.begin(), vertices.size()));
}

UvLayout Mesh::uv_layout() const {
  if (!corner_uvs.empty()) return UvLayout::kPerCorner;
  if (uvs.rows() > 0) return UvLayout::kPerVertex;
  return UvLayout::kNone;
}

Vec2f Mesh::CornerUv(int corner) const {
  switch (uv_layout()) {
    case UvLayout::kPerCorner:
      return uvs.row(corner_uvs[corner]).transpose();
    case UvLayout::kPerVertex:
      return uvs.row(corner_vertices[corner]).transpose();
    case UvLayout::kNone:
      break;
  }
  FACIES_CHECK(false && "CornerUv on a mesh without UVs");
  return Vec2f::Zero();
}

const Part* Mesh::FindPart(std::string_view name) const { return FindByName(parts, name); }

const Part* Mesh::FindPart(PartRole role, Side side) const {
  if (role == PartRole::kNone) return nullptr;
  for (const Part& part : parts) {
    if (part.role == role && (side == Side::kNone || part.side == side)) return &part;
  }
  return nullptr;
}

const Part& Mesh::GetPart(std::string_view name) const {
  const Part* part = FindPart(name);
  if (part == nullptr) throw Error("the mesh has no part named '" + std::string(name) + "'");
  return *part;
}

const Landmark* Mesh::FindLandmark(std::string_view name) const {
  return FindByName(landmarks, name);
}

const Landmark& Mesh::GetLandmark(std::string_view name) const {
  const Landmark* landmark = FindLandmark(name);
  if (landmark == nullptr) {
    throw Error("the mesh has no landmark named '" + std::string(name) + "'");
  }
  return *landmark;
}

const MorphTarget* Mesh::FindMorphTarget(std::string_view name) const {
  return FindByName(morph_targets, name);
}

void Mesh::Validate(std::string_view source) const {
  const int num_vertices = NumVertices();
  for (int v = 0; v < num_vertices; ++v) {
    if (!positions.row(v).allFinite()) {
      Fail(source, "vertex " + std::to_string(v) + " has a non-finite coordinate");
    }
  }
  if (face_offsets.empty() || face_offsets.front() != 0 ||
      face_offsets.back() != static_cast<int32_t>(corner_vertices.size())) {
    Fail(source, "face_offsets must start at 0 and end at the number of corners");
  }
  for (int f = 0; f < NumFaces(); ++f) {
    if (FaceSize(f) < 3) {
      Fail(source, "face " + std::to_string(f) + " has " + std::to_string(FaceSize(f)) +
                       " corners (expected at least 3)");
    }
    for (int32_t v : Face(f)) {
      if (v < 0 || v >= num_vertices) {
        Fail(source, "face " + std::to_string(f) + " names vertex " + std::to_string(v) +
                         ", but the mesh has " + std::to_string(num_vertices) + " vertices");
      }
    }
  }
  if (!corner_uvs.empty()) {
    if (corner_uvs.size() != corner_vertices.size()) {
      Fail(source, "corner_uvs has " + std::to_string(corner_uvs.size()) + " entries for " +
                       std::to_string(corner_vertices.size()) + " corners");
    }
    for (size_t c = 0; c < corner_uvs.size(); ++c) {
      if (corner_uvs[c] < 0 || corner_uvs[c] >= uvs.rows()) {
        Fail(source, "corner " + std::to_string(c) + " names texture coordinate " +
                         std::to_string(corner_uvs[c]) + ", but there are " +
                         std::to_string(uvs.rows()));
      }
    }
  } else if (uvs.rows() != 0 && uvs.rows() != num_vertices) {
    Fail(source, "per-vertex uvs has " + std::to_string(uvs.rows()) + " rows for " +
                     std::to_string(num_vertices) + " vertices");
  }
  if (!uvs.allFinite()) Fail(source, "a texture coordinate is not finite");
  if (!face_materials.empty()) {
    if (static_cast<int>(face_materials.size()) != NumFaces()) {
      Fail(source, "face_materials has " + std::to_string(face_materials.size()) + " entries for " +
                       std::to_string(NumFaces()) + " faces");
    }
    for (size_t f = 0; f < face_materials.size(); ++f) {
      if (face_materials[f] < -1 || face_materials[f] >= static_cast<int>(materials.size())) {
        Fail(source, "face " + std::to_string(f) + " names material " +
                         std::to_string(face_materials[f]) + ", but there are " +
                         std::to_string(materials.size()));
      }
    }
  }
  for (const Part& part : parts) {
    CheckSortedIndices(source, "part '" + part.name + "' vertices", part.vertices, num_vertices);
    CheckSortedIndices(source, "part '" + part.name + "' faces", part.faces, NumFaces());
  }
  for (const Landmark& landmark : landmarks) {
    if (landmark.vertex < 0 || landmark.vertex >= num_vertices) {
      Fail(source, "landmark '" + landmark.name + "' names vertex " +
                       std::to_string(landmark.vertex) + ", but the mesh has " +
                       std::to_string(num_vertices) + " vertices");
    }
  }
  for (const MorphTarget& target : morph_targets) {
    if (target.deltas.rows() != num_vertices) {
      Fail(source, "morph target '" + target.name + "' has " +
                       std::to_string(target.deltas.rows()) + " offsets for " +
                       std::to_string(num_vertices) + " vertices");
    }
    if (!target.deltas.allFinite()) {
      Fail(source, "morph target '" + target.name + "' has a non-finite offset");
    }
  }
}

std::string DescribeDifference(const Mesh& a, const Mesh& b) {
  std::ostringstream out;
  if (a.NumVertices() != b.NumVertices()) {
    out << "vertex count " << a.NumVertices() << " vs " << b.NumVertices();
  } else if (!BitEqual(a.positions, b.positions)) {
    for (int v = 0; v < a.NumVertices(); ++v) {
      if (!BitEqual(a.positions.row(v), b.positions.row(v))) {
        out << "vertex " << v << " is (" << a.positions.row(v) << ") vs (" << b.positions.row(v)
            << ")";
        break;
      }
    }
  } else if (a.face_offsets != b.face_offsets || a.corner_vertices != b.corner_vertices) {
    out << "faces differ (" << a.NumFaces() << " vs " << b.NumFaces() << " faces)";
  } else if (a.uv_layout() == UvLayout::kNone) {
    if (b.uv_layout() != UvLayout::kNone) out << "only the second mesh has UVs";
  } else if (b.uv_layout() == UvLayout::kNone) {
    out << "only the first mesh has UVs";
  } else {
    for (int c = 0; c < a.NumCorners(); ++c) {
      if (!BitEqual(a.CornerUv(c), b.CornerUv(c))) {
        out << "UV of corner " << c << " is (" << a.CornerUv(c).transpose() << ") vs ("
            << b.CornerUv(c).transpose() << ")";
        break;
      }
    }
  }
  if (out.tellp() > 0) return out.str();
  if (a.materials != b.materials) return "materials differ";
  if (a.face_materials != b.face_materials) return "face materials differ";
  if (a.parts != b.parts) return "parts differ";
  if (a.landmarks != b.landmarks) return "landmarks differ";
  if (a.meters_per_unit != b.meters_per_unit) return "units differ";
  if (a.morph_targets.size() != b.morph_targets.size()) return "morph target counts differ";
  for (size_t t = 0; t < a.morph_targets.size(); ++t) {
    if (a.morph_targets[t].name != b.morph_targets[t].name ||
        !BitEqual(a.morph_targets[t].deltas, b.morph_targets[t].deltas)) {
      return "morph target " + std::to_string(t) + " differs";
    }
  }
  return {};
}

}  // namespace facies
