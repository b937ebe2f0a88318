// The parameter table of a rig: every stage declares its parameters (names and ranges) and
// the Rig lays them out one stage after another, so the table is data in one place.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace facies {

// Values of a rig's parameters, in the order of Rig::params().
struct RigParams {
  std::vector<float> values;
};

// One parameter: a muscle's contraction or a jaw motion, with its range. Every parameter rests
// at 0 (Rig::Neutral): 0 is each stage's rest pose.
struct RigParam {
  std::string name;
  float min = 0.0f;
  float max = 1.0f;
};

// Where one stage's parameters lie in Rig::params(): [first, first + count).
struct RigParamRange {
  std::string stage;  // "muscles", "jaw", "tongue", "eye_left", "eye_right", "head", "direct"
  int first = 0;
  int count = 0;
};

// The parameters every rig has after its muscles (each stage's reach at +-1 is in the rig
// spec: JawSpec, TongueSpec, EyesSpec, HeadSpec): the jaw (open 0..1, forward 0..1, side -1..1
// toward the subject's right .. left), the tongue (0..1), then for each eye (<side> is left,
// then right; the subject's own) eyelid_blink_<side>, eyelid_wide_<side>,
// eyelid_squint_<side> (0..1), eye_yaw_<side> (-1..1, toward the subject's left) and
// eye_pitch_<side> (-1..1, up); last the head: head_yaw (-1..1, toward the subject's left),
// head_pitch (-1..1, up) and head_roll (-1..1, toward the subject's left shoulder), a rigid turn
// about the neck that fades down the neck; after them the spec's direct parameters
// (RigSpec::direct), in file order.
inline constexpr std::string_view kJawOpen = "jaw_open";
inline constexpr std::string_view kJawForward = "jaw_forward";
inline constexpr std::string_view kJawSide = "jaw_side";
inline constexpr std::string_view kTongueOut = "tongue_out";

// The layouts of the fixed stages, in the order the stage reads them.
std::vector<RigParam> JawParams();
std::vector<RigParam> TongueParams();
std::vector<RigParam> EyeParams(std::string_view side);  // "left" or "right"
std::vector<RigParam> HeadParams();

}  // namespace facies
