// A rig fitted to one head: what each parameter (muscle contraction, jaw) does to each vertex,
// precomputed so that a deformation touches only the vertices that move and allocates nothing.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "facies/core/mesh.h"
#include "facies/core/thread_pool.h"
#include "facies/rig/face_regions.h"
#include "facies/rig/muscle_models.h"
#include "facies/rig/rig_params.h"
#include "facies/rig/rig_spec.h"
#include "facies/rig/skin_stage.h"

namespace facies::internal {
struct EyeRig;
}

namespace facies {

class Rig {
 public:
  // Fits `spec` to `mesh` (which needs the landmarks the spec names) and precomputes every
  // muscle's influenced vertices. Throws facies::Error naming the muscle and field, such as an
  // unknown landmark.
  static Rig Build(const RigSpec& spec, const Mesh& mesh);
  ~Rig();
  Rig(Rig&&) noexcept;
  Rig& operator=(Rig&&) noexcept;
  Rig(const Rig&);

  const std::vector<RigParam>& params() const { return params_; }
  // Where each stage's parameters lie in params(), in that order (rig_params.h).
  const std::vector<RigParamRange>& param_layout() const { return layout_; }
  // Index of a parameter, or -1.
  int FindParam(std::string_view name) const;
  // All parameters at rest (0).
  RigParams Neutral() const;
  // Throws facies::Error naming the first parameter outside its range (or a wrong count).
  void CheckParams(const RigParams& params) const;

  // The posed positions, #V by 3. First the geometric stages: muscles (combined as the spec
  // says), the direct parameters, then the tongue and jaw, then the lids and eyes, then the head,
  // each moving a vertex from its own position only; then the skin stages (skin_stage.h) on the
  // whole posed skin, in the order added. Allocates nothing when `positions` already has that
  // size (nor do the stages, by their contract). With a pool, vertex ranges of the geometric
  // stages are deformed in parallel (the result is the same) and the skin stages get the pool.
  void Deform(const RigParams& params, Positions* positions, ThreadPool* pool = nullptr) const;
  // The geometric stages only (what the skin stages start from): a skin stage that needs
  // another pose of the same rig (the skull under a simulated skin) asks for it here.
  void DeformGeometry(const RigParams& params, Positions* positions,
                      ThreadPool* pool = nullptr) const;
  // Deform() into a copy of the rest mesh.
  Mesh Pose(const RigParams& params) const;
  // This rig on a few of its vertices only (sorted, unique, in range; vertex i of the result
  // is vertices[i] here): the same parameters and geometric stages, exact, at the cost of
  // those vertices alone, for solvers that pose a rig many times (the motion-capture solve
  // differentiates it). Its rest mesh has positions only; skin stages are not carried over.
  Rig Restrict(const std::vector<int32_t>& vertices) const;
  // This rig with other lid and gaze reaches (its spec's `eyes`), without building it again:
  // what the calibration's fit of the lids poses.
  Rig WithEyes(const EyesSpec& eyes) const;

  // Adds a producer that refines the posed skin after the geometric stages (skin_stage.h says
  // when it runs, on which thread, and who owns it). Copies of this rig share it.
  void AddSkinStage(std::shared_ptr<SkinStage> stage);
  const std::vector<std::shared_ptr<SkinStage>>& skin_stages() const { return skin_stages_; }
  // Tells every skin stage that the frames of one sequence at `fps` follow, in order (a
  // simulation steps in time between them), until EndSequence. Callers that pose a sequence
  // frame by frame (animation writers, the video) bracket it with SkinSequence below.
  void BeginSequence(double fps) const;
  void EndSequence() const;

  float face_scale() const { return face_scale_; }
  const Mesh& rest() const { return rest_; }
  const FaceRegions& regions() const { return regions_; }
  const RigSpec& spec() const { return spec_; }
  // Vertices a muscle may move and their displacement at full contraction (independent mode).
  struct Influence {
    std::vector<int32_t> vertices;
    std::vector<Vec3f> displacement;
    std::vector<float> mask;  // the region/part mask of each vertex (for sequential mode)
  };
  const Influence& influence(int muscle) const { return influences_[muscle]; }
  // A muscle's contraction in a pose: its parameter, plus its drivers' for passive tissue that
  // other muscles push (MuscleSpec::driven_by), clamped to its range.
  float Contraction(const RigParams& params, int muscle) const;
  // A drawing of a muscle for rigging views, as line segments in mesh units (its kind's
  // Outline): a linear muscle's axis from bone to skin and the circle where its zone meets the
  // fall-off start Rs; a sphincter's ellipse and its two semi-axes.
  MuscleSegments MuscleOutline(int muscle) const;
  // Number of (vertex, muscle) pairs that move: the work of one deformation.
  size_t NumInfluences() const;

  // A muscle spec placed on this rig's head (what Build does for each of its muscles; the
  // calibration places candidates). Throws facies::Error naming `where` for an unknown
  // landmark or a zero-length muscle.
  PlacedMuscle Place(const MuscleSpec& muscle, const std::string& where) const;
  // The frame muscles are placed in: this rig's rest mesh, face scale and linear model.
  MuscleFrame frame() const { return {&rest_, face_scale_, spec_.linear_model}; }
  // Per vertex, how far a muscle on these parts and this skin region may move it (0 to 1).
  std::vector<float> Mask(const std::vector<std::string>& parts, MuscleRegion region) const;
  // Area-weighted unit normals of the rest mesh, #V by 3.
  const Positions& rest_normals() const { return rest_normals_; }

 private:
  Rig();
  Vec3f Resolve(const RigPoint& point, const std::string& where) const {
    return frame().Resolve(point, where);
  }
  // Each stage over the vertices in [begin, end) only.
  void DeformRange(const RigParams& params, int begin, int end, Positions* positions) const;
  void ApplyMuscles(const RigParams& params, int begin, int end, Positions* positions) const;
  void ApplyDirect(const RigParams& params, int begin, int end, Positions* positions) const;
  void ApplyJaw(const RigParams& params, int begin, int end, Positions* positions) const;
  void ApplyEyes(const RigParams& params, int begin, int end, Positions* positions) const;
  void ApplyHead(const RigParams& params, int begin, int end, Positions* positions) const;

  RigSpec spec_;
  Mesh rest_;
  float face_scale_ = 1.0f;
  FaceRegions regions_;
  std::vector<RigParam> params_;
  std::vector<RigParamRange> layout_;
  std::vector<Influence> influences_;  // one per muscle
  // Per muscle: its drivers (muscle index, weight); empty for a muscle of its own.
  std::vector<std::vector<std::pair<int, float>>> drivers_;
  std::vector<Influence> direct_;      // one per direct parameter
  int first_jaw_param_ = 0;            // jaw_open, jaw_forward, jaw_side
  int first_tongue_param_ = 0;         // tongue_out
  std::vector<int> first_eye_params_;  // per eye: blink, wide, squint, yaw, pitch
  int first_head_param_ = 0;           // yaw, pitch, roll
  int first_direct_param_ = 0;
  Positions rest_normals_;
  std::vector<PlacedMuscle> placed_;  // per muscle, for sequential mode and the outlines
  Vec3f jaw_pivot_ = Vec3f::Zero();
  Vec3f jaw_axis_ = Vec3f::UnitX();
  std::vector<int32_t> jaw_vertices_;
  std::vector<float> jaw_weights_;
  std::vector<int32_t> tongue_vertices_;
  std::vector<float> tongue_weights_;
  std::vector<internal::EyeRig> eyes_;  // left, right
  Vec3f neck_pivot_ = Vec3f::Zero();
  std::vector<int32_t> head_vertices_;  // every vertex above the base of the neck, sorted
  std::vector<float> head_weights_;
  std::vector<std::shared_ptr<SkinStage>> skin_stages_;
};

// Begins a sequence of frames on a rig's skin stages and ends it when it goes out of scope.
class SkinSequence {
 public:
  SkinSequence(const Rig& rig, double fps) : rig_(rig) { rig_.BeginSequence(fps); }
  ~SkinSequence() { rig_.EndSequence(); }
  SkinSequence(const SkinSequence&) = delete;
  SkinSequence& operator=(const SkinSequence&) = delete;

 private:
  const Rig& rig_;
};

}  // namespace facies
