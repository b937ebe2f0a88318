// Math aliases used across facies (Eigen). Geometry is float, in the mesh's own units.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace facies {

using Vec2f = Eigen::Vector2f;
using Vec3f = Eigen::Vector3f;
using Vec3d = Eigen::Vector3d;
using Box3f = Eigen::AlignedBox3f;

// #V by 3 vertex positions (or per-vertex offsets), row-major so that xyz triples are
// contiguous, as GPUs and glTF buffers store them.
using Positions = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
// #T by 2 texture coordinates (u right, v up, OBJ convention).
using Uvs = Eigen::Matrix<float, Eigen::Dynamic, 2, Eigen::RowMajor>;
// #T by 3 vertex indices of triangles.
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

}  // namespace facies
