// A point of a rig, placed by a named landmark so that one rig fits any head.
#pragma once

#include <string>
#include <string_view>

#include "facies/core/types.h"

namespace facies {

// A landmark's position plus an offset in face-scale units, in the head's frame (+x the
// subject's left, +y up, +z forward).
struct RigPoint {
  std::string landmark;
  Vec3f offset = Vec3f::Zero();
  bool operator==(const RigPoint&) const = default;
};

// The mirror image of a name or landmark: "left" and "right" swapped ("" when it has neither).
std::string MirrorName(std::string_view name);
// A point's mirror image: the mirrored landmark (the same one on the midline), x flipped.
RigPoint MirrorPoint(const RigPoint& point);

}  // namespace facies
