// Takes made from an animation on a rig, as a capture system would record them: markers or a
// face tracker's 2D landmarks, with noise, lost samples and head motion. For testing a capture
// pipeline (facies markers, the solve's round-trip tests) where the truth is known.
#pragma once

#include <cstdint>
#include <vector>

#include "facies/anim/animation.h"
#include "facies/mocap/head_pose.h"
#include "facies/mocap/landmark_take.h"
#include "facies/mocap/marker_set.h"
#include "facies/mocap/marker_take.h"
#include "facies/mocap/tracking_camera.h"
#include "facies/rig/rig.h"

namespace facies {

struct SyntheticTakeOptions {
  double rate = 120.0;   // frames per second
  double noise = 0.5;    // standard deviation: mm (markers) or pixels (landmarks)
  double dropout = 0.0;  // fraction of samples lost at random
  // Markers lost together for a stretch of time (occluded): names, and when.
  std::vector<std::string> occluded;
  double occluded_from = 0.0, occluded_to = 0.0;  // seconds
  // The head's motion on top of the animation's: a slow turn (degrees, yaw and pitch) and a
  // sway (mm), as an actor moves.
  double head_turn_deg = 0.0;
  double head_sway_mm = 0.0;
  uint64_t seed = 1;
};

// The marker set's markers over the animation, in mm, in the rig's rest frame moved by the
// head's motion; a marker sits its height above the skin along the rest normal. `poses` (may
// be null) gets each frame's head pose, world_from_rig in mm.
MarkerTake SampleMarkerTake(const Animation& animation, const Rig& rig, const MarkerSet& set,
                            const SyntheticTakeOptions& options,
                            std::vector<RigidPose>* poses = nullptr);

// The rig's 68 landmarks over the animation as `camera` sees them, the head `distance` (mesh
// units) in front of it facing it. `poses` (may be null) gets camera_from_rig per frame.
LandmarkTake SampleLandmarkTake(const Animation& animation, const Rig& rig,
                                const TrackingCamera& camera, double distance,
                                const SyntheticTakeOptions& options,
                                std::vector<RigidPose>* poses = nullptr);

// The rotation that shows the rig's front to a camera (the rig's +y up is the image's up, its
// +z toward the camera).
Eigen::Matrix3d FacingCamera();

}  // namespace facies
