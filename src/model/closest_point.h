// The closest point of a triangle to a point, shared by the voxeliser and the distance query.
#pragma once

#include <Eigen/Core>

namespace facies::internal {

// Ericson, "Real-Time Collision Detection", 5.1.5.
Eigen::Vector3d ClosestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace facies::internal
