// Where each marker of a take sits on the head: a landmark, a vertex, weights over a face's
// corners, or (for rigid markers on a head band) a point rigid to the skull; and which
// markers are rigid, for removing the head's motion.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "facies/core/mesh.h"

namespace facies {

struct MarkerPlacement {
  std::string name;  // the take's label
  // The skin point: vertices and weights (summing to 1). A landmark or a vertex is one
  // vertex with weight 1; a face point lists the face's corners.
  std::vector<int32_t> vertices;
  std::vector<float> weights;
  // A point in the head's rest frame (mesh units) that moves rigidly with the head (a head
  // band, a cap); only for rigid markers; used when `vertices` is empty.
  Vec3f point = Vec3f::Zero();
  float height = 0.0f;  // above the skin along its normal, mesh units (a marker's radius)
  bool rigid = false;   // moves with the skull only: used for the head pose
};

struct MarkerSet {
  std::vector<MarkerPlacement> markers;
  const MarkerPlacement* Find(std::string_view name) const;
};

// {"facies_markers": 1, "markers": [{"name": "LBRO", "landmark": "brow_left_3"} |
//   {"name": .., "vertex": 1234} | {"name": .., "face": 88, "weights": [w0, w1, w2, w3]} |
//   {"name": .., "point": [x, y, z], "rigid": true}, optional "height_mm", "rigid"]}
// resolved on `mesh` (its landmarks, vertex and face counts). Throws facies::Error naming the
// file and the field (docs/formats.md, "Marker sets").
MarkerSet ReadMarkerSet(const std::filesystem::path& path, const Mesh& mesh);
MarkerSet MarkerSetFromJson(std::string_view text, std::string_view source, const Mesh& mesh);
// The default 30-marker facial layout (data/mocap/face30.json) on the built-in head's topology.
MarkerSet DefaultMarkerSet(const Mesh& mesh);
std::filesystem::path DefaultMarkerSetPath();

}  // namespace facies
