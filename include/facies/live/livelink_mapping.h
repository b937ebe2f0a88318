// Between a rig's parameters and Live Link Face's 61 values: the face as ARKit weights (the ARKit
// retargeting, anim/arkit_retarget.h) and the head's and eyes' turns as angles.
#pragma once

#include <array>

#include "facies/anim/arkit_retarget.h"
#include "facies/live/livelink_packet.h"
#include "facies/rig/rig.h"

namespace facies {

// Precomputes the retargeter and where the head and eye parameters are. Keeps a pointer to the
// rig, which must outlive it.
class LiveLinkMapping {
 public:
  explicit LiveLinkMapping(const Rig& rig);
  // The 61 values of a pose: ARKit weights fitted to the face without the head's turn
  // (ArkitRetargeter::Fit), head_yaw/pitch/roll and eye_yaw/pitch_<side> times the rig's reach
  // (HeadSpec, EyesSpec) in radians; the eyes' roll is 0 (the rig's eyes do not roll). Allocates
  // nothing once `scratch_` has grown.
  void ToValues(const RigParams& params, std::array<float, kLiveLinkValueCount>* values);
  // The pose for 61 values (the inverse): the parameters the ARKit weights give
  // (ArkitRetargeter::Apply), with the head and eye angles divided by the reach, all clamped to
  // their ranges. Live Link input of any face drives any facies head this way.
  void ToParams(const std::array<float, kLiveLinkValueCount>& values, RigParams* params) const;

 private:
  const Rig* rig_;
  ArkitRetargeter retargeter_;
  // Indices into the rig's parameters (-1 where the rig lacks one) and the reach in radians at
  // parameter 1: head yaw, pitch, roll; left eye yaw, pitch; right eye yaw, pitch.
  std::array<int, 7> index_{};
  std::array<float, 7> reach_{};
  RigParams scratch_;
  std::array<float, 52> weights_{};
};

}  // namespace facies
