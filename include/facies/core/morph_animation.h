// An animation of morph-target weights over time, as glTF stores it (a "weights" channel).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace facies {

enum class Interpolation { kStep, kLinear, kCubicSpline };
const char* ToString(Interpolation interpolation);  // glTF's names: STEP, LINEAR, CUBICSPLINE
// Throws facies::Error for an unknown name.
Interpolation InterpolationFromString(const std::string& name);

struct MorphAnimation {
  std::string name;
  Interpolation interpolation = Interpolation::kLinear;
  std::vector<float> times;  // #K key times in seconds, strictly increasing
  // #K by #targets weights; for kCubicSpline also the in and out tangents (same shape).
  Eigen::MatrixXf weights;
  Eigen::MatrixXf in_tangents;
  Eigen::MatrixXf out_tangents;

  bool operator==(const MorphAnimation&) const = default;
};

}  // namespace facies
