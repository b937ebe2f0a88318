// The triangulated view of a polygon mesh, for rendering and geometry.
#pragma once

#include <vector>

#include "facies/core/mesh.h"

namespace facies {

struct TriangulatedMesh {
  Triangles triangles;                    // #T by 3 vertex indices
  std::vector<int32_t> face_of_triangle;  // #T, the polygon each triangle came from
  std::vector<int32_t> first_corner;      // #T, mesh corner index of the triangle's first vertex
};

// Splits every face of n corners into the fan (c0, c{i}, c{i+1}), i = 1 .. n-2, in face order.
// The fan keeps the authored first corner, so the polygons can be rebuilt from the triangles.
TriangulatedMesh Triangulate(const Mesh& mesh);

}  // namespace facies
