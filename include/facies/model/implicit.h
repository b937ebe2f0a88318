// Implicit surfaces: signed-distance primitives, transforms, CSG and smooth blends (Blinn's
// "blobby" idea as a soft minimum), sampled into voxel grids (polygonised by marching_cubes.h).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>

#include "facies/core/limits.h"
#include "facies/core/mesh.h"

namespace facies {

// A field whose zero set is the surface: negative inside, positive outside; the primitives
// below are exact signed distances, CSG keeps them distance bounds.
using ImplicitField = std::function<double(const Eigen::Vector3d&)>;

namespace implicit {
ImplicitField Sphere(const Eigen::Vector3d& centre, double radius);
// Axis-aligned radii (an ellipsoid's distance is approximated by Quilez' bound).
ImplicitField Ellipsoid(const Eigen::Vector3d& centre, const Eigen::Vector3d& radii);
ImplicitField Box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half_sizes);
ImplicitField Capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius);
// An infinite cylinder around the line through `point` along `axis`.
ImplicitField Cylinder(const Eigen::Vector3d& point, const Eigen::Vector3d& axis, double radius);
// A torus around +z through `centre`: `major` from the axis to the tube's centre line.
ImplicitField Torus(const Eigen::Vector3d& centre, double major, double minor);
// The half-space below the plane n . x = offset (n is normalised).
ImplicitField Plane(const Eigen::Vector3d& normal, double offset);

// A field moved by world_from_local (a rigid transform keeps the distance exact).
ImplicitField Transform(ImplicitField field, const Eigen::Matrix4d& world_from_local);
ImplicitField Union(ImplicitField a, ImplicitField b);
ImplicitField Intersection(ImplicitField a, ImplicitField b);
ImplicitField Difference(ImplicitField a, ImplicitField b);  // a minus b
// A union whose seam is rounded over `radius` (the polynomial soft minimum).
ImplicitField SmoothUnion(ImplicitField a, ImplicitField b, double radius);
}  // namespace implicit

// The gradient by central differences of step h.
Eigen::Vector3d ImplicitGradient(const ImplicitField& field, const Eigen::Vector3d& p,
                                 double h = 1e-6);

// The samples along each axis of a grid that spans `extent` spacings plus `extra` samples:
// ceil(extent) + extra. Throws facies::Error ("<what>: N x N x N samples would need X GiB ...")
// for a grid over limits::kMaxGridSamples (512^3) samples, checked before any integer is made.
Eigen::Vector3i GridCounts(const Eigen::Vector3d& extent, int extra, const std::string& what,
                           int64_t max_samples = limits::kMaxGridSamples);

// Samples of a field on a regular grid: value (i, j, k) at origin + spacing * (i, j, k).
struct VoxelGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double spacing = 1.0;
  int nx = 0, ny = 0, nz = 0;
  std::vector<float> values;  // x fastest
  float At(int i, int j, int k) const { return values[(static_cast<size_t>(k) * ny + j) * nx + i]; }
};
// The field sampled over [min, max] every `spacing`. Throws facies::Error for an empty box, a
// grid over `max_samples` (before allocating, with the memory it would need) or a NaN sample.
VoxelGrid SampleField(const ImplicitField& field, const Eigen::Vector3d& min,
                      const Eigen::Vector3d& max, double spacing,
                      int64_t max_samples = limits::kMaxGridSamples);

}  // namespace facies
