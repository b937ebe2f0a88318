#include "facies/core/normals.h"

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

Positions ComputeVertexNormals(const Positions& positions, const Triangles& triangles) {
  Positions normals;
  ComputeVertexNormals(positions, triangles, &normals);
  return normals;
}

}  // namespace facies
