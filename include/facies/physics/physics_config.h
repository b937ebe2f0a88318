// How the tissue physics is set up and stepped: the tissue's materials and depths
// (tissue_options.h), the integrator and its steps per frame, the static solve's limits. Read
// from a JSON file (`--physics-config`, docs/physics.md):
//   {"facies_physics": 1, "integrator": "implicit", "substeps": 2,
//    "layers": {"fat": {"young_pa": 2000, "damping_ratio": 0.3}}, "muscle_gain": 1.0, ...}
// Every member is optional; absent ones keep the defaults below.
#pragma once

#include <filesystem>
#include <string_view>

#include "facies/physics/tissue_options.h"

namespace facies {

enum class TissueIntegrator {
  kStatic,      // each frame of a sequence at rest under its drive (no inertia): the default
  kImplicit,    // backward Euler as a minimisation (any step size; docs/physics.md)
  kSymplectic,  // semi-implicit Euler as Lee et al. 1995 (steps below the stability limit)
};

struct PhysicsConfig {
  TissueOptions tissue;
  // How a sequence's frames follow each other. The dynamic integrators give the tissue its
  // inertia; at their default budgets a fast jaw still tears the lower lip's tissue away from
  // the rig's (docs/physics.md, "Where it stands"), so the default solves each frame at rest.
  TissueIntegrator integrator = TissueIntegrator::kStatic;
  // Steps per animation frame; 0: the implicit integrator takes 1, the symplectic one as many
  // as keep it under `safety` times its (damped) stability limit.
  int substeps = 0;
  double safety = 0.9;
  // A single pose (and a sequence's first frame): iterations of the static solve, and the move
  // below which it has converged.
  int static_iterations = 60;
  // The static integrator's iterations per later frame of a sequence (it starts from the last
  // frame's rest).
  int sequence_iterations = 12;
  double static_tolerance_mm = 1e-2;
  // Conjugate-gradient iterations refining each step of the static solve; Newton steps of each
  // implicit step and their conjugate-gradient iterations (tissue_simulation.h).
  int static_linear_iterations = 5;
  int implicit_iterations = 3;
  int implicit_linear_iterations = 10;

  // Throws facies::Error "physics configuration: <field>: expected ..., got ..." for a value the
  // file reader would refuse (its ranges), and the tissue's own (TissueOptions::Check).
  void Check() const;
};

inline constexpr int kPhysicsConfigVersion = 1;

// Throws facies::Error "<file>: <field>: expected ..., got ..." (docs/formats.md, "Reading
// rules"); the version field is facies_physics.
PhysicsConfig PhysicsConfigFromJson(std::string_view text, std::string_view source);
PhysicsConfig ReadPhysicsConfig(const std::filesystem::path& path);

}  // namespace facies
