#include "facies/rig/shape_metrics.h"

#include <algorithm>
#include <cmath>

#include "facies/core/normals.h"

namespace facies {

ShapeArea FaceShapeArea(const Mesh& rest, float mm_per_unit) {
  ShapeArea area;
  area.mm_per_unit = mm_per_unit;
  const Part* part = rest.FindPart(PartRole::kCentralFace);
  if (part == nullptr) part = rest.FindPart(PartRole::kFace);
  if (part != nullptr) {
    area.vertices = part->vertices;
  } else {
    area.vertices.resize(rest.NumVertices());
    for (int v = 0; v < rest.NumVertices(); ++v) area.vertices[v] = v;
  }
  for (const Landmark& landmark : rest.landmarks) {
    area.landmarks.push_back(landmark.vertex);
    area.landmark_names.push_back(landmark.name);
  }
  area.normals = ComputePolygonVertexNormals(rest);
  return area;
}

bool ShapeComparison::Passes() const {
  return cosine >= 0.9 && magnitude >= 0.8 && magnitude <= 1.25 &&
         landmarks_within == landmarks_moved && normal_agreement >= 0.8;
}

ShapeComparison CompareShapes(const ShapeArea& area, const Positions& made,
                              const Positions& target) {
  ShapeComparison c;
  const double mm = area.mm_per_unit;
  double dot = 0.0, made2 = 0.0, target2 = 0.0, error2 = 0.0;
  int agree = 0;
  for (int32_t v : area.vertices) {
    const Eigen::Vector3d a = made.row(v).cast<double>(), b = target.row(v).cast<double>();
    dot += a.dot(b);
    made2 += a.squaredNorm();
    target2 += b.squaredNorm();
    error2 += (a - b).squaredNorm();
    c.max_target_mm = std::max(c.max_target_mm, mm * b.norm());
    if (mm * b.norm() > 0.5) {
      const Eigen::Vector3d n = area.normals.row(v).cast<double>();
      ++c.normal_vertices;
      agree += (a.dot(n) > 0) == (b.dot(n) > 0) ? 1 : 0;
    }
  }
  c.cosine = made2 > 0 && target2 > 0 ? dot / std::sqrt(made2 * target2) : 0.0;
  c.magnitude = target2 > 0 ? std::sqrt(made2 / target2) : 0.0;
  c.rms_error_mm = area.vertices.empty() ? 0.0 : mm * std::sqrt(error2 / area.vertices.size());
  c.normal_agreement = c.normal_vertices > 0 ? static_cast<double>(agree) / c.normal_vertices : 1.0;
  double worst_excess = -1e300;
  for (size_t i = 0; i < area.landmarks.size(); ++i) {
    const int v = area.landmarks[i];
    const double moved = mm * target.row(v).norm();
    const double error = mm * (made.row(v) - target.row(v)).norm();
    if (moved <= 2.0) continue;
    ++c.landmarks_moved;
    const double tolerance = std::max(1.5, 0.2 * moved);
    if (error <= tolerance) ++c.landmarks_within;
    if (error - tolerance > worst_excess) {
      worst_excess = error - tolerance;
      c.worst_landmark = area.landmark_names[i];
      c.worst_landmark_mm = error;
      c.worst_tolerance_mm = tolerance;
    }
  }
  return c;
}

}  // namespace facies
