// A timeline of a rig's parameters from their values frame by frame (private to mocap): what a
// solve and a retargeting produce.
#pragma once

#include <vector>

#include "facies/anim/timeline.h"
#include "facies/rig/rig.h"

namespace facies::internal {

// One layer ("mocap"), a track for every parameter that moves, a linear key per frame at
// `fps`; the timeline's fps is `fps` (within limits) and its duration the last frame's time.
Timeline FrameTimeline(const Rig& rig, const std::vector<std::vector<float>>& values, double fps);

}  // namespace facies::internal
