// The studio's rest head: who the face is. The Pose panel's Conformation (Parke's parameters,
// model/conformation.h) and Identity (the morphable head's leading modes, model/morphable_head.h)
// groups change it; each change builds a new rig on the new head (Rig::Build with the same
// spec), which the server swaps in for the one it poses with.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "facies/core/mesh.h"
#include "facies/model/morphable_head.h"
#include "facies/rig/rig.h"

namespace facies::studio {

// What POST /api/head asks for, checked.
struct HeadRequest {
  std::vector<std::pair<std::string, float>> conformation;  // non-neutral values only
  Eigen::VectorXf identity;                                 // NumModes weights (0: neutral)
};

class StudioHead {
 public:
  // `rig`'s rest mesh and spec are what every new head starts from. `identity`: the morphable
  // model, only when the rig's head is the built-in one (its modes are per vertex of that head);
  // null leaves identity off.
  StudioHead(const Rig& rig, std::unique_ptr<MorphableHead> identity);

  // For /api/info: {"conformation": [{name, min, max, neutral, description}], "identity":
  // {"modes": N, "shown": min(N, 10), "min": -3, "max": 3} or {"modes": 0, "why": ...}}.
  nlohmann::json Info() const;
  // {"conformation": {name: value}, "identity": [w0, w1, ...] (at most NumModes, the rest 0),
  // "identity_seed": n (draws every weight from N(0, 1) instead)}; every field optional.
  // Throws facies::Error naming the field: an unknown conformation name, a value outside its
  // range, an identity weight outside -kMaxWeight..kMaxWeight or not finite, too many weights,
  // identity asked for where there is none.
  HeadRequest Parse(const nlohmann::json& request) const;
  // The head for a request: the identity applied to the neutral head, then the conformation.
  Mesh Head(const HeadRequest& request) const;
  // The rig on that head (Rig::Build with the spec; some 0.1 s for the built-in head).
  Rig Build(const HeadRequest& request) const;

  static constexpr float kMaxWeight = 5.0f;  // standard deviations (the sliders show -3..3)
  static constexpr int kShownModes = 10;

 private:
  RigSpec spec_;
  Mesh base_;  // the rest head the studio started with
  std::unique_ptr<MorphableHead> identity_;
};

}  // namespace facies::studio
