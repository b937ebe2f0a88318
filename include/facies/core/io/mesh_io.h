// Reading and writing meshes in any supported format, chosen by content or extension.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "facies/core/mesh.h"

namespace facies {

enum class MeshFormat { kObj, kPly, kGltf, kGlb };
const char* ToString(MeshFormat format);  // "obj", "ply", "gltf", "glb"
// From a name or an extension (".glb", "GLB", "glb"); nullopt when unknown.
std::optional<MeshFormat> MeshFormatFromString(std::string_view name);
// The format of an output path by its extension; throws facies::Error naming the path and
// the extensions that are known.
MeshFormat MeshFormatForPath(const std::filesystem::path& path);
// The format of an existing file by its first bytes ("glTF", "ply"), else by extension.
MeshFormat DetectMeshFormat(const std::filesystem::path& path);

Mesh ReadMesh(const std::filesystem::path& path);
// Returns notes on what the format could not hold (see WriteObj, WritePly).
std::vector<std::string> WriteMesh(const Mesh& mesh, const std::filesystem::path& path);

}  // namespace facies
