// Giving a head the 68 named landmarks a rig is written against, from a landmark file.
#pragma once

#include <filesystem>
#include <string_view>

#include "facies/core/mesh.h"

namespace facies {

// Reads a landmark file and sets mesh->landmarks. The file is JSON, either
//   {"landmarks": {"nose_tip": 4857, "chin": [0.0, -7.5, 10.4], ...}}   (by name)
// or {"landmarks": [p0, p1, ..., p67]}                                   (Multi-PIE order),
// each landmark a vertex index or a 3D point (snapped to the nearest vertex). All 68 are
// needed. Throws facies::Error naming the file and the landmark.
void ApplyLandmarkFile(const std::filesystem::path& path, Mesh* mesh);
void ApplyLandmarkJson(std::string_view text, std::string_view source, Mesh* mesh);

}  // namespace facies
