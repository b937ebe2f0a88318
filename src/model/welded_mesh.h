// A mesh from surface samples and faces over them: samples that coincide (a closed surface's
// seam, a sphere's poles) become one vertex, faces that collapse lose their repeated corners
// or vanish, and each corner keeps its sample's UV. Shared by the uniform and the adaptive
// tessellations.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "facies/core/mesh.h"

namespace facies::internal {

Mesh WeldedMesh(const std::vector<Eigen::Vector3d>& samples, const std::vector<Vec2f>& uvs,
                const std::vector<std::vector<int>>& faces);

}  // namespace facies::internal
