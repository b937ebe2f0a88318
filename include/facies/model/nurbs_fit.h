// Fitting a B-spline surface to a mesh region through its UV layout: the control points that
// minimise the squared distances to the vertices at their UVs plus a smoothness term (the
// control net's squared second differences), one linear least-squares problem.
#pragma once

#include <string>

#include "facies/core/mesh.h"
#include "facies/model/nurbs.h"

namespace facies {

struct NurbsFitOptions {
  int degree = 3;
  int count_u = 16, count_v = 16;  // control points
  double smoothness = 1e-3;        // weight of the second differences, relative to the data
  void Check() const;              // throws facies::Error naming the field
};

struct NurbsFitSummary {
  int vertices = 0;
  double rms = 0.0, max = 0.0;  // distance of the vertices to the surface at their UVs
  std::string BriefReport() const;
};

// Fits the vertices of `part` (all when empty) over the bounding box of their UVs (a uniform
// clamped knot vector each way). Throws facies::Error for a mesh without UVs, an unknown
// part, or fewer vertices than control points.
NurbsSurface FitNurbs(const Mesh& mesh, const std::string& part,
                      const NurbsFitOptions& options = {}, NurbsFitSummary* summary = nullptr);

// The surface as the JSON `facies surface` reads (docs/formats.md, "Surfaces").
std::string NurbsToJson(const NurbsSurface& surface, int segments_u, int segments_v);

}  // namespace facies
