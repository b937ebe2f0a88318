#include "welded_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace facies::internal {

Mesh WeldedMesh(const std::vector<Eigen::Vector3d>& samples, const std::vector<Vec2f>& uvs,
                const std::vector<std::vector<int>>& faces) {
  double extent = 0.0;
  for (const Eigen::Vector3d& s : samples) extent = std::max(extent, s.cwiseAbs().maxCoeff());
  // Samples that coincide to 1e-9 of the surface's extent, by rounding to a grid.
  const double cell = 1e-9 * std::max(extent, 1e-300);
  std::map<std::array<long long, 3>, int> index_of;
  std::vector<int> vertex(samples.size());
  std::vector<Eigen::Vector3f> positions;
  for (size_t k = 0; k < samples.size(); ++k) {
    const std::array<long long, 3> key = {std::llround(samples[k].x() / cell),
                                          std::llround(samples[k].y() / cell),
                                          std::llround(samples[k].z() / cell)};
    const auto [it, added] = index_of.emplace(key, static_cast<int>(positions.size()));
    if (added) positions.push_back(samples[k].cast<float>());
    vertex[k] = it->second;
  }
  Mesh mesh;
  mesh.positions.resize(static_cast<Eigen::Index>(positions.size()), 3);
  for (size_t k = 0; k < positions.size(); ++k) mesh.positions.row(k) = positions[k].transpose();
  mesh.uvs.resize(static_cast<Eigen::Index>(uvs.size()), 2);
  for (size_t k = 0; k < uvs.size(); ++k) mesh.uvs.row(k) = uvs[k].transpose();
  for (const std::vector<int>& corners : faces) {
    std::vector<int32_t> face, uv;
    for (int c : corners) {
      if (std::find(face.begin(), face.end(), vertex[c]) != face.end()) continue;
      face.push_back(vertex[c]);
      uv.push_back(c);
    }
    if (face.size() < 3) continue;
    mesh.AddFace(face);
    mesh.corner_uvs.insert(mesh.corner_uvs.end(), uv.begin(), uv.end());
  }
  mesh.Validate("tessellation");
  return mesh;
}

}  // namespace facies::internal
