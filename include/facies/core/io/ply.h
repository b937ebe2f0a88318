// Stanford PLY: ASCII, binary little-endian and binary big-endian.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "facies/core/mesh.h"

namespace facies {

enum class PlyEncoding { kAscii, kBinaryLittleEndian };

// Reads vertices (x, y, z of any numeric type; s/t, u/v or texture_u/texture_v as per-vertex
// UVs), faces (`vertex_indices` or `vertex_index` lists, and MeshLab's per-corner `texcoord`
// lists), skipping other elements and properties. Parts, landmarks, materials and units come
// from facies' own header comment when present.
Mesh ReadPly(const std::filesystem::path& path);
Mesh ReadPlyFromString(std::string_view bytes, std::string_view source);

// Writes atomically. Per-corner UVs go in a face `texcoord` list (MeshLab's layout), face
// materials in a face `material_index`. Returns notes on what PLY cannot hold.
std::vector<std::string> WritePly(const Mesh& mesh, const std::filesystem::path& path,
                                  PlyEncoding encoding = PlyEncoding::kBinaryLittleEndian);

}  // namespace facies
