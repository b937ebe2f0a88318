// Tensor-product NURBS surfaces (Piegl and Tiller, "The NURBS Book", 1997): evaluation by the
// Cox-de Boor basis in rational form, first and second derivatives, knot insertion, the
// exact conics (a rational sphere and cylinder), and tessellation into a welded mesh.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "facies/core/mesh.h"

namespace facies {

struct NurbsSurface {
  int degree_u = 3, degree_v = 3;
  std::vector<double> knots_u, knots_v;  // non-decreasing; sizes count_u + degree_u + 1, ...
  int count_u = 0, count_v = 0;          // control points in u and in v
  std::vector<Eigen::Vector3d> points;   // count_u x count_v, u-major: points[i * count_v + j]
  std::vector<double> weights;           // same layout, positive; empty means all 1

  // Throws facies::Error naming the field: sizes, degrees, knot order, weights.
  void Validate() const;
  // The parameter domain [u0, u1] x [v0, v1].
  double MinU() const { return knots_u[degree_u]; }
  double MaxU() const { return knots_u[count_u]; }
  double MinV() const { return knots_v[degree_v]; }
  double MaxV() const { return knots_v[count_v]; }

  Eigen::Vector3d Evaluate(double u, double v) const;
  // The surface at every (us[a], vs[b]), as points[a * vs.size() + b]. The basis functions
  // are found once per parameter and the control net is contracted along u once per row, so
  // a point costs degree_v + 1 homogeneous multiply-adds (what a tessellation wants).
  std::vector<Eigen::Vector3d> EvaluateGrid(const std::vector<double>& us,
                                            const std::vector<double>& vs) const;
  // S and its partial derivatives up to second order.
  struct Derivatives {
    Eigen::Vector3d s, su, sv, suu, suv, svv;
  };
  Derivatives Derive(double u, double v) const;
  // The unit normal su x sv (zero where the surface is degenerate, as at a sphere's poles).
  Eigen::Vector3d Normal(double u, double v) const;

  // Inserts the knot `u` (or `v`) `times` times (Boehm's algorithm on the homogeneous control
  // points): the surface stays the same, the control net gets finer. Throws facies::Error for
  // a knot outside the domain or beyond the degree's multiplicity.
  void InsertKnotU(double u, int times = 1);
  void InsertKnotV(double v, int times = 1);

  // A sphere, exactly: a degree-2 rational semicircle revolved by a degree-2 rational circle
  // (9 x 5 control points). u runs around the axis (+z), v from the south pole to the north;
  // the normal su x sv points out.
  static NurbsSurface Sphere(double radius);
  // An open cylinder of the radius around +z from z = 0 to z = height (9 x 2 control points).
  static NurbsSurface Cylinder(double radius, double height);
};

// A (segments_u x segments_v)-quad tessellation over the domain, faces counter-clockwise
// seen from the side the normal su x sv points to, with vertices that coincide
// (a closed surface's seam, a sphere's poles) welded, so that a closed surface gives a closed
// mesh; quads that collapse become triangles or vanish. Per-corner UVs are the parameters
// scaled to [0, 1].
Mesh Tessellate(const NurbsSurface& surface, int segments_u, int segments_v);

}  // namespace facies
