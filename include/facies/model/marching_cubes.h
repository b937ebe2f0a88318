// Marching cubes (Lorensen and Cline 1987) with the asymptotic decider (Nielson and Hamann
// 1991) on ambiguous faces: the iso-surface of a voxel grid as a triangle mesh.
#pragma once

#include <vector>

#include "facies/core/mesh.h"
#include "facies/model/implicit.h"

namespace facies {

// The pointers are not owned and are used only during the Polygonise call.
struct PolygoniseOptions {
  double iso = 0.0;
  // With a field, each vertex is moved onto its zero set by Newton steps along the gradient
  // (the grid's linear interpolation is only first-order exact).
  const ImplicitField* refine = nullptr;
  int refine_steps = 8;
  // If set, receives a unit normal per vertex: the field's gradient (with `refine`), else the
  // grid's.
  std::vector<Eigen::Vector3f>* normals = nullptr;
};

// The iso-surface of the grid as a triangle mesh: watertight and manifold where it does not
// touch the grid's border. Samples below the iso value are inside (one exactly at it
// is outside, so no vertex sits on a sample); vertices on one grid edge are shared; triangles
// face the positive side. Throws facies::Error for a grid under 2 samples in some direction.
Mesh Polygonise(const VoxelGrid& grid, const PolygoniseOptions& options = {});

}  // namespace facies
