#include "facies/core/normals.h"

#include "facies/core/mesh.h"

namespace facies {

void ComputeVertexNormals(const Positions& positions, const Triangles& triangles,
                          Positions* normals) {
  normals->resize(positions.rows(), 3);
  normals->setZero();
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    const int a = triangles(t, 0), b = triangles(t, 1), c = triangles(t, 2);
    const Vec3f pa = positions.row(a), pb = positions.row(b), pc = positions.row(c);
    // The cross product's length is twice the triangle's area: this is the area weighting.
    const Vec3f weighted = (pb - pa).cross(pc - pa);
    normals->row(a) += weighted.transpose();
    normals->row(b) += weighted.transpose();
    normals->row(c) += weighted.transpose();
  }
  for (Eigen::Index v = 0; v < normals->rows(); ++v) {
    const float length = normals->row(v).norm();
    if (length > 0) normals->row(v) /= length;
  }
}

Positions ComputePolygonVertexNormals(const Mesh& mesh) {
  Positions normals = Positions::Zero(mesh.NumVertices(), 3);
  for (int f = 0; f + 1 < static_cast<int>(mesh.face_offsets.size()); ++f) {
    const int first = mesh.face_offsets[f], last = mesh.face_offsets[f + 1];
    // The vector area: half the sum of p_i x p_(i+1) around the polygon.
    Vec3f area = Vec3f::Zero();
    for (int c = first; c < last; ++c) {
      const int next = c + 1 < last ? c + 1 : first;
      area += Vec3f(mesh.positions.row(mesh.corner_vertices[c]))
                  .cross(Vec3f(mesh.positions.row(mesh.corner_vertices[next])));
    }
    for (int c = first; c < last; ++c)
      normals.row(mesh.corner_vertices[c]) += 0.5f * area.transpose();
  }
  for (Eigen::Index v = 0; v < normals.rows(); ++v) {
    const float length = normals.row(v).norm();
    if (length > 0) normals.row(v) /= length;
  }
  return normals;
}

Positions ComputeVertexNormals(const Positions& positions, const Triangles& triangles) {
  Positions normals;
  ComputeVertexNormals(positions, triangles, &normals);
  return normals;
}

}  // namespace facies
