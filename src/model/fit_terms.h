// What the least-squares surface fits share: the samples (a mesh part's vertices at their UVs)
// and the smoothness term on a control net. Used by FitNurbs and RefineFit.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "facies/core/mesh.h"

namespace facies::internal {

// The vertices of `part` (all when empty) that have a UV, each with the UV of the first corner
// that uses it.
struct UvSamples {
  std::vector<int32_t> vertices;
  std::vector<Vec2f> uvs;
};
UvSamples SamplesWithUvs(const Mesh& mesh, const std::string& part);

// Adds lambda times the squared second differences of a count_u x count_v net (u-major), in u
// and in v, to the normal equations.
void AddSecondDifferences(int count_u, int count_v, double lambda, Eigen::MatrixXd* normal);

}  // namespace facies::internal
