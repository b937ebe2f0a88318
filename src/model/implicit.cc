#include "facies/model/implicit.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "facies/core/error.h"
#include "facies/core/limits.h"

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
  return [field = std::move(field), local_from_world](const Eigen::Vector3d& p) {
    return field((local_from_world * p.homogeneous()).head<3>());
  };
}

ImplicitField Union(ImplicitField a, ImplicitField b) {
  return [a = std::move(a), b = std::move(b)](const Eigen::Vector3d& p) {
    return std::min(a(p), b(p));
  };
}

ImplicitField Intersection(ImplicitField a, ImplicitField b) {
  return [a = std::move(a), b = std::move(b)](const Eigen::Vector3d& p) {
    return std::max(a(p), b(p));
  };
}

ImplicitField Difference(ImplicitField a, ImplicitField b) {
  return [a = std::move(a), b = std::move(b)](const Eigen::Vector3d& p) {
    return std::max(a(p), -b(p));
  };
}

ImplicitField SmoothUnion(ImplicitField a, ImplicitField b, double radius) {
  return [a = std::move(a), b = std::move(b), radius](const Eigen::Vector3d& p) {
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

Eigen::Vector3i GridCounts(const Eigen::Vector3d& extent, int extra, const std::string& what,
                           int64_t max_samples) {
  const Eigen::Vector3d counts = extent.array().ceil() + extra;
  const double samples = counts.prod();
  if (counts.allFinite() && counts.minCoeff() >= 1 && samples <= static_cast<double>(max_samples))
    return counts.cast<int>();
  const double gib = samples * sizeof(float) / (1024.0 * 1024 * 1024);
  char text[240];
  std::snprintf(text, sizeof text,
                gib < 1e5 ? "%s: %.4g x %.4g x %.4g samples would need %.1f GiB; at most %lld "
                            "samples%s: use a larger spacing"
                          : "%s: %.4g x %.4g x %.4g samples would need %.3g GiB; at most %lld "
                            "samples%s: use a larger spacing",
                what.c_str(), counts.x(), counts.y(), counts.z(), gib,
                static_cast<long long>(max_samples),
                max_samples == limits::kMaxGridSamples ? " (512^3)" : "");
  throw Error(text);
}

VoxelGrid SampleField(const ImplicitField& field, const Eigen::Vector3d& min,
                      const Eigen::Vector3d& max, double spacing, int64_t max_samples) {
  if (!(spacing > 0) || !std::isfinite(spacing) || !((max - min).minCoeff() > 0) ||
      !min.allFinite() || !max.allFinite())
    throw Error("voxel grid: expected finite min < max and a positive spacing");
  VoxelGrid grid;
  grid.origin = min;
  grid.spacing = spacing;
  const Eigen::Vector3i counts = GridCounts((max - min) / spacing, 1, "voxel grid", max_samples);
  grid.nx = counts.x();
  grid.ny = counts.y();
  grid.nz = counts.z();
  grid.values.resize(static_cast<size_t>(grid.nx) * grid.ny * grid.nz);
  for (int k = 0; k < grid.nz; ++k) {
    for (int j = 0; j < grid.ny; ++j) {
      for (int i = 0; i < grid.nx; ++i) {
        const Eigen::Vector3d p = min + spacing * Eigen::Vector3d(i, j, k);
        const double value = field(p);
        if (std::isnan(value)) {
          throw Error("voxel grid: the field is NaN at (" + std::to_string(p.x()) + ", " +
                      std::to_string(p.y()) + ", " + std::to_string(p.z()) + ")");
        }
        grid.values[(static_cast<size_t>(k) * grid.ny + j) * grid.nx + i] =
            static_cast<float>(value);
      }
    }
  }
  return grid;
}

}  // namespace facies
