// Wavefront OBJ (+ MTL): read with tinyobjloader, written by facies.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "facies/core/mesh.h"

namespace facies {

// Reads an OBJ file and the MTL libraries it names (beside it). Polygons stay as authored,
// `usemtl` becomes face materials, groups (`g`) become parts unless the file carries facies'
// own part and landmark record (a `# facies {...}` comment that WriteObj adds).
Mesh ReadObj(const std::filesystem::path& path);
// The same for OBJ text in memory; `source` names it in errors and `mtl_dir` is where MTL
// libraries are looked for (none when empty).
Mesh ReadObjFromString(std::string_view text, std::string_view source,
                       const std::filesystem::path& mtl_dir = {});

// Writes `path` and, when the mesh has materials, an MTL library beside it (same stem,
// .mtl), both atomically. Floats are written with 9 significant digits, so reading the file
// back gives every coordinate bit for bit. Returns notes on what OBJ cannot hold (morph
// targets), for the caller to show.
std::vector<std::string> WriteObj(const Mesh& mesh, const std::filesystem::path& path);

}  // namespace facies
