#include "facies/model/mesh_voxels.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "closest_point.h"
#include "facies/core/error.h"
#include "facies/core/triangulation.h"
#include "facies/model/marching_cubes.h"
#include "facies/model/mesh_distance.h"

namespace facies {

using internal::ClosestOnTriangle;

void MeshVoxelOptions::Check() const {
  if (!(spacing > 0)) throw Error("spacing: must be positive");
  if (padding < 1) throw Error("padding: at least 1");
  if (band < 1) throw Error("band: at least 1");
}

VoxelGrid VoxelizeMesh(const Mesh& mesh, const MeshVoxelOptions& options) {
  options.Check();
  if (mesh.NumFaces() == 0) throw Error("voxelising: the mesh has no faces");
  const TriangulatedMesh t = Triangulate(mesh);
  const Eigen::Vector3d lo = mesh.positions.colwise().minCoeff().cast<double>().transpose();
  const Eigen::Vector3d hi = mesh.positions.colwise().maxCoeff().cast<double>().transpose();
  const double h = options.spacing;
  VoxelGrid grid;
  grid.spacing = h;
  grid.origin = lo - options.padding * h * Eigen::Vector3d::Ones();
  const Eigen::Vector3d size = (hi - lo) / h;
  const Eigen::Vector3i counts = GridCounts(size, 2 * options.padding + 1, "voxelising");
  grid.nx = counts.x();
  grid.ny = counts.y();
  grid.nz = counts.z();
  const float far = static_cast<float>(options.band * h);
  grid.values.assign(static_cast<size_t>(grid.nx) * grid.ny * grid.nz, far);
  auto sample = [&](int i, int j, int k) {
    return Eigen::Vector3d(grid.origin + h * Eigen::Vector3d(i, j, k));
  };
  auto tri = [&](Eigen::Index r, int c) {
    return Eigen::Vector3d(mesh.positions.row(t.triangles(r, c)).cast<double>().transpose());
  };
  // Exact distances in the band around each triangle.
  for (Eigen::Index r = 0; r < t.triangles.rows(); ++r) {
    const Eigen::Vector3d a = tri(r, 0), b = tri(r, 1), c = tri(r, 2);
    const Eigen::Vector3d box_lo = a.cwiseMin(b).cwiseMin(c), box_hi = a.cwiseMax(b).cwiseMax(c);
    const Eigen::Vector3i from =
        ((box_lo - grid.origin) / h).array().floor().cast<int>() - options.band;
    const Eigen::Vector3i to =
        ((box_hi - grid.origin) / h).array().ceil().cast<int>() + options.band;
    for (int k = std::max(0, from.z()); k <= std::min(grid.nz - 1, to.z()); ++k) {
      for (int j = std::max(0, from.y()); j <= std::min(grid.ny - 1, to.y()); ++j) {
        for (int i = std::max(0, from.x()); i <= std::min(grid.nx - 1, to.x()); ++i) {
          const Eigen::Vector3d p = sample(i, j, k);
          float& value = grid.values[(static_cast<size_t>(k) * grid.ny + j) * grid.nx + i];
          value = std::min(value, static_cast<float>((ClosestOnTriangle(p, a, b, c) - p).norm()));
        }
      }
    }
  }
  if (options.signed_distance) {
    // Scan conversion: along each row of samples in x, the crossings of the surface; a sample
    // with an odd number of crossings before it is inside. The rows are nudged off the grid
    // by an irrational fraction so that no ray grazes an edge or a vertex.
    const double dy = 0.0137 * M_SQRT2 * h, dz = 0.0113 * M_PI * h;
    std::vector<std::vector<int>> rows(static_cast<size_t>(grid.ny) * grid.nz);
    for (Eigen::Index r = 0; r < t.triangles.rows(); ++r) {
      const Eigen::Vector3d a = tri(r, 0), b = tri(r, 1), c = tri(r, 2);
      const double y0 = std::min({a.y(), b.y(), c.y()}), y1 = std::max({a.y(), b.y(), c.y()});
      const double z0 = std::min({a.z(), b.z(), c.z()}), z1 = std::max({a.z(), b.z(), c.z()});
      const int j0 = std::max(0, static_cast<int>(std::floor((y0 - grid.origin.y() - dy) / h)));
      const int j1 =
          std::min(grid.ny - 1, static_cast<int>(std::ceil((y1 - grid.origin.y() - dy) / h)));
      const int k0 = std::max(0, static_cast<int>(std::floor((z0 - grid.origin.z() - dz) / h)));
      const int k1 =
          std::min(grid.nz - 1, static_cast<int>(std::ceil((z1 - grid.origin.z() - dz) / h)));
      for (int k = k0; k <= k1; ++k) {
        for (int j = j0; j <= j1; ++j)
          rows[static_cast<size_t>(k) * grid.ny + j].push_back(static_cast<int>(r));
      }
    }
    std::vector<double> crossings;
    for (int k = 0; k < grid.nz; ++k) {
      for (int j = 0; j < grid.ny; ++j) {
        const double y = grid.origin.y() + j * h + dy, z = grid.origin.z() + k * h + dz;
        crossings.clear();
        for (int r : rows[static_cast<size_t>(k) * grid.ny + j]) {
          const Eigen::Vector3d a = tri(r, 0), b = tri(r, 1), c = tri(r, 2);
          // Barycentric coordinates of (y, z) in the triangle's projection on the yz plane.
          const double det = (b.y() - a.y()) * (c.z() - a.z()) - (c.y() - a.y()) * (b.z() - a.z());
          if (std::abs(det) < 1e-300) continue;
          const double l1 = ((y - a.y()) * (c.z() - a.z()) - (c.y() - a.y()) * (z - a.z())) / det;
          const double l2 = ((b.y() - a.y()) * (z - a.z()) - (y - a.y()) * (b.z() - a.z())) / det;
          if (l1 < 0 || l2 < 0 || l1 + l2 > 1) continue;
          crossings.push_back(a.x() + l1 * (b.x() - a.x()) + l2 * (c.x() - a.x()));
        }
        std::sort(crossings.begin(), crossings.end());
        size_t next = 0;
        bool inside = false;
        for (int i = 0; i < grid.nx; ++i) {
          const double x = grid.origin.x() + i * h;
          while (next < crossings.size() && crossings[next] < x) inside = !inside, ++next;
          if (inside) {
            float& value = grid.values[(static_cast<size_t>(k) * grid.ny + j) * grid.nx + i];
            value = -value;
          }
        }
      }
    }
  }
  return grid;
}

Mesh MeshFromVoxels(const VoxelGrid& grid, const VoxelsToMeshOptions& options) {
  if (!options.signed_distance && !(options.shell > 0))
    throw Error("voxels to mesh: the shell must be positive");
  PolygoniseOptions polygonise;
  const double iso = options.signed_distance ? 0.0 : options.shell * grid.spacing;
  polygonise.iso = iso;
  Mesh mesh = Polygonise(grid, polygonise);
  if (options.refine_to == nullptr) return mesh;
  // The level set of the distance to a mesh at `iso`: from a point's closest point c, the point
  // iso along the way to it (a signed surface: c itself). A few rounds settle the points where
  // another part of the mesh is nearer.
  const MeshDistance distance(*options.refine_to, grid.spacing);
  const double reach = 3.0 * grid.spacing;
  for (int v = 0; v < mesh.NumVertices(); ++v) {
    Eigen::Vector3d p = mesh.positions.row(v).cast<double>().transpose();
    for (int round = 0; round < 4; ++round) {
      const std::optional<Eigen::Vector3d> c = distance.Closest(p, reach);
      if (!c) break;
      const double d = (p - *c).norm();
      if (std::abs(d - iso) < 1e-9 * grid.spacing || d == 0.0) break;
      p = *c + (iso == 0.0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(iso / d * (p - *c)));
    }
    mesh.positions.row(v) = p.cast<float>().transpose();
  }
  return mesh;
}

}  // namespace facies
