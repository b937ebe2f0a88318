#include "facies/model/implicit.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <unordered_map>

#include "facies/core/error.h"

namespace facies {
namespace implicit {

ImplicitField Sphere(const Eigen::Vector3d& centre, double radius) {
  return [=](const Eigen::Vector3d& p) { return (p - centre).norm() - radius; };
}

ImplicitField Ellipsoid(const Eigen::Vector3d& centre, const Eigen::Vector3d& radii) {
  return [=](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = (p - centre).cwiseQuotient(radii);
    const double k0 = q.norm();
    const double k1 = (p - centre).cwiseQuotient(radii.cwiseProduct(radii)).norm();
    return k1 > 0 ? k0 * (k0 - 1.0) / k1 : -radii.minCoeff();
  };
}

ImplicitField Box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half_sizes) {
  return [=](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = (p - centre).cwiseAbs() - half_sizes;
    return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
  };
}

ImplicitField Capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
  return [=](const Eigen::Vector3d& p) {
    const Eigen::Vector3d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (p - (a + t * ab)).norm() - radius;
  };
}

ImplicitField Cylinder(const Eigen::Vector3d& point, const Eigen::Vector3d& axis, double radius) {
  const Eigen::Vector3d n = axis.normalized();
  return [=](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - point;
    return (d - d.dot(n) * n).norm() - radius;
  };
}

ImplicitField Torus(const Eigen::Vector3d& centre, double major, double minor) {
  return [=](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - centre;
    return Eigen::Vector2d(d.head<2>().norm() - major, d.z()).norm() - minor;
  };
}

ImplicitField Plane(const Eigen::Vector3d& normal, double offset) {
  const Eigen::Vector3d n = normal.normalized();
  return [=](const Eigen::Vector3d& p) { return p.dot(n) - offset; };
}

ImplicitField Transform(ImplicitField field, const Eigen::Matrix4d& world_from_local) {
  const Eigen::Matrix4d local_from_world = world_from_local.inverse();
  return [=](const Eigen::Vector3d& p) {
    return field((local_from_world * p.homogeneous()).head<3>());
  };
}

ImplicitField Union(ImplicitField a, ImplicitField b) {
  return [=](const Eigen::Vector3d& p) { return std::min(a(p), b(p)); };
}

ImplicitField Intersection(ImplicitField a, ImplicitField b) {
  return [=](const Eigen::Vector3d& p) { return std::max(a(p), b(p)); };
}

ImplicitField Difference(ImplicitField a, ImplicitField b) {
  return [=](const Eigen::Vector3d& p) { return std::max(a(p), -b(p)); };
}

ImplicitField SmoothUnion(ImplicitField a, ImplicitField b, double radius) {
  return [=](const Eigen::Vector3d& p) {
    const double da = a(p), db = b(p);
    const double h = std::clamp(0.5 + 0.5 * (db - da) / radius, 0.0, 1.0);
    return db + (da - db) * h - radius * h * (1.0 - h);
  };
}

}  // namespace implicit

Eigen::Vector3d ImplicitGradient(const ImplicitField& field, const Eigen::Vector3d& p, double h) {
  Eigen::Vector3d g;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e(k) = h;
    g(k) = (field(p + e) - field(p - e)) / (2 * h);
  }
  return g;
}

VoxelGrid SampleField(const ImplicitField& field, const Eigen::Vector3d& min,
                      const Eigen::Vector3d& max, double spacing) {
  if (!(spacing > 0) || !((max - min).minCoeff() > 0))
    throw Error("voxel grid: expected min < max and a positive spacing");
  VoxelGrid grid;
  grid.origin = min;
  grid.spacing = spacing;
  const Eigen::Vector3d size = (max - min) / spacing;
  grid.nx = static_cast<int>(std::ceil(size.x())) + 1;
  grid.ny = static_cast<int>(std::ceil(size.y())) + 1;
  grid.nz = static_cast<int>(std::ceil(size.z())) + 1;
  if (static_cast<double>(grid.nx) * grid.ny * grid.nz > 512.0 * 512 * 512)
    throw Error("voxel grid: over 512^3 samples; use a larger spacing");
  grid.values.resize(static_cast<size_t>(grid.nx) * grid.ny * grid.nz);
  for (int k = 0; k < grid.nz; ++k) {
    for (int j = 0; j < grid.ny; ++j) {
      for (int i = 0; i < grid.nx; ++i) {
        grid.values[(static_cast<size_t>(k) * grid.ny + j) * grid.nx + i] =
            static_cast<float>(field(min + spacing * Eigen::Vector3d(i, j, k)));
      }
    }
  }
  return grid;
}

namespace {

// The cube's corners in (i, j, k) offsets, and the six tetrahedra around the diagonal 0-7
// (Kuhn's triangulation: every tetrahedron is 0 -> one axis -> two axes -> 7).
constexpr int kCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0},
                               {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
constexpr int kTetrahedra[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7},
                                   {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};

}  // namespace

Mesh Polygonise(const VoxelGrid& grid, const PolygoniseOptions& options) {
  Mesh mesh;
  std::vector<Eigen::Vector3d> positions;
  std::unordered_map<uint64_t, int> edge_vertex;
  const auto index = [&](int i, int j, int k) {
    return (static_cast<uint64_t>(k) * grid.ny + j) * grid.nx + i;
  };
  const auto point = [&](uint64_t id) {
    const uint64_t i = id % grid.nx, j = (id / grid.nx) % grid.ny,
                   k = id / (static_cast<uint64_t>(grid.nx) * grid.ny);
    return Eigen::Vector3d(grid.origin +
                           grid.spacing * Eigen::Vector3d(double(i), double(j), double(k)));
  };
  const size_t total = grid.values.size();
  // The vertex where the surface crosses the segment between two samples, shared by every
  // tetrahedron that has that segment.
  auto crossing = [&](uint64_t a, uint64_t b) {
    if (a > b) std::swap(a, b);
    const uint64_t key = a * total + b;
    const auto it = edge_vertex.find(key);
    if (it != edge_vertex.end()) return it->second;
    const double va = grid.values[a] - options.iso, vb = grid.values[b] - options.iso;
    const double t = va / (va - vb);
    positions.push_back(point(a) + t * (point(b) - point(a)));
    const int id = static_cast<int>(positions.size()) - 1;
    edge_vertex.emplace(key, id);
    return id;
  };
  std::vector<std::array<int, 3>> triangles;
  auto emit = [&](int a, int b, int c, const Eigen::Vector3d& toward_outside) {
    const Eigen::Vector3d n = (positions[b] - positions[a]).cross(positions[c] - positions[a]);
    if (n.dot(toward_outside) < 0) std::swap(b, c);
    triangles.push_back({a, b, c});
  };
  for (int k = 0; k + 1 < grid.nz; ++k) {
    for (int j = 0; j + 1 < grid.ny; ++j) {
      for (int i = 0; i + 1 < grid.nx; ++i) {
        uint64_t corner[8];
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          corner[c] = index(i + kCorner[c][0], j + kCorner[c][1], k + kCorner[c][2]);
          inside += grid.values[corner[c]] < options.iso;
        }
        if (inside == 0 || inside == 8) continue;  // most cubes: the surface is elsewhere
        for (const auto& tet : kTetrahedra) {
          // Inside: below the iso value (a sample exactly at it counts as outside, so that no
          // vertex sits on a sample and every triangle has area).
          uint64_t in_ids[4], out_ids[4];
          size_t ins = 0, outs = 0;
          for (int c : tet) {
            if (grid.values[corner[c]] < options.iso) {
              in_ids[ins++] = corner[c];
            } else {
              out_ids[outs++] = corner[c];
            }
          }
          if (ins == 0 || outs == 0) continue;
          const std::span<const uint64_t> in(in_ids, ins), out(out_ids, outs);
          Eigen::Vector3d centre_in = Eigen::Vector3d::Zero(), centre_out = centre_in;
          for (uint64_t v : in) centre_in += point(v) / in.size();
          for (uint64_t v : out) centre_out += point(v) / out.size();
          const Eigen::Vector3d outward = centre_out - centre_in;
          if (in.size() == 1 || out.size() == 1) {
            const uint64_t apex = in.size() == 1 ? in[0] : out[0];
            const std::span<const uint64_t> rest = in.size() == 1 ? out : in;
            emit(crossing(apex, rest[0]), crossing(apex, rest[1]), crossing(apex, rest[2]),
                 outward);
          } else {
            // Two in, two out: the quad a0-b0, a0-b1, a1-b1, a1-b0.
            const int q0 = crossing(in[0], out[0]), q1 = crossing(in[0], out[1]),
                      q2 = crossing(in[1], out[1]), q3 = crossing(in[1], out[0]);
            emit(q0, q1, q2, outward);
            emit(q0, q2, q3, outward);
          }
        }
      }
    }
  }
  if (options.refine != nullptr) {
    for (Eigen::Vector3d& p : positions) {
      for (int s = 0; s < options.refine_steps; ++s) {
        const double f = (*options.refine)(p)-options.iso;
        const Eigen::Vector3d g = ImplicitGradient(*options.refine, p, 1e-4 * grid.spacing);
        if (g.squaredNorm() < 1e-20 || std::abs(f) < 1e-12) break;
        p -= f * g / g.squaredNorm();
      }
    }
  }
  mesh.positions.resize(static_cast<Eigen::Index>(positions.size()), 3);
  for (size_t v = 0; v < positions.size(); ++v)
    mesh.positions.row(v) = positions[v].cast<float>().transpose();
  for (const auto& t : triangles) mesh.AddFace({t[0], t[1], t[2]});
  return mesh;
}

}  // namespace facies
