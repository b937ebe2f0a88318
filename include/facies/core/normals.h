// Vertex normals.
#pragma once

#include "facies/core/types.h"

namespace facies {

// Area-weighted vertex normals: each triangle adds its unnormalised cross product (twice its
// area times its unit normal) to its three vertices; the sums are normalised. Vertices in no
// triangle get (0, 0, 0). `normals` is resized to #V by 3; when it already has that size no
// memory is allocated, so this can run every frame.
void ComputeVertexNormals(const Positions& positions, const Triangles& triangles,
                          Positions* normals);
Positions ComputeVertexNormals(const Positions& positions, const Triangles& triangles);

struct Mesh;
// Area-weighted vertex normals of the mesh's polygons: each polygon adds its vector area to
// every one of its corners. Unlike the normals of a triangulation, these do not depend on
// which diagonal splits a quad, so a mirror-symmetric mesh has mirror-symmetric normals.
Positions ComputePolygonVertexNormals(const Mesh& mesh);

}  // namespace facies
