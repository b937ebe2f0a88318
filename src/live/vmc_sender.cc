#include "vmc_sender.h"

#include <lo/lo.h>

#include <cmath>

#include "facies/core/error.h"

namespace facies::live_internal {

std::array<float, 4> VmcHeadRotation(float yaw, float pitch, float roll) {
  // q = qy(yaw) * qx(-pitch) * qz(roll)
  const double cy = std::cos(yaw / 2.0), sy = std::sin(yaw / 2.0);
  const double cp = std::cos(-pitch / 2.0), sp = std::sin(-pitch / 2.0);
  const double cr = std::cos(roll / 2.0), sr = std::sin(roll / 2.0);
  // qy * qx = (cy sp, sy cp, -sy sp, cy cp)   [x, y, z, w]
  const double ax = cy * sp, ay = sy * cp, az = -sy * sp, aw = cy * cp;
  // (a) * qz(roll), qz = (0, 0, sr, cr)
  const double x = ax * cr + ay * sr;
  const double y = ay * cr - ax * sr;
  const double z = az * cr + aw * sr;
  const double w = aw * cr - az * sr;
  return {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z),
          static_cast<float>(w)};
}

VmcSender::VmcSender(const Endpoint& to) {
  const std::string port = std::to_string(to.port);
  address_ = lo_address_new(to.host.c_str(), port.c_str());
  if (address_ == nullptr) {
    throw Error("OSC output " + to.host + ":" + port + ": liblo cannot make the address");
  }
}

VmcSender::~VmcSender() {
  if (address_ != nullptr) lo_address_free(static_cast<lo_address>(address_));
}

bool VmcSender::Send(const std::array<float, kLiveLinkValueCount>& values, double time) {
  const std::array<std::string_view, kLiveLinkValueCount>& names = LiveLinkValueNames();
  // LO_TT_IMMEDIATE spelled out: the macro is a C compound literal, not C++.
  lo_timetag immediate;
  immediate.sec = 0;
  immediate.frac = 1;
  lo_bundle bundle = lo_bundle_new(immediate);
  lo_message ok = lo_message_new();
  lo_message_add_int32(ok, 1);
  lo_bundle_add_message(bundle, "/VMC/Ext/OK", ok);
  lo_message t = lo_message_new();
  lo_message_add_float(t, static_cast<float>(time));
  lo_bundle_add_message(bundle, "/VMC/Ext/T", t);
  for (int i = 0; i < 52; ++i) {
    lo_message m = lo_message_new();
    lo_message_add_string(m, std::string(names[i]).c_str());
    lo_message_add_float(m, values[i]);
    lo_bundle_add_message(bundle, "/VMC/Ext/Blend/Val", m);
  }
  lo_bundle_add_message(bundle, "/VMC/Ext/Blend/Apply", lo_message_new());
  const std::array<float, 4> q = VmcHeadRotation(
      values[kLiveLinkHeadYaw], values[kLiveLinkHeadYaw + 1], values[kLiveLinkHeadYaw + 2]);
  lo_message head = lo_message_new();
  lo_message_add_string(head, "Head");
  for (float v : {0.0f, 0.0f, 0.0f, q[0], q[1], q[2], q[3]}) lo_message_add_float(head, v);
  lo_bundle_add_message(bundle, "/VMC/Ext/Bone/Pos", head);
  const int sent = lo_send_bundle(static_cast<lo_address>(address_), bundle);
  lo_bundle_free_recursive(bundle);
  return sent >= 0;
}

}  // namespace facies::live_internal
