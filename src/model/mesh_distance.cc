#include "facies/model/mesh_distance.h"

#include <algorithm>
#include <cmath>

#include "closest_point.h"
#include "facies/core/error.h"
#include "facies/core/triangulation.h"

namespace facies {

MeshDistance::MeshDistance(const Mesh& mesh, double cell) : cell_(cell) {
  if (!(cell > 0)) throw Error("mesh distance: the cell size must be positive");
  if (mesh.NumFaces() == 0) throw Error("mesh distance: the mesh has no faces");
  const TriangulatedMesh t = Triangulate(mesh);
  const Eigen::Index n = t.triangles.rows();
  corners_.resize(3 * n);
  for (Eigen::Index r = 0; r < n; ++r) {
    for (int c = 0; c < 3; ++c)
      corners_[3 * r + c] = mesh.positions.row(t.triangles(r, c)).cast<double>().transpose();
  }
  const Eigen::Vector3d lo = mesh.positions.colwise().minCoeff().cast<double>().transpose();
  const Eigen::Vector3d hi = mesh.positions.colwise().maxCoeff().cast<double>().transpose();
  origin_ = lo;
  count_ = ((hi - lo) / cell_).array().floor().cast<int>() + 1;
  if (static_cast<double>(count_.x()) * count_.y() * count_.z() > 1e8)
    throw Error("mesh distance: over 10^8 cells; use a larger cell");
  const size_t cells = static_cast<size_t>(count_.x()) * count_.y() * count_.z();
  auto range = [&](Eigen::Index r) {
    const Eigen::Vector3d a = corners_[3 * r], b = corners_[3 * r + 1], c = corners_[3 * r + 2];
    const Eigen::Vector3i from =
        ((a.cwiseMin(b).cwiseMin(c) - origin_) / cell_).array().floor().cast<int>();
    const Eigen::Vector3i to =
        ((a.cwiseMax(b).cwiseMax(c) - origin_) / cell_).array().floor().cast<int>();
    return std::pair<Eigen::Vector3i, Eigen::Vector3i>(
        from.cwiseMax(0), to.cwiseMin(count_ - Eigen::Vector3i::Ones()));
  };
  auto index = [&](int i, int j, int k) {
    return (static_cast<size_t>(k) * count_.y() + j) * count_.x() + i;
  };
  // Counting sort of (cell, triangle) pairs.
  first_.assign(cells + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int32_t> fill;
    if (pass == 1) {
      for (size_t c = 0; c < cells; ++c) first_[c + 1] += first_[c];
      triangles_.resize(first_[cells]);
      fill.assign(first_.begin(), first_.end() - 1);
    }
    for (Eigen::Index r = 0; r < n; ++r) {
      const auto [from, to] = range(r);
      for (int k = from.z(); k <= to.z(); ++k) {
        for (int j = from.y(); j <= to.y(); ++j) {
          for (int i = from.x(); i <= to.x(); ++i) {
            if (pass == 0) {
              ++first_[index(i, j, k) + 1];
            } else {
              triangles_[fill[index(i, j, k)]++] = static_cast<int32_t>(r);
            }
          }
        }
      }
    }
  }
}

std::optional<Eigen::Vector3d> MeshDistance::Closest(const Eigen::Vector3d& p, double reach) const {
  const Eigen::Vector3i from =
      ((p.array() - reach - origin_.array()) / cell_).floor().cast<int>().matrix().cwiseMax(0);
  const Eigen::Vector3i to = ((p.array() + reach - origin_.array()) / cell_)
                                 .floor()
                                 .cast<int>()
                                 .matrix()
                                 .cwiseMin(count_ - Eigen::Vector3i::Ones());
  double best = reach * reach;
  std::optional<Eigen::Vector3d> closest;
  for (int k = from.z(); k <= to.z(); ++k) {
    for (int j = from.y(); j <= to.y(); ++j) {
      for (int i = from.x(); i <= to.x(); ++i) {
        const size_t c = (static_cast<size_t>(k) * count_.y() + j) * count_.x() + i;
        for (int32_t n = first_[c]; n < first_[c + 1]; ++n) {
          const int32_t r = triangles_[n];
          const Eigen::Vector3d q = internal::ClosestOnTriangle(
              p, corners_[3 * r], corners_[3 * r + 1], corners_[3 * r + 2]);
          const double d = (q - p).squaredNorm();
          if (d <= best) best = d, closest = q;
        }
      }
    }
  }
  return closest;
}

double MeshDistance::Distance(const Eigen::Vector3d& p, double reach) const {
  const std::optional<Eigen::Vector3d> q = Closest(p, reach);
  return q ? (*q - p).norm() : reach;
}

double OneSidedHausdorff(const Mesh& from, const MeshDistance& to, double reach) {
  const TriangulatedMesh t = Triangulate(from);
  auto at = [&](Eigen::Index r, int c) {
    return Eigen::Vector3d(from.positions.row(t.triangles(r, c)).cast<double>().transpose());
  };
  double worst = 0.0;
  for (int v = 0; v < from.NumVertices(); ++v)
    worst = std::max(worst, to.Distance(from.positions.row(v).cast<double>().transpose(), reach));
  for (Eigen::Index r = 0; r < t.triangles.rows(); ++r) {
    const Eigen::Vector3d a = at(r, 0), b = at(r, 1), c = at(r, 2);
    for (const Eigen::Vector3d& p :
         {Eigen::Vector3d((a + b + c) / 3.0), Eigen::Vector3d((a + b) / 2.0),
          Eigen::Vector3d((b + c) / 2.0), Eigen::Vector3d((c + a) / 2.0)})
      worst = std::max(worst, to.Distance(p, reach));
  }
  return worst;
}

}  // namespace facies
