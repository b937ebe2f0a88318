// The actor of a marker take as the solve sees them: the take's markers matched to the marker
// set, and (from a neutral frame) a personal head fitted to the actor's markers, so that the
// solve measures the actor's motion and not their shape: the morphable identity and a smooth
// correction through every marker (model/face_fit.h) on the built-in head's topology, the
// correction alone on any other head. The rig is fitted to the personal head.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "facies/mocap/head_pose.h"
#include "facies/mocap/marker_set.h"
#include "facies/mocap/marker_solver.h"
#include "facies/mocap/marker_take.h"
#include "facies/model/morphable_head.h"
#include "facies/rig/rig.h"

namespace facies {

struct ActorCalibrationOptions {
  int neutral_frame = 0;  // the take's frame (from 0) the actor holds a neutral face in; -1: none
  double neutral_seconds = 0.2;  // how long they hold it from there (averaged; at least a frame)
  // Fit the morphable identity when the rig's head has its topology (else the correction only).
  bool identity = true;
  double regularization = 0.003;  // FaceFitOptions::regularization
};

struct MarkerActor {
  std::shared_ptr<const Rig> rig;    // the input rig's spec on the actor's head
  double units_per_take_unit = 1.0;  // take positions times this are in the rig's units
  // The markers of the set that the take has, by kind: index into the take's labels, and
  // where each is on the actor's head (the rigid ones as points in the rig's frame, the skin
  // ones as solve points).
  std::vector<int> rigid_columns, skin_columns;
  std::vector<std::string> rigid_names, skin_names;
  std::vector<Eigen::Vector3d> rigid_points;
  std::vector<SolvePoint> skin_points;
  std::vector<std::string> unused;      // labels of the take that the set does not place
  std::vector<std::string> never_seen;  // labels of the set that the take never sees
  // At the neutral frame: marker RMS (mm) on the input head after a rigid alignment, and on
  // the personal head; whether the identity was fitted.
  double rms_before_mm = 0.0, rms_after_mm = 0.0;
  bool identity_fitted = false;
  bool calibrated = false;
};

// Throws facies::Error when the take and the set share fewer than 3 rigid markers or no skin
// marker, or the neutral frame is out of range or has fewer than 3 rigid markers.
MarkerActor CalibrateActor(const Rig& rig, const MarkerSet& set, const MarkerTake& take,
                           const ActorCalibrationOptions& options,
                           const MorphableHead* model = nullptr);

}  // namespace facies
