#include "facies/rig/rig.h"

#include <algorithm>
#include <cmath>

#include "eye_rig.h"
#include "facies/core/check.h"
#include "facies/core/error.h"
#include "facies/core/normals.h"
#include "facies/model/ict_head.h"

namespace facies {
namespace {

// Degrees to radians (its own name: muscles/zone.h has one too, and a unity build joins them).
constexpr float kRigDegrees = static_cast<float>(M_PI / 180.0);

// 1 inside the ellipsoid of `radii` around `centre`, fading to 0 at `falloff` times the radii
// by Perlin's smootherstep: its second derivative vanishes at both ends too, so the skin's
// curvature has no seam there (a plain smoothstep left a faint line in the specular light).
float Ellipsoid(const Vec3f& p, const Vec3f& centre, const Vec3f& radii, float falloff) {
  const float d = (p - centre).cwiseQuotient(radii).norm();
  const float t = std::clamp((d - 1.0f) / (falloff - 1.0f), 0.0f, 1.0f);
  return 1.0f - t * t * t * (t * (6.0f * t - 15.0f) + 10.0f);
}

internal::EyeLimits EyeLimitsOf(const EyesSpec& e, float face_scale) {
  internal::EyeLimits l;
  l.max_yaw = e.max_yaw_deg * kRigDegrees;
  l.max_pitch = e.max_pitch_deg * kRigDegrees;
  l.wide = e.max_wide_deg * kRigDegrees;
  l.upper_follow_up = e.upper_follow_up;
  l.upper_follow_down = e.upper_follow_down;
  l.lower_follow = e.lower_follow;
  l.yaw_follow = e.yaw_follow;
  l.blink_upper_share = e.blink_upper_share;
  l.blink_medial = e.blink_medial * face_scale;
  l.squint_upper = e.squint_upper;
  l.squint_lower = e.squint_lower;
  l.squint_medial = e.squint_medial * face_scale;
  return l;
}

}  // namespace

Rig::Rig() = default;
Rig::~Rig() = default;
Rig::Rig(Rig&&) noexcept = default;
Rig& Rig::operator=(Rig&&) noexcept = default;
Rig::Rig(const Rig&) = default;

std::vector<float> Rig::Mask(const std::vector<std::string>& parts, MuscleRegion region) const {
  std::vector<float> mask(rest_.NumVertices(), 0.0f);
  bool any_part = false;
  for (const std::string& name : parts) {
    if (const Part* part = rest_.FindPart(name)) {
      any_part = true;
      for (int32_t v : part->vertices) mask[v] = 1.0f;
    }
  }
  if (!any_part) mask.assign(rest_.NumVertices(), 1.0f);
  for (int v = 0; v < rest_.NumVertices(); ++v) {
    if (region == MuscleRegion::kUpperLip) mask[v] *= regions_.upper_lip[v];
    if (region == MuscleRegion::kLowerLip) mask[v] *= regions_.lower_lip[v];
    if (regions_.fixed[v]) mask[v] = 0.0f;
  }
  return mask;
}

PlacedMuscle Rig::Place(const MuscleSpec& muscle, const std::string& where) const {
  return PlaceMuscle(muscle.kind, frame(), where);
}

Rig Rig::Build(const RigSpec& spec, const Mesh& mesh) {
  Rig rig;
  rig.spec_ = spec;
  rig.rest_ = mesh;
  // Parts and materials that declare no role get the kit's, where they have the kit's names.
  AssignIctRoles(&rig.rest_);
  const std::string name = spec.name.empty() ? "rig" : "rig '" + spec.name + "'";
  const Landmark* from = mesh.FindLandmark(spec.scale_from);
  const Landmark* to = mesh.FindLandmark(spec.scale_to);
  if (from == nullptr || to == nullptr) {
    throw Error(name + ": face_scale: unknown landmark '" +
                (from ? spec.scale_to : spec.scale_from) + "'");
  }
  rig.face_scale_ = (mesh.positions.row(from->vertex) - mesh.positions.row(to->vertex)).norm();
  if (!(rig.face_scale_ > 0)) throw Error(name + ": face_scale: the two landmarks coincide");

  const Vec3f left = rig.Resolve(spec.jaw.pivot_left, name + ": jaw: pivot_left");
  const Vec3f right = rig.Resolve(spec.jaw.pivot_right, name + ": jaw: pivot_right");
  if ((left - right).norm() < 1e-3f * rig.face_scale_)
    throw Error(name + ": jaw: the pivots coincide");
  rig.jaw_pivot_ = 0.5f * (left + right);
  rig.jaw_axis_ = (left - right).normalized();  // toward the subject's left
  rig.regions_ = ComputeFaceRegions(rig.rest_, rig.face_scale_, rig.jaw_pivot_);
  rig.rest_normals_ = ComputePolygonVertexNormals(mesh);
  const int n = mesh.NumVertices();
  // Each stage's parameters, laid out one stage after another.
  auto add_stage = [&rig](std::string stage, const std::vector<RigParam>& params) {
    const int first = static_cast<int>(rig.params_.size());
    rig.layout_.push_back({std::move(stage), first, static_cast<int>(params.size())});
    rig.params_.insert(rig.params_.end(), params.begin(), params.end());
    return first;
  };
  for (const MuscleSpec& muscle : spec.muscles) {
    const std::string where = name + ": muscle '" + muscle.name + "'";
    rig.params_.push_back({muscle.name, muscle.min, muscle.max});
    const std::vector<float> mask = rig.Mask(muscle.parts, muscle.region);
    rig.placed_.push_back(rig.Place(muscle, where));
    const PlacedMuscle& placed = rig.placed_.back();
    Influence influence;
    for (int v = 0; v < n; ++v) {
      if (mask[v] == 0.0f) continue;
      const Vec3f d =
          MuscleDisplacement(placed, rig.rest_.positions.row(v), rig.rest_normals_.row(v), 1.0f);
      if (d.squaredNorm() == 0.0f) continue;
      influence.vertices.push_back(v);
      influence.displacement.push_back(mask[v] * d);
      influence.mask.push_back(mask[v]);
    }
    rig.influences_.push_back(std::move(influence));
  }
  rig.layout_.push_back({"muscles", 0, static_cast<int>(spec.muscles.size())});
  for (const MuscleSpec& muscle : spec.muscles) {
    std::vector<std::pair<int, float>> drivers;
    for (const auto& [driver, weight] : muscle.driven_by) {
      const std::string where =
          name + ": muscle '" + muscle.name + "': driven_by: '" + driver + "'";
      int index = -1;
      for (size_t m = 0; m < spec.muscles.size(); ++m)
        if (spec.muscles[m].name == driver) index = static_cast<int>(m);
      if (index < 0) throw Error(where + ": no such muscle");
      if (!spec.muscles[index].driven_by.empty() || driver == muscle.name)
        throw Error(where + ": a driver must be a muscle of its own, not driven");
      drivers.emplace_back(index, weight);
    }
    rig.drivers_.push_back(std::move(drivers));
  }

  rig.first_jaw_param_ = add_stage("jaw", JawParams());
  rig.first_tongue_param_ = add_stage("tongue", TongueParams());
  for (const char* side : {"left", "right"}) {
    const bool left = side == std::string("left");
    rig.first_eye_params_.push_back(add_stage(std::string("eye_") + side, EyeParams(side)));
    const bool has_eye =
        rig.rest_.FindPart(PartRole::kEyeball, left ? Side::kLeft : Side::kRight) != nullptr;
    rig.eyes_.push_back(has_eye ? internal::BuildEyeRig(rig.rest_, left, rig.face_scale_)
                                : internal::EyeRig{});
    rig.eyes_.back().limits = EyeLimitsOf(spec.eyes, rig.face_scale_);
  }
  // The head turns about a point behind the jaw joints, low in the skull; the neck carries it
  // fully to just below the chin and not at all at the base of the neck.
  rig.first_head_param_ = add_stage("head", HeadParams());
  rig.neck_pivot_ = rig.jaw_pivot_ + rig.face_scale_ * Vec3f(0.0f, -0.35f, -0.3f);
  const Landmark* chin = mesh.FindLandmark("chin");
  const float chin_y =
      chin ? mesh.positions(chin->vertex, 1) : rig.jaw_pivot_.y() - 1.1f * rig.face_scale_;
  for (int v = 0; v < n; ++v) {
    const float w = SmoothStep(chin_y - 1.0f * rig.face_scale_, chin_y - 0.2f * rig.face_scale_,
                               mesh.positions(v, 1));
    if (w > 0.0f) {
      rig.head_vertices_.push_back(v);
      rig.head_weights_.push_back(w);
    }
  }
  for (int v = 0; v < n; ++v) {
    if (rig.regions_.tongue[v] > 0.0f) {
      rig.tongue_vertices_.push_back(v);
      rig.tongue_weights_.push_back(rig.regions_.tongue[v]);
    }
    if (rig.regions_.jaw[v] > 0.0f) {
      rig.jaw_vertices_.push_back(v);
      rig.jaw_weights_.push_back(rig.regions_.jaw[v]);
    }
  }
  // Direct parameters: each a fixed displacement field, scaled by its value.
  rig.first_direct_param_ = static_cast<int>(rig.params_.size());
  for (const DirectSpec& d : spec.direct) {
    const std::string where = name + ": direct parameter '" + d.name + "'";
    if (rig.FindParam(d.name) >= 0)
      throw Error(where + ": the rig already has a parameter so named");
    rig.params_.push_back({d.name, d.min, d.max});
    const std::vector<float> mask = rig.Mask(d.parts, d.region);
    // The region and its mirror image (for symmetric parameters), each with its motion.
    struct Side {
      Vec3f centre, pivot, translate, scale;
    };
    std::vector<Side> sides = {{rig.Resolve(d.centre, where + ": centre"),
                                rig.Resolve(d.pivot, where + ": pivot"), d.translate, d.scale}};
    if (d.symmetric) {
      const DirectSpec m = Mirror(d);
      sides.push_back({rig.Resolve(m.centre, where + ": centre (mirrored)"),
                       rig.Resolve(m.pivot, where + ": pivot (mirrored)"), m.translate, m.scale});
    }
    const Vec3f radii = rig.face_scale_ * d.radii;
    Influence influence;
    for (int v = 0; v < n; ++v) {
      if (mask[v] == 0.0f) continue;
      const Vec3f p = mesh.positions.row(v);
      Vec3f move = Vec3f::Zero();
      for (const Side& side : sides) {
        const float w = Ellipsoid(p, side.centre, radii, d.falloff);
        if (w > 0.0f) {
          move +=
              w * (rig.face_scale_ * side.translate + (p - side.pivot).cwiseProduct(side.scale));
        }
      }
      if (move.squaredNorm() == 0.0f) continue;
      influence.vertices.push_back(v);
      influence.displacement.push_back(mask[v] * move);
    }
    rig.direct_.push_back(std::move(influence));
  }
  rig.layout_.push_back({"direct", rig.first_direct_param_, static_cast<int>(spec.direct.size())});
  return rig;
}

int Rig::FindParam(std::string_view name) const {
  for (size_t i = 0; i < params_.size(); ++i) {
    if (params_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

RigParams Rig::Neutral() const { return {std::vector<float>(params_.size(), 0.0f)}; }

void Rig::CheckParams(const RigParams& params) const {
  if (params.values.size() != params_.size()) {
    throw Error("got " + std::to_string(params.values.size()) + " rig parameters, the rig has " +
                std::to_string(params_.size()));
  }
  for (size_t i = 0; i < params_.size(); ++i) {
    const float value = params.values[i];
    if (!(value >= params_[i].min && value <= params_[i].max)) {
      throw Error(params_[i].name + " = " + std::to_string(value) + " is outside [" +
                  std::to_string(params_[i].min) + ", " + std::to_string(params_[i].max) + "]");
    }
  }
}

MuscleSegments Rig::MuscleOutline(int m) const { return facies::MuscleOutline(placed_[m]); }

size_t Rig::NumInfluences() const {
  size_t count = jaw_vertices_.size() + head_vertices_.size();
  for (const internal::EyeRig& eye : eyes_)
    count += eye.upper.size() + eye.lower.size() + eye.eyeball.size();
  for (const Influence& influence : influences_) count += influence.vertices.size();
  for (const Influence& influence : direct_) count += influence.vertices.size();
  return count;
}

namespace {

// The entries of a sorted vertex list that lie in [begin, end).
std::pair<size_t, size_t> InRange(const std::vector<int32_t>& vertices, int begin, int end) {
  const auto first = std::lower_bound(vertices.begin(), vertices.end(), begin);
  const auto last = std::lower_bound(first, vertices.end(), end);
  return {static_cast<size_t>(first - vertices.begin()),
          static_cast<size_t>(last - vertices.begin())};
}

}  // namespace

float Rig::Contraction(const RigParams& params, int muscle) const {
  float k = params.values[muscle];
  if (drivers_[muscle].empty()) return k;
  for (const auto& [driver, weight] : drivers_[muscle]) k += weight * params.values[driver];
  return std::clamp(k, params_[muscle].min, params_[muscle].max);
}

void Rig::ApplyMuscles(const RigParams& params, int begin, int end, Positions* positions) const {
  for (size_t m = 0; m < influences_.size(); ++m) {
    const float k = Contraction(params, static_cast<int>(m));
    if (k == 0.0f) continue;
    const Influence& influence = influences_[m];
    const auto [first, last] = InRange(influence.vertices, begin, end);
    if (spec_.combine == CombineMode::kIndependent) {
      for (size_t i = first; i < last; ++i) {
        positions->row(influence.vertices[i]) += k * influence.displacement[i].transpose();
      }
      continue;
    }
    // Waters' original: each muscle acts on the mesh the previous one left, in file order,
    // over the vertices its zone held at rest.
    for (size_t i = first; i < last; ++i) {
      const int v = influence.vertices[i];
      positions->row(v) +=
          influence.mask[i] *
          MuscleDisplacement(placed_[m], positions->row(v), rest_normals_.row(v), k).transpose();
    }
  }
}

void Rig::ApplyDirect(const RigParams& params, int begin, int end, Positions* positions) const {
  for (size_t d = 0; d < direct_.size(); ++d) {
    const float k = params.values[first_direct_param_ + d];
    if (k == 0.0f) continue;
    const Influence& influence = direct_[d];
    const auto [first, last] = InRange(influence.vertices, begin, end);
    for (size_t i = first; i < last; ++i)
      positions->row(influence.vertices[i]) += k * influence.displacement[i].transpose();
  }
}

void Rig::ApplyJaw(const RigParams& params, int begin, int end, Positions* positions) const {
  const float* jaw = &params.values[first_jaw_param_];
  const float open = jaw[0], forward = jaw[1], side = jaw[2];
  const float tongue = params.values[first_tongue_param_];
  const Vec3f ahead = jaw_axis_.cross(Vec3f::UnitY()).normalized();  // +z for the built-in head
  if (tongue != 0.0f) {
    // The tongue comes out along the mouth's forward direction, then rides on the jaw.
    const Vec3f step = tongue * spec_.tongue.max_out * face_scale_ * ahead;
    const auto [first, last] = InRange(tongue_vertices_, begin, end);
    for (size_t i = first; i < last; ++i)
      positions->row(tongue_vertices_[i]) += tongue_weights_[i] * step.transpose();
  }
  if (open == 0.0f && forward == 0.0f && side == 0.0f) return;
  // The rigid motion of the mandible: rotation about the temporomandibular axis, then slides,
  // blended per vertex by its jaw weight.
  const Eigen::Matrix3f rotation =
      Eigen::AngleAxisf(open * spec_.jaw.max_open_deg * kRigDegrees, jaw_axis_).toRotationMatrix();
  const Vec3f slide = face_scale_ * (forward * spec_.jaw.max_forward * ahead +
                                     side * spec_.jaw.max_side * jaw_axis_);
  const auto [first, last] = InRange(jaw_vertices_, begin, end);
  for (size_t i = first; i < last; ++i) {
    const int v = jaw_vertices_[i];
    const Vec3f p = positions->row(v);
    const Vec3f moved = jaw_pivot_ + rotation * (p - jaw_pivot_) + slide;
    positions->row(v) = (p + jaw_weights_[i] * (moved - p)).transpose();
  }
}

void Rig::ApplyEyes(const RigParams& params, int begin, int end, Positions* positions) const {
  for (size_t e = 0; e < eyes_.size(); ++e) {
    const float* k = &params.values[first_eye_params_[e]];
    internal::ApplyEye(eyes_[e], {k[0], k[1], k[2], k[3], k[4]}, begin, end, positions);
  }
}

void Rig::ApplyHead(const RigParams& params, int begin, int end, Positions* positions) const {
  const float* k = &params.values[first_head_param_];
  if (k[0] == 0.0f && k[1] == 0.0f && k[2] == 0.0f) return;
  const HeadSpec& head = spec_.head;
  const Eigen::Matrix3f rotation =
      (Eigen::AngleAxisf(k[0] * head.max_yaw_deg * kRigDegrees, Vec3f::UnitY()) *
       Eigen::AngleAxisf(-k[1] * head.max_pitch_deg * kRigDegrees, Vec3f::UnitX()) *
       Eigen::AngleAxisf(-k[2] * head.max_roll_deg * kRigDegrees, Vec3f::UnitZ()))
          .toRotationMatrix();
  const auto [first, last] = InRange(head_vertices_, begin, end);
  for (size_t i = first; i < last; ++i) {
    const int v = head_vertices_[i];
    const Vec3f p = positions->row(v);
    const Vec3f turned = neck_pivot_ + rotation * (p - neck_pivot_);
    positions->row(v) = (p + head_weights_[i] * (turned - p)).transpose();
  }
}

void Rig::DeformRange(const RigParams& params, int begin, int end, Positions* positions) const {
  positions->middleRows(begin, end - begin) = rest_.positions.middleRows(begin, end - begin);
  ApplyMuscles(params, begin, end, positions);
  ApplyDirect(params, begin, end, positions);
  ApplyJaw(params, begin, end, positions);
  ApplyEyes(params, begin, end, positions);
  ApplyHead(params, begin, end, positions);
}

void Rig::Deform(const RigParams& params, Positions* positions, ThreadPool* pool) const {
  DeformGeometry(params, positions, pool);
  // The producers after the geometric stages see the whole posed skin (skin_stage.h).
  for (const std::shared_ptr<SkinStage>& stage : skin_stages_)
    stage->Apply(*this, params, positions, pool);
}

void Rig::DeformGeometry(const RigParams& params, Positions* positions, ThreadPool* pool) const {
  FACIES_CHECK(params.values.size() == params_.size());
  positions->resize(rest_.positions.rows(), 3);  // no allocation when the size matches
  // Every stage moves each vertex from its own position only, so vertex ranges are
  // independent and the threads need no locks.
  if (pool == nullptr || pool->size() == 1) {
    DeformRange(params, 0, rest_.NumVertices(), positions);
  } else {
    pool->ParallelFor(rest_.NumVertices(),
                      [&](int begin, int end) { DeformRange(params, begin, end, positions); });
  }
}

void Rig::BeginSequence(double fps) const {
  for (const std::shared_ptr<SkinStage>& stage : skin_stages_) stage->BeginSequence(fps);
}

void Rig::EndSequence() const {
  for (const std::shared_ptr<SkinStage>& stage : skin_stages_) stage->EndSequence();
}

void Rig::AddSkinStage(std::shared_ptr<SkinStage> stage) {
  FACIES_CHECK(stage != nullptr);
  skin_stages_.push_back(std::move(stage));
}

namespace {

// The entries of a sorted vertex list (and of its parallel arrays) that `index` keeps,
// renumbered: index[v] is v's new number or -1.
template <typename... Arrays>
void KeepVertices(const std::vector<int32_t>& index, std::vector<int32_t>* vertices,
                  Arrays*... arrays) {
  size_t out = 0;
  for (size_t i = 0; i < vertices->size(); ++i) {
    const int32_t v = index[(*vertices)[i]];
    if (v < 0) continue;
    (*vertices)[out] = v;
    ((arrays->empty() ? void() : void((*arrays)[out] = (*arrays)[i])), ...);
    ++out;
  }
  vertices->resize(out);
  ((arrays->empty() ? void() : arrays->resize(out)), ...);
}

}  // namespace

Rig Rig::WithEyes(const EyesSpec& eyes) const {
  Rig out = *this;
  out.spec_.eyes = eyes;
  for (internal::EyeRig& eye : out.eyes_) eye.limits = EyeLimitsOf(eyes, face_scale_);
  return out;
}

Rig Rig::Restrict(const std::vector<int32_t>& vertices) const {
  std::vector<int32_t> index(rest_.NumVertices(), -1);
  for (size_t i = 0; i < vertices.size(); ++i) {
    FACIES_CHECK(vertices[i] >= 0 && vertices[i] < rest_.NumVertices());
    FACIES_CHECK(i == 0 || vertices[i] > vertices[i - 1]);
    index[vertices[i]] = static_cast<int32_t>(i);
  }
  Rig out = *this;
  out.skin_stages_.clear();
  out.rest_ = Mesh();
  out.rest_.positions.resize(static_cast<Eigen::Index>(vertices.size()), 3);
  out.rest_normals_.resize(static_cast<Eigen::Index>(vertices.size()), 3);
  for (size_t i = 0; i < vertices.size(); ++i) {
    out.rest_.positions.row(i) = rest_.positions.row(vertices[i]);
    out.rest_normals_.row(i) = rest_normals_.row(vertices[i]);
  }
  out.rest_.meters_per_unit = rest_.meters_per_unit;
  out.regions_ = FaceRegions();  // the skin stages' and masks' business, not the stages'
  for (std::vector<Influence>* list : {&out.influences_, &out.direct_}) {
    for (Influence& influence : *list)
      KeepVertices(index, &influence.vertices, &influence.displacement, &influence.mask);
  }
  KeepVertices(index, &out.jaw_vertices_, &out.jaw_weights_);
  KeepVertices(index, &out.tongue_vertices_, &out.tongue_weights_);
  KeepVertices(index, &out.head_vertices_, &out.head_weights_);
  for (internal::EyeRig& eye : out.eyes_) {
    KeepVertices(index, &eye.upper, &eye.upper_blink, &eye.upper_weight);
    KeepVertices(index, &eye.lower, &eye.lower_blink, &eye.lower_weight);
    KeepVertices(index, &eye.eyeball);
  }
  return out;
}

Mesh Rig::Pose(const RigParams& params) const {
  Mesh mesh = rest_;
  Deform(params, &mesh.positions);
  return mesh;
}

}  // namespace facies
