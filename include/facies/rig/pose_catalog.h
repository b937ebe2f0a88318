// The poses a rig shows by name, in the catalogues people browse a rig by: FACS action units,
// emotions, ARKit's 52 shapes, visemes and the rig's own parameters at their limits. What
// `facies sheet` renders, and what a studio's pickers list.
#pragma once

#include <string>
#include <vector>

#include "facies/rig/rig.h"

namespace facies {

enum class PoseCatalog { kActionUnits, kEmotions, kArkit, kVisemes, kParams };

struct NamedPose {
  std::string label;  // "AU12", "happiness", "jawOpen", "PP", "jaw_open +"
  RigParams params;
};

// The pose of each named item at full intensity, in the order given; `names` empty: the whole
// catalogue. Action units are written as numbers ("12", "L12"). For kParams a name may be a
// group of the rig ("mouth"), and each parameter shows at its maximum and, when it goes below
// zero, at its minimum too ("name +", "name -"). Throws facies::Error naming an unknown item
// (with close matches where there are some).
std::vector<NamedPose> CatalogPoses(const Rig& rig, PoseCatalog catalog,
                                    const std::vector<std::string>& names = {});

}  // namespace facies
