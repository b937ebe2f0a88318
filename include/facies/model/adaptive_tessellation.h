// Curvature-adaptive tessellation of a parametric surface: a restricted quadtree over the
// parameter domain whose cells split where the surface strays from them by more than a
// tolerance (the chord error, which grows with the curvature times the cell's size squared),
// so flat regions get large triangles and curved ones small.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "facies/core/mesh.h"
#include "facies/model/nurbs.h"

namespace facies {

// A surface to tessellate: its point at (u, v), and where it may bend sharply (a NURBS
// surface's distinct knots: from the domain's start to its end, increasing), which start the
// subdivision as one cell each.
struct ParametricSurface {
  std::function<Eigen::Vector3d(double, double)> point;
  std::vector<double> breaks_u, breaks_v;
};
ParametricSurface ParametricOf(const NurbsSurface& surface);

struct AdaptiveTessellationOptions {
  double tolerance = 1e-3;  // largest distance from the surface to its mesh (model units)
  int min_depth = 1;        // splits of every starting cell, before the test
  int max_depth = 10;       // splits at most
  // Cells at most (each becomes up to 8 triangles): a tolerance that needs more is refused.
  int64_t max_cells = int64_t{1} << 20;
  void Check() const;  // throws facies::Error naming the field
};

// Cells balanced so that neighbours differ by one level at most; a cell that meets finer
// neighbours is fanned from its centre through their edge vertices, so the mesh is
// watertight, and coincident vertices (a seam, a pole) are welded as Tessellate does.
// Per-corner UVs are the parameters scaled to [0, 1].
Mesh TessellateAdaptive(const ParametricSurface& surface,
                        const AdaptiveTessellationOptions& options = {});

}  // namespace facies
