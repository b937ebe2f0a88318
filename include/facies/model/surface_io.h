// The JSON formats of the modelling verbs (docs/formats.md, "Surfaces"): a NURBS surface, or
// an implicit scene (a tree of primitives, CSG and blends, with the grid to sample it on);
// and voxel grids as NRRD files.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>

#include "facies/core/limits.h"
#include "facies/core/mesh.h"
#include "facies/model/implicit.h"

namespace facies {

// The version of both surface formats ("facies_nurbs", "facies_implicit") this facies writes
// and reads (files of versions 1 to this one are read).
inline constexpr int kSurfaceVersion = 1;

struct SurfaceReadOptions {
  // A NURBS surface tessellated adaptively within this distance, whatever its file says (an
  // implicit scene refuses it).
  std::optional<double> tolerance;
  // Samples at most: an implicit scene's grid samples, a NURBS tessellation's vertices or
  // adaptive cells. A file that asks for more is refused before any is made.
  int64_t max_samples = limits::kMaxGridSamples;
};

// The mesh a surface file describes: a NURBS surface tessellated at its "tessellation", or an
// implicit scene sampled on its "grid" and polygonised (refined onto the surface). Throws
// facies::Error naming the file and field.
Mesh SurfaceFromJson(std::string_view text, std::string_view source,
                     const SurfaceReadOptions& options = {});
Mesh ReadSurface(const std::filesystem::path& path, const SurfaceReadOptions& options = {});

// A voxel grid as NRRD (float, raw, little-endian, with its spacing and origin), atomically.
void WriteNrrd(const VoxelGrid& grid, const std::filesystem::path& path);

}  // namespace facies
