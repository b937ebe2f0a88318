#include "facies/live/livelink_mapping.h"

#include <algorithm>
#include <numbers>

#include "facies/rig/rig_spec.h"

namespace facies {
namespace {

constexpr float kLiveRadiansPerDegree = std::numbers::pi_v<float> / 180.0f;
// The Live Link value each of index_'s entries goes to.
constexpr std::array<int, 7> kLiveLinkSlots = {
    kLiveLinkHeadYaw,        kLiveLinkHeadYaw + 1, kLiveLinkHeadYaw + 2,    kLiveLinkLeftEyeYaw,
    kLiveLinkLeftEyeYaw + 1, kLiveLinkRightEyeYaw, kLiveLinkRightEyeYaw + 1};

}  // namespace

LiveLinkMapping::LiveLinkMapping(const Rig& rig) : rig_(&rig), retargeter_(rig) {
  const RigSpec& spec = rig.spec();
  const char* names[] = {"head_yaw",       "head_pitch",    "head_roll",      "eye_yaw_left",
                         "eye_pitch_left", "eye_yaw_right", "eye_pitch_right"};
  const float degrees[] = {spec.head.max_yaw_deg,  spec.head.max_pitch_deg, spec.head.max_roll_deg,
                           spec.eyes.max_yaw_deg,  spec.eyes.max_pitch_deg, spec.eyes.max_yaw_deg,
                           spec.eyes.max_pitch_deg};
  for (int i = 0; i < 7; ++i) {
    index_[i] = rig.FindParam(names[i]);
    reach_[i] = degrees[i] * kLiveRadiansPerDegree;
  }
  scratch_ = rig.Neutral();
}

void LiveLinkMapping::ToValues(const RigParams& params,
                               std::array<float, kLiveLinkValueCount>* values) {
  scratch_.values.assign(params.values.begin(), params.values.end());
  // The head's turn is no blendshape: the face is fitted without it (as RetargetToArkit does).
  for (int i = 0; i < 3; ++i) {
    if (index_[i] >= 0) scratch_.values[index_[i]] = 0.0f;
  }
  retargeter_.Fit(scratch_, &weights_);
  std::copy(weights_.begin(), weights_.end(), values->begin());
  for (int i = kLiveLinkHeadYaw; i < kLiveLinkValueCount; ++i) (*values)[i] = 0.0f;
  for (int i = 0; i < 7; ++i) {
    if (index_[i] >= 0) (*values)[kLiveLinkSlots[i]] = params.values[index_[i]] * reach_[i];
  }
}

void LiveLinkMapping::ToParams(const std::array<float, kLiveLinkValueCount>& values,
                               RigParams* params) const {
  std::array<float, 52> weights;
  for (int i = 0; i < 52; ++i) weights[i] = std::clamp(values[i], 0.0f, 1.0f);
  *params = retargeter_.Apply(weights);
  for (int i = 0; i < 7; ++i) {
    if (index_[i] >= 0) params->values[index_[i]] = values[kLiveLinkSlots[i]] / reach_[i];
  }
  const std::vector<RigParam>& ranges = rig_->params();
  for (size_t i = 0; i < ranges.size(); ++i) {
    params->values[i] = std::clamp(params->values[i], ranges[i].min, ranges[i].max);
  }
}

}  // namespace facies
