// Parke's conformation parameters on a head with the 68 landmarks: each changes who the face
// is by a smooth regional deformation (a scale or translation of one region, faded out with
// a smoothstep over its border), defined through named landmarks and sized in face-scale
// units (the inter-ocular distance), so they apply to any head the rig fits (Parke 1974,
// "A parametric model for human faces").
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "facies/core/mesh.h"

namespace facies {

struct ConformationParam {
  std::string name;
  float min = 0.0f, max = 1.0f;
  float neutral = 1.0f;  // the value that leaves the head as it is
  std::string description;
};

// The parameters, in the order `facies head --list-params` prints them. Scales are factors
// (neutral 1); offsets are in face-scale units (neutral 0). Ranges stay within plausible
// human proportions.
const std::vector<ConformationParam>& ConformationParams();

// The head with the parameters applied, in the order given (each on the result of the one
// before). A parameter at its neutral value changes nothing (bit for bit). Throws
// facies::Error for an unknown name (with close matches), a value outside the range, or a
// head without the landmarks.
Mesh ApplyConformation(const Mesh& head, const std::vector<std::pair<std::string, float>>& values);

// The weight (0..1) with which a parameter moves each vertex of `head`: 0 outside its region.
std::vector<float> ConformationRegion(const Mesh& head, std::string_view name);

}  // namespace facies
