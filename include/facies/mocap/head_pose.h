// The head's rigid motion in a take, from the markers that move with the skull only: a weighted
// least-squares rotation and translation (Kabsch 1976; Umeyama 1991, without scale), robust to
// a lost or slipped marker.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace facies {

// world = rotation * model + translation.
struct RigidPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d Apply(const Eigen::Vector3d& model) const {
    return rotation * model + translation;
  }
  Eigen::Vector3d Invert(const Eigen::Vector3d& world) const {
    return rotation.transpose() * (world - translation);
  }
};

struct HeadPoseFit {
  RigidPose pose;
  bool ok = false;    // false: fewer than 3 usable markers, or all on a line
  int used = 0;       // markers in the final fit
  double rms = 0.0;   // of the used markers, in the points' units
  int rejected = -1;  // the marker left out as an outlier, or -1
};

// The pose taking model[i] to measured[i] for the markers whose two points are finite.
// With 4 or more, a marker whose residual exceeds `outlier` (points' units) and three times
// the median is left out once and the pose refitted (a slipped or mislabelled marker).
HeadPoseFit FitHeadPose(const std::vector<Eigen::Vector3d>& model,
                        const std::vector<Eigen::Vector3d>& measured, double outlier);

}  // namespace facies
