// glTF 2.0 (.gltf with embedded buffers, and binary .glb) through tinygltf: a mesh with its
// materials, morph targets (names in mesh.extras.targetNames) and animations of their weights.
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

#include "facies/core/mesh.h"
#include "facies/core/morph_animation.h"

namespace facies {

struct GltfScene {
  Mesh mesh;
  std::vector<MorphAnimation> animations;
};

// Reads the file's one mesh (all its primitives). A file written by facies gives back the
// mesh exactly: vertex order from the `_VERTEX_ID` attribute, polygons from the face sizes
// kept in mesh.extras, parts, landmarks and units. Other files give one vertex per glTF
// vertex and triangles. Every accessor is bounds-checked before it is read.
GltfScene ReadGltf(const std::filesystem::path& path);
// `bytes` is a GLB or glTF JSON (external buffers are looked for in `base_dir`).
GltfScene ReadGltfFromMemory(std::string_view bytes, std::string_view source,
                             const std::filesystem::path& base_dir = {});

struct GltfWriteOptions {
  // Morph-target displacements as 16-bit integers (KHR_mesh_quantization, which the file then
  // requires): 6 bytes a moved vertex instead of 12, on a grid of a power of two (the smallest
  // that holds the largest displacement: 2^-13 cm for the built-in head's ARKit shapes), so
  // the error is at most half of that. The base positions stay float, in the same units.
  bool quantize_morph_targets = false;
};

// Writes .glb (binary) or .gltf (JSON with embedded buffers) by the extension, atomically.
// Vertices are split at UV seams, as glTF needs; `_VERTEX_ID` records each one's mesh vertex.
// The node is scaled by meters_per_unit, so engines show the head at its real size while the
// buffers keep the mesh's own units. One primitive per run of faces with the same material.
// Each morph target is stored the smallest way: sparse (only the vertices it moves) when that
// is smaller than dense, and only on the primitives whose vertices it moves (docs/formats.md).
void WriteGltf(const GltfScene& scene, const std::filesystem::path& path,
               const GltfWriteOptions& options = {});
void WriteGltf(const Mesh& mesh, const std::filesystem::path& path,
               const GltfWriteOptions& options = {});

}  // namespace facies
