// Tissue physics as a rig's skin stage (rig/skin_stage.h): after the geometric stages pose the
// face, the layered tissue under it (tissue_mesh.h) is driven by that pose and simulated, and
// its epidermis replaces the skin it covers. Every producer that poses the rig (keys, speech,
// performance capture) and every output (meshes, baked glTF, PC2, OBJ sequences, video) then
// goes through it.
//
// The drive, from the same parameters as the geometric rig:
//  - the bone: the pose without the muscles and direct parameters (jaw, head, tongue, eyes
//    only; Rig::DeformGeometry), each column's bone node at its depth below that skin along
//    that skin's smoothed normal, so the skull and the jaw carry the tissue;
//  - the muscles: each muscle's Lee et al. force on the fascia node of every column it reaches,
//    along the displacement its geometric twin gives there (Waters' fibre direction and
//    fall-off for linear muscles, toward the centre for sphincters), with the magnitude the
//    column's hold on the bone (its muscle layer in series with the bone node's tether) needs
//    to keep that displacement (times muscle_gain). The
//    forces are the sum of every muscle's (the geometric pose less the bone's, which also
//    carries them on the jaw);
//  - the border: the pinned columns' skin follows the geometric pose.
// A single pose is solved statically. Between Rig::BeginSequence and EndSequence the first
// frame is solved statically and each later one as the configured integrator says: at rest
// again from the last frame's rest (static, the default), or stepped by 1 / fps (implicit,
// symplectic), so that the tissue has inertia. One simulation: frames from one thread, in
// order (skin_stage.h).
#pragma once

#include <memory>

#include "facies/physics/physics_config.h"
#include "facies/physics/tissue_simulation.h"
#include "facies/rig/skin_stage.h"

namespace facies {

class TissueStage final : public SkinStage {
 public:
  TissueStage(const Rig& rig, const PhysicsConfig& config);

  void Apply(const Rig& rig, const RigParams& params, Positions* positions,
             ThreadPool* pool) override;
  void BeginSequence(double fps) override;
  void EndSequence() override;

  const TissueSimulation& simulation() const { return simulation_; }
  TissueSimulation& simulation() { return simulation_; }  // to step it by hand (benchmarks)
  const PhysicsConfig& config() const { return config_; }
  // The last Apply's work: static iterations (a pose) or steps (a frame of a sequence).
  int last_iterations() const { return last_iterations_; }
  int substeps() const { return substeps_; }

 private:
  void ComputeDrive(const Rig& rig, const RigParams& params, const Positions& posed,
                    ThreadPool* pool);

  PhysicsConfig config_;
  TissueSimulation simulation_;
  double unit_mm_ = 10;  // millimetres per mesh unit
  // The drive of this frame and of the one before (a frame's substeps go between them).
  Positions bone_pose_, bone_points_, skin_points_, targets_, external_, normals_;
  Positions previous_targets_, previous_external_, previous_normals_;
  Positions step_targets_, step_external_, step_normals_;
  RigParams bone_params_;
  std::vector<std::pair<int, int>> muscle_ranges_;  // parameter ranges that are not the bone
  bool in_sequence_ = false, first_frame_ = true;
  double frame_time_ = 0;
  int substeps_ = 1;
  int last_iterations_ = 0;
};

// Builds the tissue under `rig`'s face and adds it as a skin stage; returns it (for its
// statistics and simulation). Throws facies::Error as BuildTissueMesh.
std::shared_ptr<TissueStage> AddTissuePhysics(Rig* rig, const PhysicsConfig& config = {});

}  // namespace facies
