#include "facies/core/io/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <fstream>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/io/gltf.h"
#include "facies/core/io/obj.h"
#include "facies/core/io/ply.h"

namespace facies {
namespace fs = std::filesystem;

const char* ToString(MeshFormat format) {
  switch (format) {
    case MeshFormat::kObj:
      return "obj";
    case MeshFormat::kPly:
      return "ply";
    case MeshFormat::kGltf:
      return "gltf";
    case MeshFormat::kGlb:
      return "glb";
  }
  return "obj";
}

std::optional<MeshFormat> MeshFormatFromString(std::string_view name) {
  if (name.starts_with(".")) name.remove_prefix(1);
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (MeshFormat format :
       {MeshFormat::kObj, MeshFormat::kPly, MeshFormat::kGltf, MeshFormat::kGlb}) {
    if (lower == ToString(format)) return format;
  }
  return std::nullopt;
}

MeshFormat MeshFormatForPath(const fs::path& path) {
  if (const auto format = MeshFormatFromString(path.extension().string())) return *format;
  throw Error(path.string() + ": unknown mesh format '" + path.extension().string() +
              "' (expected .obj, .ply, .gltf or .glb)");
}

MeshFormat DetectMeshFormat(const fs::path& path) {
  char magic[4] = {};
  std::ifstream in(path, std::ios::binary);
  in.read(magic, sizeof(magic));
  const std::string_view head(magic, static_cast<size_t>(in.gcount()));
  if (head == "glTF") return MeshFormat::kGlb;
  if (head.starts_with("ply")) return MeshFormat::kPly;
  return MeshFormatForPath(path);
}

Mesh ReadMesh(const fs::path& path) {
  CheckInputFile(path);  // before the format sniff opens it: a FIFO would block
  switch (DetectMeshFormat(path)) {
    case MeshFormat::kObj:
      return ReadObj(path);
    case MeshFormat::kPly:
      return ReadPly(path);
    case MeshFormat::kGltf:
    case MeshFormat::kGlb:
      return ReadGltf(path).mesh;
  }
  return {};
}

std::vector<std::string> WriteMesh(const Mesh& mesh, const fs::path& path) {
  switch (MeshFormatForPath(path)) {
    case MeshFormat::kObj:
      return WriteObj(mesh, path);
    case MeshFormat::kPly:
      return WritePly(mesh, path);
    case MeshFormat::kGltf:
    case MeshFormat::kGlb:
      WriteGltf(mesh, path);
      return {};
  }
  return {};
}

}  // namespace facies
