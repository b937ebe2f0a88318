#include "fit_terms.h"

#include <cmath>

namespace facies::internal {

UvSamples SamplesWithUvs(const Mesh& mesh, const std::string& part) {
  std::vector<Vec2f> uv(mesh.NumVertices(), Vec2f(NAN, NAN));
  for (int c = 0; c < mesh.NumCorners(); ++c) {
    const int v = mesh.corner_vertices[c];
    if (std::isnan(uv[v].x())) uv[v] = mesh.CornerUv(c);
  }
  UvSamples out;
  auto add = [&](int32_t v) {
    if (std::isnan(uv[v].x())) return;
    out.vertices.push_back(v);
    out.uvs.push_back(uv[v]);
  };
  if (part.empty()) {
    for (int v = 0; v < mesh.NumVertices(); ++v) add(v);
  } else {
    for (int32_t v : mesh.GetPart(part).vertices) add(v);
  }
  return out;
}

void AddSecondDifferences(int count_u, int count_v, double lambda, Eigen::MatrixXd* normal) {
  auto penalise = [&](int a, int b, int c) {  // (P_a - 2 P_b + P_c)^2
    const int idx[3] = {a, b, c};
    const double w[3] = {1.0, -2.0, 1.0};
    for (int x = 0; x < 3; ++x) {
      for (int y = 0; y < 3; ++y) (*normal)(idx[x], idx[y]) += lambda * w[x] * w[y];
    }
  };
  for (int i = 0; i < count_u; ++i) {
    for (int j = 0; j < count_v; ++j) {
      if (i + 2 < count_u) penalise(i * count_v + j, (i + 1) * count_v + j, (i + 2) * count_v + j);
      if (j + 2 < count_v) penalise(i * count_v + j, i * count_v + j + 1, i * count_v + j + 2);
    }
  }
}

}  // namespace facies::internal
