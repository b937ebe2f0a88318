// The per-frame solve of performance-driven animation: the rig parameters (muscles, jaw, lids,
// direct parameters) whose deformation best explains measured skin points, in 3D (markers,
// the head's motion removed) or in 2D (a face tracker's landmarks through a camera, with the
// head's pose solved too). A bounded nonlinear least-squares problem, solved by projected
// Gauss-Newton (Bertsekas 1982's projected Newton step on the active set, with a line search)
// on a rig restricted to the measured points' vertices (Rig::Restrict): the Jacobian is finite
// differences of the rig itself, so every stage and combine mode is solved exactly as it
// deforms. Temporal smoothness and a sparsity prior regularise it; missing points have weight
// 0, never a position of zero.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "facies/core/camera.h"
#include "facies/mocap/head_pose.h"
#include "facies/rig/rig.h"

namespace facies {

// A point of the skin that is measured: the rig's vertices and weights (summing to 1), plus a
// constant offset in the rig's frame (a marker's height above the skin).
struct SolvePoint {
  std::vector<int32_t> vertices;
  std::vector<float> weights;
  Vec3f offset = Vec3f::Zero();
};

struct MarkerSolveOptions {
  double noise_mm = 0.5;  // a 3D point's measurement noise (its residual's unit)
  double noise_px = 1.0;  // a 2D point's
  // The priors weigh a parameter by the face motion it makes (its RMS over the face area across
  // its range, in the residuals' noise units): smoothness is the weight of the squared face
  // motion of a parameter's change from the previous frame, against one point's squared
  // residual; larger is smoother and slower to follow.
  double smoothness = 0.5;
  // The weight of the face motion a parameter makes at its value (an L1 prior: muscles that are
  // not needed stay at rest, so that similar muscles do not share a motion).
  double sparsity = 1.0;
  int iterations = 6;  // Gauss-Newton iterations per frame at most
  // Parameters never solved (besides the head's, which the pose carries): names, or a prefix
  // ending in '*' ("eye_yaw_*"). The default leaves the gaze, which skin points hardly see.
  std::vector<std::string> fixed = {"eye_yaw_*", "eye_pitch_*"};
  void Check() const;  // throws facies::Error naming the field
};

// How one frame's solve went.
struct FrameFit {
  double rms = 0.0;  // of the used points: mm (3D) or pixels (2D)
  int worst = -1;    // the point with the largest residual, or -1
  double worst_residual = 0.0;
  int used = 0;  // points with a weight
  int iterations = 0;
};

class PointSolver {
 public:
  // Keeps a reference to `rig`, which must outlive the solver. Parameters that move none of
  // the points (by more than 1e-4 of the face's scale at either end of their range) are left
  // at rest. Throws facies::Error for a point outside the rig's mesh.
  PointSolver(const Rig& rig, std::vector<SolvePoint> points, const MarkerSolveOptions& options);

  int NumPoints() const { return static_cast<int>(points_.size()); }
  // The indices (into rig.params()) of the parameters solved.
  const std::vector<int>& solved() const { return solved_; }
  // The points' positions for `params`, in the rig's frame: 3 by NumPoints.
  Eigen::Matrix3Xd Points(const RigParams& params);

  // Targets (3 by NumPoints, mesh units), a weight per point (0: missing). `params` holds the
  // previous frame's values (the warm start and the smoothness prior) and receives the
  // solution. Without `pose` the targets are in the rig's frame; with it they are in the
  // world's, and the head's pose (world_from_rig, warm-started from its value) is solved with
  // the parameters, held by the rigid points (rigid_model in the rig's frame, rigid_seen in
  // the world's; NaN where lost) as well as by the skin.
  FrameFit Solve3d(const Eigen::Matrix3Xd& targets, const std::vector<double>& weights,
                   RigParams* params, RigidPose* pose = nullptr,
                   const std::vector<Eigen::Vector3d>& rigid_model = {},
                   const std::vector<Eigen::Vector3d>& rigid_seen = {});
  // Pixels (2 by NumPoints) of the points seen by `camera` (its intrinsics and distortion; its
  // pose is ignored: `pose` is the head's camera_from_rig, solved with the parameters and
  // warm-started from its value).
  FrameFit Solve2d(const Camera& camera, const Eigen::Matrix2Xd& pixels,
                   const std::vector<double>& weights, RigidPose* pose, RigParams* params);

 private:
  struct Problem;
  FrameFit Solve(Problem& problem, RigParams* params, RigidPose* pose);
  // Points() into `out`, which the solve's loop reuses (one per finite-difference column).
  void PointsInto(const RigParams& params, Eigen::Matrix3Xd* out);
  const Rig& rig_;
  Rig restricted_;
  std::vector<SolvePoint> points_;  // vertices renumbered into restricted_
  MarkerSolveOptions options_;
  std::vector<int> solved_;
  std::vector<double> reach_mm_;  // per solved parameter: the face motion it makes (RMS, mm)
  double mm_per_unit_ = 10.0;
  Positions scratch_;
  Eigen::Matrix3Xd points_scratch_, base_scratch_;
};

}  // namespace facies
