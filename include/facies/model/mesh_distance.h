// Exact distances from points to a triangle mesh, for the points near it: the triangles are
// bucketed in a uniform grid of cells, and a query looks only at the cells within its reach.
// Used to put a voxel round trip's vertices back at an exact distance, and to measure how far
// two surfaces are apart (Hausdorff).
#pragma once

#include <optional>
#include <vector>

#include "facies/core/mesh.h"

namespace facies {

class MeshDistance {
 public:
  // `cell`: the bucket size, about the reach of the queries to come (mesh units).
  MeshDistance(const Mesh& mesh, double cell);

  // The closest point of the mesh to p, if one is within `reach`.
  std::optional<Eigen::Vector3d> Closest(const Eigen::Vector3d& p, double reach) const;
  // The distance to the mesh, or `reach` where nothing is nearer.
  double Distance(const Eigen::Vector3d& p, double reach) const;

 private:
  std::vector<Eigen::Vector3d> corners_;  // three per triangle
  Eigen::Vector3d origin_;
  double cell_ = 1.0;
  Eigen::Vector3i count_;
  std::vector<int32_t> first_;  // per cell, into triangles_ (CSR)
  std::vector<int32_t> triangles_;
};

// The largest distance from `from`'s surface (its vertices, edge midpoints and triangle
// centres) to `to`, capped at `reach`: one side of the Hausdorff distance.
double OneSidedHausdorff(const Mesh& from, const MeshDistance& to, double reach);

}  // namespace facies
