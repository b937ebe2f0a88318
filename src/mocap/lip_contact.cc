#include "facies/mocap/lip_contact.h"

#include <algorithm>
#include <cmath>

#include "facies/anim/timeline_sampler.h"
#include "facies/core/error.h"
#include "facies/core/limits.h"
#include "facies/mocap/marker_solver.h"
#include "frame_timeline.h"

namespace facies {
namespace {

constexpr int kPairs[3][2] = {{61, 67}, {62, 66}, {63, 65}};

RigParams WithoutHead(const Rig& rig, const RigParams& params) {
  RigParams out = params;
  for (const char* name : {"head_yaw", "head_pitch", "head_roll"}) {
    const int i = rig.FindParam(name);
    if (i >= 0) out.values[i] = 0.0f;
  }
  return out;
}

}  // namespace

LipGap::LipGap(const Rig& rig) : rig_(rig) {
  const std::vector<Landmark>& landmarks = rig.rest().landmarks;
  if (landmarks.size() != 68)
    throw Error("keeping lip contact needs the head's 68 landmarks, it has " +
                std::to_string(landmarks.size()));
  std::vector<SolvePoint> points;
  for (const auto& [upper, lower] : kPairs) {
    points.push_back({{landmarks[upper].vertex}, {1.0f}, Vec3f::Zero()});
    points.push_back({{landmarks[lower].vertex}, {1.0f}, Vec3f::Zero()});
  }
  MarkerSolveOptions options;
  options.noise_mm = 0.05;  // the seal matters more than a little motion elsewhere
  options.sparsity = 0.0;
  options.smoothness = 1.0;
  options.iterations = 8;
  options.fixed = {"eye_*", "eyelid_*", "head_*"};
  solver_ = std::make_unique<PointSolver>(rig, std::move(points), options);
  mm_per_unit_ = 1000.0 * rig.rest().MetersPerUnitOrCm();
  rest_mm_ = Mm(rig.Neutral());
  if (!(rest_mm_ > 0.0))
    throw Error("keeping lip contact: the head's inner lips overlap at rest (gap " +
                FormatNumber(rest_mm_) + " mm)");
}

LipGap::~LipGap() = default;

double LipGap::Mm(const RigParams& params) const {
  const Eigen::Matrix3Xd at = solver_->Points(WithoutHead(rig_, params));
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) sum += at(1, 2 * i) - at(1, 2 * i + 1);
  return mm_per_unit_ * sum / 3.0;
}

void LipGap::Seal(RigParams* params, double fraction) const {
  // Each pair drawn together about its midpoint until it is no further apart than `fraction`
  // of its rest gap; the solve's prior keeps the rest of the face where it is.
  const Eigen::Matrix3Xd at_rest = solver_->Points(rig_.Neutral());
  RigParams pose = WithoutHead(rig_, *params);
  Eigen::Matrix3Xd targets = solver_->Points(pose);
  for (int i = 0; i < 3; ++i) {
    const double gap = targets(1, 2 * i) - targets(1, 2 * i + 1);
    const double rest_gap = at_rest(1, 2 * i) - at_rest(1, 2 * i + 1);
    const double close = std::max(0.0, gap - fraction * rest_gap);
    targets(1, 2 * i) -= 0.5 * close;
    targets(1, 2 * i + 1) += 0.5 * close;
  }
  solver_->Solve3d(targets, std::vector<double>(6, 1.0), &pose);
  for (size_t i = 0; i < params->values.size(); ++i) {
    if (rig_.params()[i].name.rfind("head_", 0) != 0) params->values[i] = pose.values[i];
  }
}

Timeline KeepLipContacts(const Timeline& timeline, double fps, const Rig& source, const Rig& target,
                         double tolerance_mm) {
  CheckTiming(timeline.duration, fps, "keeping lip contact");
  const LipGap source_gap(source), target_gap(target);
  const TimelineSampler on_source(timeline, source), on_target(timeline, target);
  const int frames = on_target.NumFrames(fps);
  std::vector<std::vector<float>> values;
  RigParams a, b;
  for (int f = 0; f < frames; ++f) {
    const double t = f / fps;
    on_source.Sample(t, &a);
    on_target.Sample(t, &b);
    const double gap = source_gap.Mm(a);
    if (gap <= source_gap.rest_mm() + tolerance_mm) {
      const double pressed = std::clamp(gap / source_gap.rest_mm(), 0.0, 1.0);
      // (A hundredth of a millimetre is below any rig's or mesh file's precision: the same head
      // read back from a file is left as it is.)
      if (target_gap.Mm(b) > pressed * target_gap.rest_mm() + 0.01) target_gap.Seal(&b, pressed);
    }
    values.push_back(b.values);
  }
  Timeline out = internal::FrameTimeline(target, values, fps);
  out.fps = timeline.fps;
  out.duration = timeline.duration;
  return out;
}

}  // namespace facies
