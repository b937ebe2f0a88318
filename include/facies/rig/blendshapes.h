// Blendshapes from a rig: each named configuration posed at full weight, stored as a morph
// target (posed - rest), the form engines play back by linear blending.
#pragma once

#include <string>
#include <vector>

#include "facies/core/mesh.h"
#include "facies/rig/rig.h"

namespace facies {

enum class BlendshapeSet {
  kArkit,        // the 52 ARKit shapes, in ARKit's order and spelling
  kActionUnits,  // one target per action unit: "AU1", "AU2", ...
  kParams,       // one target per rig parameter at its maximum (and "<name>_min" below 0)
};
const char* ToString(BlendshapeSet set);
BlendshapeSet BlendshapeSetFromString(const std::string& name);

// The rig's rest mesh with one morph target per shape of the set. Linear blending of the
// targets is exact for one shape at a time; the rig's rotations (jaw, lids, eyes) become
// straight-line paths when shapes are blended or weighted below 1.
Mesh MakeBlendshapes(const Rig& rig, BlendshapeSet set);

}  // namespace facies
