#include "facies/rig/rig_params.h"

namespace facies {

std::vector<RigParam> JawParams() {
  return {{std::string(kJawOpen), 0.0f, 1.0f},
          {std::string(kJawForward), 0.0f, 1.0f},
          {std::string(kJawSide), -1.0f, 1.0f}};
}

std::vector<RigParam> TongueParams() { return {{std::string(kTongueOut), 0.0f, 1.0f}}; }

std::vector<RigParam> EyeParams(std::string_view side) {
  const std::string s(side);
  return {{"eyelid_blink_" + s, 0.0f, 1.0f},
          {"eyelid_wide_" + s, 0.0f, 1.0f},
          {"eyelid_squint_" + s, 0.0f, 1.0f},
          {"eye_yaw_" + s, -1.0f, 1.0f},
          {"eye_pitch_" + s, -1.0f, 1.0f}};
}

std::vector<RigParam> HeadParams() {
  return {{"head_yaw", -1.0f, 1.0f}, {"head_pitch", -1.0f, 1.0f}, {"head_roll", -1.0f, 1.0f}};
}

}  // namespace facies
