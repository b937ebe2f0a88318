// OSC in the VMC protocol (private to live): a performer's frame as VMC marionettes (VSeeFace,
// VNyan, Warudo, ...) read it, sent with liblo.
#pragma once

#include <array>
#include <string>

#include "facies/live/endpoint.h"
#include "facies/live/livelink_packet.h"

namespace facies::live_internal {

class VmcSender {
 public:
  // Throws facies::Error naming the endpoint when liblo cannot make the address.
  explicit VmcSender(const Endpoint& to);
  ~VmcSender();
  VmcSender(const VmcSender&) = delete;
  VmcSender& operator=(const VmcSender&) = delete;
  // One bundle: /VMC/Ext/Blend/Val (name, weight) for each ARKit shape (Perfect Sync names,
  // "EyeBlinkLeft" ...), /VMC/Ext/Blend/Apply, /VMC/Ext/Bone/Pos for "Head" (position 0, the
  // rotation as a quaternion in Unity's axes) and /VMC/Ext/T (the time, s). False when the
  // system refused it.
  bool Send(const std::array<float, kLiveLinkValueCount>& values, double time);

 private:
  void* address_ = nullptr;  // lo_address
};

// Head yaw, pitch, roll (radians; yaw toward the subject's left, pitch up, roll toward the left
// shoulder) as a unit quaternion x, y, z, w in Unity's left-handed axes (Y up, Z forward from the
// avatar): yaw about Y, pitch about -X, roll about Z, applied roll, pitch, yaw (Unity's order).
std::array<float, 4> VmcHeadRotation(float yaw, float pitch, float roll);

}  // namespace facies::live_internal
