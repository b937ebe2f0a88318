// What both backends draw of a mesh (private to render): its triangles grouped by material in
// drawing order, each group's look, and the per-vertex colours (the eye and face paint). Built
// once per topology; a posed frame of the same mesh only changes the positions.
#pragma once

#include <cstddef>
#include <vector>

#include "facies/core/mesh.h"
#include "facies/render/appearance.h"

namespace facies::internal {

struct SceneRange {
  Appearance look;
  int first = 0, count = 0;  // in indices (3 per triangle) of Scene::triangles
  bool alpha_test = false;   // some of its vertices are cut (the cornea, the lower lashes)
};

struct Scene {
  size_t key = 0;
  Triangles triangles;  // grouped by range
  // Drawing order: opaque ranges without cuts (early depth testing culls what they hide), then
  // the cut ones, then the see-through ones (blended back to front of the list).
  std::vector<SceneRange> ranges;
  std::vector<float> colors;  // 4 per vertex: sRGB and coverage (< 0.5 is cut)

  // Rebuilds the scene when the mesh's topology, looks or parts differ from the last one's;
  // returns whether it did.
  bool Update(const Mesh& mesh);
};

}  // namespace facies::internal
