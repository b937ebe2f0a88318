#include "facies/anim/arkit_retarget.h"

#include <algorithm>

#include "facies/anim/timeline_sampler.h"
#include "facies/rig/expressions.h"

namespace facies {
namespace {
constexpr double kLambda = 1e-4;
constexpr int kSweeps = 60;
// The lips' geometric term: vertices within this many face scales of a lip landmark (48-67),
// the inner-lip points (60-67) weighted kContactWeight times, and the term's weight per square
// face scale against the parameter-space fit.
constexpr float kLipReach = 0.15f;
constexpr float kContactWeight = 100.0f;
constexpr double kLipTerm = 300.0;
constexpr double kGapTerm = 1e4;  // the inner lips' gaps, per square face scale
constexpr size_t kShapes = 52;
}  // namespace

ArkitRetargeter::ArkitRetargeter(const Rig& rig) : rig_(&rig) {
  for (const std::string& name : ArkitBlendshapeNames()) {
    ExpressionBuilder builder(rig);
    builder.AddArkit(name, 1.0f);
    shapes_.push_back(builder.raw().values);
  }
  const size_t n = shapes_.size();
  gram_.assign(n * n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      double dot = 0.0;
      for (size_t p = 0; p < shapes_[i].size(); ++p) dot += shapes_[i][p] * shapes_[j][p];
      gram_[i * n + j] = dot + (i == j ? kLambda : 0.0);
    }
  }
  // The lips, when the mesh has the 68 landmarks.
  const Mesh& rest = rig.rest();
  if (rest.landmarks.size() < 68) {
    pose_gram_ = gram_;
    return;
  }
  for (int v = 0; v < rest.NumVertices(); ++v) {
    float weight = 0.0f;
    for (int l = 48; l < 68; ++l) {
      const int at = rest.landmarks[l].vertex;
      if (v == at && l >= 60) weight = std::max(weight, kContactWeight);
      if ((rest.positions.row(v) - rest.positions.row(at)).norm() < kLipReach * rig.face_scale())
        weight = std::max(weight, 1.0f);
    }
    if (weight > 0.0f) {
      lip_vertices_.push_back(v);
      lip_weights_.push_back(weight);
    }
  }
  const size_t m = lip_vertices_.size();
  lip_deltas_.assign(m * n * 3, 0.0f);
  Positions posed;
  for (size_t i = 0; i < n; ++i) {
    ExpressionBuilder builder(rig);
    builder.AddArkit(ArkitBlendshapeNames()[i], 1.0f);
    rig.Deform(builder.Finish(), &posed);  // as the exported morph target is made
    for (size_t k = 0; k < m; ++k) {
      for (int c = 0; c < 3; ++c) {
        lip_deltas_[(k * n + i) * 3 + c] =
            posed(lip_vertices_[k], c) - rest.positions(lip_vertices_[k], c);
      }
    }
  }
  // The contact pairs: upper and lower inner-lip points facing each other (landmarks, so
  // among the lip vertices).
  auto lip_index = [&](int landmark) {
    const int32_t v = rest.landmarks[landmark].vertex;
    return static_cast<size_t>(std::find(lip_vertices_.begin(), lip_vertices_.end(), v) -
                               lip_vertices_.begin());
  };
  for (const auto& [upper, lower] : {std::pair{61, 67}, {62, 66}, {63, 65}})
    gap_pairs_.emplace_back(lip_index(upper), lip_index(lower));
  const size_t pairs = gap_pairs_.size();
  const double scale = kLipTerm / (rig.face_scale() * rig.face_scale());
  const double gap_scale = kGapTerm / (rig.face_scale() * rig.face_scale());
  pose_gram_ = gram_;
  for (size_t q = 0; q < pairs; ++q) {
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < n; ++j)
        pose_gram_[i * n + j] += gap_scale * GapDelta(q, i) * GapDelta(q, j);
    }
  }
  for (size_t k = 0; k < m; ++k) {
    const float* d = &lip_deltas_[k * n * 3];
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < n; ++j) {
        double dot = 0.0;
        for (int c = 0; c < 3; ++c) dot += d[i * 3 + c] * d[j * 3 + c];
        pose_gram_[i * n + j] += scale * lip_weights_[k] * dot;
      }
    }
  }
}

std::array<double, 52> ArkitRetargeter::ParamRhs(const RigParams& params) const {
  std::array<double, kShapes> rhs{};
  for (size_t i = 0; i < kShapes; ++i) {
    double dot = 0.0;
    for (size_t p = 0; p < params.values.size(); ++p) dot += shapes_[i][p] * params.values[p];
    rhs[i] = dot;
  }
  return rhs;
}

double ArkitRetargeter::GapDelta(size_t q, size_t i) const {
  const auto [upper, lower] = gap_pairs_[q];
  return lip_deltas_[(upper * kShapes + i) * 3 + 1] - lip_deltas_[(lower * kShapes + i) * 3 + 1];
}

void ArkitRetargeter::Fit(const RigParams& params, std::array<float, 52>* weights) const {
  Solve(ParamRhs(params), gram_, weights);
}

void ArkitRetargeter::FitPose(const RigParams& params, const Positions& posed,
                              std::array<float, 52>* weights) const {
  constexpr size_t n = kShapes;
  std::array<double, n> rhs = ParamRhs(params);
  const double scale = kLipTerm / (rig_->face_scale() * rig_->face_scale());
  const Positions& rest = rig_->rest().positions;
  for (size_t k = 0; k < lip_vertices_.size(); ++k) {
    const int v = lip_vertices_[k];
    const float* d = &lip_deltas_[k * n * 3];
    for (int c = 0; c < 3; ++c) {
      const double g = scale * lip_weights_[k] * (posed(v, c) - rest(v, c));
      for (size_t i = 0; i < n; ++i) rhs[i] += d[i * 3 + c] * g;
    }
  }
  const double gap_scale = kGapTerm / (rig_->face_scale() * rig_->face_scale());
  for (size_t q = 0; q < gap_pairs_.size(); ++q) {
    const int32_t a = lip_vertices_[gap_pairs_[q].first], b = lip_vertices_[gap_pairs_[q].second];
    const double change = (posed(a, 1) - rest(a, 1)) - (posed(b, 1) - rest(b, 1));
    for (size_t i = 0; i < n; ++i) rhs[i] += gap_scale * GapDelta(q, i) * change;
  }
  Solve(rhs, pose_gram_, weights);
}

void ArkitRetargeter::Solve(const std::array<double, 52>& rhs, const std::vector<double>& gram,
                            std::array<float, 52>* weights) const {
  constexpr size_t n = kShapes;
  std::array<double, n> w{};
  for (int sweep = 0; sweep < kSweeps; ++sweep) {
    double change = 0.0;
    for (size_t i = 0; i < n; ++i) {
      double gradient = -rhs[i];
      for (size_t j = 0; j < n; ++j) gradient += gram[i * n + j] * w[j];
      const double next = std::clamp(w[i] - gradient / gram[i * n + i], 0.0, 1.0);
      change = std::max(change, std::abs(next - w[i]));
      w[i] = next;
    }
    if (change < 1e-6) break;
  }
  for (size_t i = 0; i < n; ++i) (*weights)[i] = static_cast<float>(w[i]);
}

RigParams ArkitRetargeter::Apply(const std::array<float, 52>& weights) const {
  RigParams out = rig_->Neutral();
  for (size_t i = 0; i < shapes_.size(); ++i) {
    for (size_t p = 0; p < out.values.size(); ++p) out.values[p] += weights[i] * shapes_[i][p];
  }
  return out;
}

Timeline RetargetToArkit(const Timeline& timeline, const Rig& rig, double fps) {
  const TimelineSampler sampler(timeline, rig);
  const ArkitRetargeter retargeter(rig);
  const std::vector<std::string>& names = ArkitBlendshapeNames();
  std::vector<Track> tracks(names.size());
  for (size_t i = 0; i < names.size(); ++i) tracks[i].name = "arkit:" + names[i];
  RigParams params;
  Positions posed;
  std::array<float, 52> weights{};
  // The head's turn is no blendshape: the shapes are fitted to the face as it moves on the head
  // (a turned head's lips would otherwise be fitted as the mouth pulled sideways).
  std::vector<int> head;
  for (const char* name : {"head_yaw", "head_pitch", "head_roll"}) {
    if (const int i = rig.FindParam(name); i >= 0) head.push_back(i);
  }
  const int frames = sampler.NumFrames(fps);
  for (int f = 0; f < frames; ++f) {
    const double t = std::min(timeline.duration, f / fps);
    if (!tracks[0].keys.empty() && t <= tracks[0].keys.back().time) break;
    sampler.Sample(t, &params);
    for (int i : head) params.values[i] = 0.0f;
    rig.Deform(params, &posed);
    retargeter.FitPose(params, posed, &weights);
    for (size_t i = 0; i < names.size(); ++i) tracks[i].keys.push_back(MakeKey(t, weights[i]));
  }
  Timeline out;
  out.duration = timeline.duration;
  out.fps = fps;
  Layer layer{"arkit", LayerMode::kAdditive, 1.0f, {}, {}, {}};
  for (Track& track : tracks) {
    const bool moves = std::any_of(track.keys.begin(), track.keys.end(),
                                   [](const Key& k) { return k.value > 1e-4f; });
    if (moves) layer.tracks.push_back(std::move(track));
  }
  out.layers.push_back(std::move(layer));
  return out;
}

}  // namespace facies
