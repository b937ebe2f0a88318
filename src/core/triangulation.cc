#include "facies/core/triangulation.h"

namespace facies {

TriangulatedMesh Triangulate(const Mesh& mesh) {
  int num_triangles = 0;
  for (int f = 0; f < mesh.NumFaces(); ++f) num_triangles += mesh.FaceSize(f) - 2;
  TriangulatedMesh out;
  out.triangles.resize(num_triangles, 3);
  out.face_of_triangle.resize(num_triangles);
  out.first_corner.resize(num_triangles);
  int t = 0;
  for (int f = 0; f < mesh.NumFaces(); ++f) {
    const int first = mesh.face_offsets[f];
    for (int i = 1; i + 1 < mesh.FaceSize(f); ++i, ++t) {
      out.triangles.row(t) << mesh.corner_vertices[first], mesh.corner_vertices[first + i],
          mesh.corner_vertices[first + i + 1];
      out.face_of_triangle[t] = f;
      out.first_corner[t] = first;
    }
  }
  return out;
}

}  // namespace facies
