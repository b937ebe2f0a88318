// facies::Mesh, the one mesh type of facies: polygons as authored, UVs per vertex or per
// corner, materials, named parts and landmarks, and morph targets.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "facies/core/roles.h"
#include "facies/core/types.h"

namespace facies {

// A surface material, in the terms of an OBJ/MTL file (Phong), which the GLB writer also
// translates to glTF's metallic-roughness model.
struct Material {
  std::string name;
  Vec3f diffuse = Vec3f(0.8f, 0.8f, 0.8f);  // Kd, linear RGB in [0, 1]
  Vec3f specular = Vec3f::Zero();           // Ks
  float shininess = 0.0f;                   // Ns, Phong exponent
  float opacity = 1.0f;                     // d: 1 opaque, 0 invisible
  // A colour texture over the UVs (OBJ map_Kd, glTF baseColorTexture): an image file,
  // relative to the mesh file's folder; empty for none.
  std::string diffuse_map;
  // How it looks untextured (the renderer's palette, render/appearance.h); kNone: as above.
  Look look = Look::kNone;

  bool operator==(const Material&) const = default;
};

// A named region: sorted, unique vertex and face indices. Parts may overlap (the teeth
// contain the upper teeth). Generic code finds parts by role and side, never by name.
struct Part {
  std::string name;
  std::vector<int32_t> vertices;
  std::vector<int32_t> faces;
  PartRole role = PartRole::kNone;  // what it is (core/roles.h)
  Side side = Side::kNone;          // which one, for paired parts (eyes, lashes)

  bool operator==(const Part&) const = default;
};

// A named point on the surface, pinned to one vertex.
struct Landmark {
  std::string name;
  int32_t vertex = 0;

  bool operator==(const Landmark&) const = default;
};

// A blendshape: per-vertex offsets from the base positions, #V by 3.
struct MorphTarget {
  std::string name;
  Positions deltas;
};

enum class UvLayout {
  kNone,       // no texture coordinates
  kPerVertex,  // uvs has one row per vertex
  kPerCorner,  // corner_uvs names a row of uvs for every face corner (OBJ's layout)
};

struct Mesh {
  Positions positions;  // #V by 3

  // Faces as authored (quads stay quads), in compressed-row form: the corners of face f are
  // corner_vertices[face_offsets[f] .. face_offsets[f + 1]).
  std::vector<int32_t> face_offsets = {0};  // #F + 1
  std::vector<int32_t> corner_vertices;     // #C, vertex index of each corner

  Uvs uvs;                          // see UvLayout
  std::vector<int32_t> corner_uvs;  // #C row indices into uvs, or empty
  std::vector<Material> materials;
  std::vector<int32_t> face_materials;  // #F indices into materials (-1: none), or empty
  std::vector<Part> parts;
  std::vector<Landmark> landmarks;
  std::vector<MorphTarget> morph_targets;

  // Size of one mesh unit in metres (0.01 for centimetres); 0 when unknown.
  double meters_per_unit = 0.0;
  // meters_per_unit, or 0.01 when unknown: what code that measures in millimetres assumes of a
  // head that does not say (the kit's heads are in centimetres).
  double MetersPerUnitOrCm() const { return meters_per_unit > 0 ? meters_per_unit : 0.01; }

  int NumVertices() const { return static_cast<int>(positions.rows()); }
  int NumFaces() const { return static_cast<int>(face_offsets.size()) - 1; }
  int NumCorners() const { return static_cast<int>(corner_vertices.size()); }
  int FaceSize(int face) const { return face_offsets[face + 1] - face_offsets[face]; }
  // The vertex indices of one face, in order.
  std::span<const int32_t> Face(int face) const;
  // Appends a face (vertex indices) and returns its index; sets no UVs or material.
  int AddFace(std::span<const int32_t> vertices);
  int AddFace(std::initializer_list<int32_t> vertices);

  UvLayout uv_layout() const;
  // The texture coordinate of a corner (any layout but kNone).
  Vec2f CornerUv(int corner) const;

  const Part* FindPart(std::string_view name) const;
  // The first part with this role and side (Side::kNone: any side), or nullptr.
  const Part* FindPart(PartRole role, Side side = Side::kNone) const;
  // Throws facies::Error naming the part when there is none of that name.
  const Part& GetPart(std::string_view name) const;
  const Landmark* FindLandmark(std::string_view name) const;
  const Landmark& GetLandmark(std::string_view name) const;
  const MorphTarget* FindMorphTarget(std::string_view name) const;

  // Throws facies::Error, prefixed with `source` (a file name), when the mesh is not
  // self-consistent: an index out of range, a face with fewer than three corners, a
  // non-finite coordinate, sizes that disagree, unsorted or duplicated part indices.
  void Validate(std::string_view source) const;
};

// Exact equality of everything a file round trip must keep (positions bit for bit, faces,
// per-corner UV values, materials, parts, landmarks, morph targets, units). Returns an empty
// string when equal, else a description of the first difference, for test messages.
std::string DescribeDifference(const Mesh& a, const Mesh& b);

}  // namespace facies
