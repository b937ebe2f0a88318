// Performance-driven animation in one call: a marker take (with its marker set) or a face
// tracker's landmark take (with its camera) becomes an animation of the rig's own parameters,
// frame by frame, warm-started from the previous frame, with a report per frame. The
// animation drives any head rigged with the same rig (its tracks are the rig's parameter
// names) and exports as every animation format does (ARKit curves included).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "facies/anim/animation.h"
#include "facies/mocap/actor_calibration.h"
#include "facies/mocap/landmark_take.h"
#include "facies/mocap/marker_solver.h"
#include "facies/mocap/marker_take.h"
#include "facies/mocap/take_filter.h"
#include "facies/mocap/tracking_camera.h"

namespace facies {

struct TakeSolveOptions {
  MarkerSolveOptions solve;
  ActorCalibrationOptions actor;
  // Low-pass cutoff for the measured trajectories before the solve (take_filter.h), Hz; 0:
  // none; negative: by the take, 10 Hz for markers and 6 Hz for a tracker's landmarks (noisier
  // a frame, and at video rates). Faces move below ~8 Hz; a bilabial closure lasts 70 ms or
  // more.
  double filter_hz = -1.0;
  // Gaps of at most this long are filled before filtering (take_filter.h) and their samples
  // weigh `filled_weight` in the solve; longer gaps weigh 0.
  double fill_gaps_s = 0.1;
  double filled_weight = 0.5;
  // The head's turn (relative to the neutral frame's) as the rig's head_yaw/pitch/roll tracks.
  bool head_tracks = true;
  // Inner lips within this of their rest gap touch, and are sealed (lip_contact.h); 0: left
  // as solved.
  double lip_contact_mm = 0.5;
  // Rigid markers further than this from the skull's fit are left out as slipped (mm).
  double rigid_outlier_mm = 3.0;
  // 2D: the weight of the jawline's 17 landmarks, which trackers put on the silhouette rather
  // than on fixed skin.
  double contour_weight = 0.5;
  // Called with (0, frames) first and (done, frames) after each frame; may be empty.
  std::function<void(int, int)> progress;
};

struct TakeFrame {
  double time = 0.0;
  FrameFit fit;       // the skin points' fit (mm, or pixels for 2D)
  std::string worst;  // the marker or landmark with the largest residual
  HeadPoseFit head;   // 3D: the rigid markers' fit (rms in mm); 2D: the solved pose
  Eigen::Vector3d head_angles_deg = Eigen::Vector3d::Zero();  // yaw, pitch, roll from neutral
  bool held = false;  // nothing measured: the previous frame's values stand
};

struct TakeSolution {
  Animation animation;  // a timeline of the rig's parameters at the take's rate
  std::vector<TakeFrame> frames;
  std::shared_ptr<const Rig> actor_rig;  // the rig on the actor's head (3D with calibration)
  MarkerActor actor;                     // 3D only
  double seconds = 0.0;
  // Medians and worst frames, in a few lines.
  std::string Summary() const;
  // One line per frame: time, RMS, worst point and its residual, head angles, points used.
  std::string FrameTable() const;
};

// Throws facies::Error for a take and set that share too few markers (CalibrateActor).
TakeSolution SolveMarkerTake(const MarkerTake& take, const Rig& rig, const MarkerSet& set,
                             const TakeSolveOptions& options = {},
                             const MorphableHead* model = nullptr);
// The rig's head needs its 68 landmarks (Multi-PIE order, as the tracker's). The neutral
// frame (options.actor.neutral_frame, or none) fixes each landmark's offset from where the
// tracker puts it on this actor. Gaze from the take when it has OpenFace's angles.
TakeSolution SolveLandmarkTake(const LandmarkTake& take, const Rig& rig,
                               const TrackingCamera& camera, const TakeSolveOptions& options = {});

}  // namespace facies
