#include "facies/physics/tissue_stage.h"

#include <algorithm>
#include <cmath>

#include "facies/rig/rig.h"

namespace facies {

TissueStage::TissueStage(const Rig& rig, const PhysicsConfig& config)
    : config_((config.Check(), config)), simulation_(BuildTissueMesh(rig, config.tissue)) {
  unit_mm_ = simulation_.mesh().meters_per_unit * 1e3;
  for (const RigParamRange& range : rig.param_layout()) {
    if (range.stage == "muscles" || range.stage == "direct")
      muscle_ranges_.emplace_back(range.first, range.first + range.count);
  }
}

void TissueStage::BeginSequence(double fps) {
  in_sequence_ = true;
  first_frame_ = true;
  frame_time_ = 1.0 / fps;
  const LayerMaterial* layers[] = {&config_.tissue.dermis, &config_.tissue.fat,
                                   &config_.tissue.muscle};
  if (config_.substeps > 0) {
    substeps_ = config_.substeps;
  } else if (config_.integrator == TissueIntegrator::kImplicit) {
    substeps_ = 1;
  } else {
    double zeta = 0;
    for (const LayerMaterial* layer : layers) zeta = std::max(zeta, layer->damping_ratio);
    const double limit =
        config_.safety * simulation_.StabilityLimit() * (std::sqrt(1 + zeta * zeta) - zeta);
    substeps_ = std::max(1, static_cast<int>(std::ceil(frame_time_ / limit)));
  }
}

void TissueStage::EndSequence() { in_sequence_ = false; }

void TissueStage::ComputeDrive(const Rig& rig, const RigParams& params, const Positions& posed,
                               ThreadPool* pool) {
  const TissueMesh& mesh = simulation_.mesh();
  bone_params_ = params;
  for (const auto& [first, last] : muscle_ranges_)
    std::fill(bone_params_.values.begin() + first, bone_params_.values.begin() + last, 0.0f);
  rig.DeformGeometry(bone_params_, &bone_pose_, pool);
  ColumnPoints(mesh, bone_pose_, &bone_points_);
  ColumnPoints(mesh, posed, &skin_points_);
  TissueNormals(mesh, bone_points_, config_.tissue.normal_smoothing, &normals_);
  targets_.resize(mesh.NumNodes(), 3);
  external_.setZero(mesh.NumNodes(), 3);
  for (int c = 0; c < mesh.NumColumns(); ++c) {
    const Vec3f n = normals_.row(c);
    const Vec3f bone = bone_points_.row(c), skin = skin_points_.row(c);
    for (int s = 0; s < TissueMesh::kSurfaces; ++s) {
      const int node = TissueMesh::Node(c, s);
      // The bone's anchor rides on the skeleton; every other node starts (and a pinned one
      // stays) under the geometric skin.
      const Vec3f& top = s == TissueMesh::kBone ? bone : skin;
      targets_.row(node) = (top - mesh.depth[node] * n).transpose();
    }
    const int fascia = TissueMesh::Node(c, TissueMesh::kFascia);
    if (!mesh.kinematic[fascia]) {
      // The fascia's hold on the bone: the muscle layer in series with the bone node's tether.
      const float hold =
          mesh.attachment[c] * mesh.tether[c] / (mesh.attachment[c] + mesh.tether[c]);
      external_.row(fascia) = (config_.tissue.muscle_gain * hold * (skin - bone)).transpose();
    }
  }
}

void TissueStage::Apply(const Rig& rig, const RigParams& params, Positions* positions,
                        ThreadPool* pool) {
  ComputeDrive(rig, params, *positions, pool);
  const double tolerance = config_.static_tolerance_mm / unit_mm_;
  const bool statics = config_.integrator == TissueIntegrator::kStatic;
  if (!in_sequence_ || first_frame_ || statics) {
    if (in_sequence_ && !first_frame_) {
      // The last frame's rest, moved as the geometric guess moved: most of the way there.
      step_targets_ = simulation_.positions() + (targets_ - previous_targets_);
      simulation_.Place(step_targets_);
    } else {
      simulation_.Place(targets_);
    }
    const bool later = in_sequence_ && !first_frame_;
    simulation_.Drive(targets_, external_, normals_);
    last_iterations_ =
        simulation_.SolveStatic(later ? config_.sequence_iterations : config_.static_iterations,
                                tolerance, config_.static_linear_iterations, pool);
    first_frame_ = false;
  } else {
    // Substeps move the drive linearly from the last frame's to this one's.
    for (int step = 1; step <= substeps_; ++step) {
      const float t = static_cast<float>(step) / static_cast<float>(substeps_);
      step_targets_ = previous_targets_ + t * (targets_ - previous_targets_);
      step_external_ = previous_external_ + t * (external_ - previous_external_);
      step_normals_ = previous_normals_ + t * (normals_ - previous_normals_);
      step_normals_.rowwise().normalize();
      simulation_.Drive(step_targets_, step_external_, step_normals_);
      const double h = frame_time_ / substeps_;
      if (config_.integrator == TissueIntegrator::kImplicit) {
        simulation_.StepImplicit(h, config_.implicit_iterations, config_.implicit_linear_iterations,
                                 pool);
      } else {
        simulation_.StepSymplectic(h, pool);
      }
    }
    last_iterations_ = substeps_;
  }
  previous_targets_ = targets_;
  previous_external_ = external_;
  previous_normals_ = normals_;
  // Each carried skin vertex moves by what the simulation adds to its epidermis triangle's
  // geometric pose (the rig's detail rides on the simulated tissue).
  const TissueMesh& mesh = simulation_.mesh();
  const Positions& x = simulation_.positions();
  for (const TissueMesh::Embedded& e : mesh.embedded) {
    Vec3f add = Vec3f::Zero();
    for (int k = 0; k < 3; ++k) {
      const int node = TissueMesh::Node(e.columns[k], 0);
      add += e.weights[k] * (x.row(node) - targets_.row(node)).transpose();
    }
    positions->row(e.vertex) += add.transpose();
  }
}

std::shared_ptr<TissueStage> AddTissuePhysics(Rig* rig, const PhysicsConfig& config) {
  auto stage = std::make_shared<TissueStage>(*rig, config);
  rig->AddSkinStage(stage);
  return stage;
}

}  // namespace facies
