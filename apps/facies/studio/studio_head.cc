#include "studio/studio_head.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "facies/core/error.h"
#include "facies/model/conformation.h"

namespace facies::studio {

namespace {

std::string Number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", value);
  return buffer;
}

double Finite(const nlohmann::json& value, const std::string& field) {
  if (!value.is_number() || !std::isfinite(value.get<double>())) {
    throw Error(field + ": expected a finite number");
  }
  return value.get<double>();
}

}  // namespace

StudioHead::StudioHead(const Rig& rig, std::unique_ptr<MorphableHead> identity)
    : spec_(rig.spec()), base_(rig.rest()), identity_(std::move(identity)) {
  if (identity_ && identity_->neutral().NumVertices() != base_.NumVertices()) identity_.reset();
}

nlohmann::json StudioHead::Info() const {
  nlohmann::json conformation = nlohmann::json::array();
  for (const ConformationParam& p : ConformationParams()) {
    conformation.push_back({{"name", p.name},
                            {"min", p.min},
                            {"max", p.max},
                            {"neutral", p.neutral},
                            {"description", p.description}});
  }
  nlohmann::json identity;
  if (identity_) {
    identity = {{"modes", identity_->NumModes()},
                {"shown", std::min(identity_->NumModes(), kShownModes)},
                {"min", -3.0},
                {"max", 3.0},
                {"limit", kMaxWeight}};
  } else {
    identity = {{"modes", 0},
                {"why",
                 "the identity modes belong to the built-in head; this rig's head is "
                 "another mesh"}};
  }
  return {{"conformation", conformation}, {"identity", identity}};
}

HeadRequest StudioHead::Parse(const nlohmann::json& request) const {
  if (!request.is_object()) throw Error("head: expected a JSON object");
  for (const auto& [key, value] : request.items()) {
    if (key != "conformation" && key != "identity" && key != "identity_seed") {
      throw Error("head." + key +
                  ": unknown field (expected conformation, identity, "
                  "identity_seed)");
    }
  }
  HeadRequest out;
  const int modes = identity_ ? identity_->NumModes() : 0;
  out.identity = Eigen::VectorXf::Zero(modes);
  if (request.contains("conformation")) {
    const nlohmann::json& object = request["conformation"];
    if (!object.is_object()) throw Error("head.conformation: expected an object");
    for (const auto& [name, value] : object.items()) {
      const std::string field = "head.conformation." + name;
      const ConformationParam* param = nullptr;
      for (const ConformationParam& p : ConformationParams()) {
        if (p.name == name) param = &p;
      }
      if (!param) throw Error(field + ": no such conformation parameter");
      const double v = Finite(value, field);
      if (v < param->min || v > param->max) {
        throw Error(field + ": " + Number(v) + " is outside " + Number(param->min) + ".." +
                    Number(param->max));
      }
      if (static_cast<float>(v) != param->neutral) out.conformation.emplace_back(name, v);
    }
  }
  if (request.contains("identity") && request.contains("identity_seed")) {
    throw Error("head.identity_seed: give identity or identity_seed, not both");
  }
  if (request.contains("identity")) {
    const nlohmann::json& array = request["identity"];
    if (!array.is_array()) throw Error("head.identity: expected an array of weights");
    if (static_cast<int>(array.size()) > modes) {
      throw Error(modes == 0 ? "head.identity: this head has no identity modes (the rig's head "
                               "is not the built-in one)"
                             : "head.identity: " + std::to_string(array.size()) +
                                   " weights, the model has " + std::to_string(modes));
    }
    for (size_t k = 0; k < array.size(); ++k) {
      const std::string field = "head.identity[" + std::to_string(k) + "]";
      const double w = Finite(array[k], field);
      if (std::abs(w) > kMaxWeight) {
        throw Error(field + ": " + Number(w) + " is outside -" + Number(kMaxWeight) + ".." +
                    Number(kMaxWeight) + " (standard deviations)");
      }
      out.identity[static_cast<Eigen::Index>(k)] = static_cast<float>(w);
    }
  }
  if (request.contains("identity_seed")) {
    const nlohmann::json& seed = request["identity_seed"];
    if (!seed.is_number_unsigned()) {
      throw Error("head.identity_seed: expected a whole number >= 0");
    }
    if (modes == 0) {
      throw Error(
          "head.identity_seed: this head has no identity modes (the rig's head is not "
          "the built-in one)");
    }
    out.identity = identity_->SampleWeights(seed.get<uint64_t>());
    // Drawn past the limit a request may give (rare): clamped, so the reply's weights can be
    // sent back as they are.
    out.identity = out.identity.cwiseMax(-kMaxWeight).cwiseMin(kMaxWeight);
  }
  return out;
}

Mesh StudioHead::Head(const HeadRequest& request) const {
  Mesh head = base_;
  if (identity_ && request.identity.size() > 0 && (request.identity.array() != 0.0f).any()) {
    // The modes' offsets added to the studio's head (the neutral one, as the rig has it).
    Positions shaped;
    identity_->ApplyTo(request.identity, &shaped);
    head.positions += shaped - identity_->neutral().positions;
  }
  if (!request.conformation.empty()) head = ApplyConformation(head, request.conformation);
  return head;
}

Rig StudioHead::Build(const HeadRequest& request) const { return Rig::Build(spec_, Head(request)); }

}  // namespace facies::studio
