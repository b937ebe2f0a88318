// Hierarchical B-spline refinement in the spirit of Forsey and Bartels ("Hierarchical
// B-spline refinement", 1988): a base surface plus overlays, each a finer uniform bicubic
// B-spline of offsets over a rectangle of the parameter domain whose basis functions all lie
// inside the rectangle, so that an overlay and its first and second derivatives vanish on the
// rectangle's border: detail goes only where it is needed and the surface stays C2. (Forsey
// and Bartels express the offsets in the parent's local frame; here they are in model space,
// which keeps the surface linear in them, as the fit below needs.)
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "facies/core/mesh.h"
#include "facies/model/adaptive_tessellation.h"
#include "facies/model/nurbs.h"
#include "facies/model/nurbs_fit.h"

namespace facies {

struct SurfaceOverlay {
  double u0 = 0, u1 = 1, v0 = 0, v1 = 1;  // the rectangle
  int count_u = 4, count_v = 4;           // offsets each way (at least 1)
  std::vector<Eigen::Vector3d> offsets;   // count_u x count_v, u-major
  // Throws facies::Error naming the field.
  void Validate() const;
  // The offset at (u, v): zero outside the rectangle and on its border.
  Eigen::Vector3d Evaluate(double u, double v) const;
  // The parameters where its pieces join (the rectangle's border included), each way.
  std::vector<double> BreaksU() const;
  std::vector<double> BreaksV() const;
};

struct HierarchicalSurface {
  NurbsSurface base;
  std::vector<SurfaceOverlay> overlays;
  Eigen::Vector3d Evaluate(double u, double v) const;
};
// For TessellateAdaptive: the base's knots and every overlay's joins start the cells.
ParametricSurface ParametricOf(const HierarchicalSurface& surface);
// A uniform tessellation, as Tessellate(NurbsSurface) makes.
Mesh Tessellate(const HierarchicalSurface& surface, int segments_u, int segments_v);

// The surface as the JSON `facies surface` reads: the base's fields plus "overlays"
// (docs/formats.md, "Surfaces").
std::string HierarchicalToJson(const HierarchicalSurface& surface, int segments_u, int segments_v);

struct RefineOptions {
  double tolerance = 0.1;    // a tile is refined where a vertex is farther than this (mesh units)
  int tiles = 4;             // the first level cuts the domain into tiles x tiles; each next
  int levels = 3;            //   level halves them, on what the levels above left
  int count = 4;             // offsets each way per overlay
  double smoothness = 1e-3;  // as NurbsFitOptions::smoothness, on the offsets
  void Check() const;        // throws facies::Error naming the field
};

struct RefineSummary {
  NurbsFitSummary before, after;
  int overlays = 0;
  int offsets = 0;  // control points added
};

// Adds overlays to `base` (fitted to `mesh`'s `part` through its UVs, as FitNurbs does) where
// the vertices are farther than the tolerance from it: every tile with such a vertex gets an
// overlay over itself and half a tile around (the border of an overlay cannot move), fitted by
// least squares to what the surface above it misses there.
HierarchicalSurface RefineFit(const NurbsSurface& base, const Mesh& mesh, const std::string& part,
                              const RefineOptions& options = {}, RefineSummary* summary = nullptr);

}  // namespace facies
