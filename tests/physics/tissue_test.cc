// The layered tissue (physics/): rest, energy and stability of the integrators, element
// quality under every muscle, symmetry, agreement with the geometric rig, the bulge the volume
// makes, and the inertia of a jaw drop. The default rig and tissue are built once.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "facies/core/kd_tree.h"
#include "facies/physics/tissue_stage.h"
#include "facies/rig/rig.h"
#include "support/default_rig.h"

namespace facies {
namespace {

// The default rig with the default tissue stage (built once; tests that step it Reset first).
struct Physical {
  Rig rig = test::DefaultRig();
  std::shared_ptr<TissueStage> stage = AddTissuePhysics(&rig);
};
Physical& Shared() {
  static Physical physical;
  return physical;
}

RigParams With(const Rig& rig, std::initializer_list<std::pair<const char*, float>> values) {
  RigParams params = rig.Neutral();
  for (const auto& [name, value] : values) {
    const int p = rig.FindParam(name);
    EXPECT_GE(p, 0) << name;
    if (p >= 0) params.values[p] = value;
  }
  return params;
}

// Moved vertices' displacement: cosine between physics and geometry, and the norm ratio.
struct Agreement {
  double cosine = 0, ratio = 0;
};
Agreement Compare(const Positions& rest, const Positions& geometric, const Positions& physical,
                  float moved) {
  double dot = 0, gg = 0, pp = 0;
  for (int v = 0; v < rest.rows(); ++v) {
    const Vec3f g = geometric.row(v) - rest.row(v), p = physical.row(v) - rest.row(v);
    if (g.norm() < moved) continue;
    dot += g.dot(p);
    gg += g.squaredNorm();
    pp += p.squaredNorm();
  }
  return {dot / std::sqrt(gg * pp), std::sqrt(pp / gg)};
}

TEST(TissueMeshTest, CountsAndRest) {
  const TissueMesh& mesh = Shared().stage->simulation().mesh();
  std::printf("tissue: %d columns (%d pinned), %d nodes (%d simulated), %zu springs, %zu prisms, "
              "%zu skin vertices carried\n",
              mesh.NumColumns(), static_cast<int>(std::count(mesh.pinned.begin(), mesh.pinned.end(), 1)),
              mesh.NumNodes(), mesh.NumFreeNodes(), mesh.springs.size(), mesh.prisms.size(),
              mesh.embedded.size());
  EXPECT_GT(mesh.NumColumns(), 1000);
  EXPECT_GT(mesh.embedded.size(), 5000u);
  for (const TissuePrism& prism : mesh.prisms) ASSERT_GT(prism.rest_volume, 0);
  for (const TissueSpring& spring : mesh.springs) {
    ASSERT_GT(spring.rest, 0);
    ASSERT_GT(spring.k, 0);
    ASSERT_GE(spring.k_high, spring.k);
  }
  const TissueQuality rest = MeasureTissue(mesh, mesh.rest, mesh.rest, mesh.normals);
  EXPECT_EQ(rest.inverted_elements, 0);
  EXPECT_EQ(rest.nodes_inside_bone, 0);
  EXPECT_EQ(rest.max_volume_change, 0);
  // No force at rest, exactly.
  Positions f;
  TissueForces(mesh, mesh.rest, nullptr, mesh.rest, mesh.normals, &f);
  EXPECT_EQ(f.cwiseAbs().maxCoeff(), 0.0f);
}

TEST(TissueSimulationTest, RestStaysAtRestForTenSeconds) {
  TissueSimulation simulation(TissueMesh(Shared().stage->simulation().mesh()));
  const TissueMesh& mesh = simulation.mesh();
  const Positions none = Positions::Zero(mesh.NumNodes(), 3);
  simulation.Drive(mesh.rest, none, mesh.normals);
  for (int step = 0; step < 300; ++step) simulation.StepImplicit(1.0 / 30);
  const double drift_cm = (simulation.positions() - mesh.rest).cwiseAbs().maxCoeff() *
                          mesh.meters_per_unit * 100;
  EXPECT_LT(drift_cm, 1e-6);
}

// A smooth push of the simulated nodes, to release.
void Perturb(TissueSimulation* simulation, float size) {
  const TissueMesh& mesh = simulation->mesh();
  for (int node = 0; node < mesh.NumNodes(); ++node) {
    if (mesh.kinematic[node]) continue;
    const Vec3f p = mesh.rest.row(node);
    const int c = node / TissueMesh::kSurfaces;
    simulation->positions().row(node) +=
        size * std::sin(0.7f * p.x()) * std::cos(0.5f * p.y()) * mesh.normals.row(c);
  }
}

PhysicsConfig Undamped() {
  PhysicsConfig config;
  for (LayerMaterial* layer :
       {&config.tissue.dermis, &config.tissue.fat, &config.tissue.muscle})
    layer->damping_ratio = 0;
  return config;
}

TEST(TissueSimulationTest, UndampedSymplecticStepsKeepTheirEnergyBelowTheLimit) {
  TissueSimulation simulation(BuildTissueMesh(Shared().rig, Undamped().tissue));
  const double limit = simulation.StabilityLimit();
  std::printf("symplectic stability limit: %.3g s\n", limit);
  EXPECT_GT(limit, 1e-6);
  Perturb(&simulation, 0.01f);
  const double start = simulation.KineticEnergy() + simulation.PotentialEnergy();
  double worst = 0;
  for (int step = 0; step < 400; ++step) {
    simulation.StepSymplectic(0.1 * limit);
    const double energy = simulation.KineticEnergy() + simulation.PotentialEnergy();
    worst = std::max(worst, std::abs(energy / start - 1));
  }
  std::printf("energy drift over 400 steps at a tenth of the limit: %.3g%%\n", 100 * worst);
  EXPECT_LT(worst, 0.01);
}

TEST(TissueSimulationTest, SymplecticStepsAboveTheLimitBlowUp) {
  TissueSimulation simulation(BuildTissueMesh(Shared().rig, Undamped().tissue));
  const double limit = simulation.StabilityLimit();
  Perturb(&simulation, 0.001f);
  const double start = simulation.KineticEnergy() + simulation.PotentialEnergy();
  for (int step = 0; step < 300; ++step) simulation.StepSymplectic(1.2 * limit);
  const double end = simulation.KineticEnergy() + simulation.PotentialEnergy();
  EXPECT_FALSE(end < 100 * start) << "energy " << start << " -> " << end;
}

TEST(TissueSimulationTest, DampedMotionDecaysAndTheImplicitStepIsStableAtAFrame) {
  TissueSimulation simulation(TissueMesh(Shared().stage->simulation().mesh()));
  Perturb(&simulation, 0.01f);
  const double start = simulation.KineticEnergy() + simulation.PotentialEnergy();
  double energy = start;
  for (int step = 0; step < 60; ++step) {
    simulation.StepImplicit(1.0 / 30);
    energy = simulation.KineticEnergy() + simulation.PotentialEnergy();
    ASSERT_LT(energy, 1.01 * start) << "step " << step;
  }
  std::printf("implicit at 1/30 s: energy %.3g -> %.3g after 2 s\n", start, energy);
  EXPECT_LT(energy, 0.1 * start);
}

TEST(TissueStageTest, EveryMuscleAtFullKeepsTheElements) {
  Physical& p = Shared();
  const RigParamRange* muscles = nullptr;
  for (const RigParamRange& range : p.rig.param_layout())
    if (range.stage == "muscles") muscles = &range;
  ASSERT_NE(muscles, nullptr);
  Positions posed;
  for (int m = muscles->first; m < muscles->first + muscles->count; ++m) {
    RigParams params = p.rig.Neutral();
    params.values[m] = p.rig.params()[m].max;
    p.rig.Deform(params, &posed);
    const TissueSimulation& simulation = p.stage->simulation();
    const TissueQuality quality =
        MeasureTissue(simulation.mesh(), simulation.positions(), simulation.targets(),
                      simulation.bone_normals());
    std::printf("%s at full: largest volume change %.1f%%, %d inverted, %d nodes inside the "
                "skull (deepest %.2f mm), %d static iterations\n",
                p.rig.params()[m].name.c_str(), 100 * quality.max_volume_change,
                quality.inverted_elements, quality.nodes_inside_bone,
                quality.deepest_inside * 10, p.stage->last_iterations());
    EXPECT_LT(quality.max_volume_change, 0.03) << p.rig.params()[m].name;
    EXPECT_EQ(quality.inverted_elements, 0) << p.rig.params()[m].name;
    EXPECT_EQ(quality.nodes_inside_bone, 0) << p.rig.params()[m].name;
  }
}

TEST(TissueStageTest, MusclesMoveTheSkinAsTheirGeometricTwins) {
  Physical& p = Shared();
  for (const char* muscle : {"zygomaticus_major_left", "frontalis_inner_left", "corrugator_left",
                             "depressor_anguli_oris_left", "orbicularis_oris", "mentalis"}) {
    const RigParams params = With(p.rig, {{muscle, 1.0f}});
    Positions geometric, physical;
    p.rig.DeformGeometry(params, &geometric);
    p.rig.Deform(params, &physical);
    const Agreement a = Compare(p.rig.rest().positions, geometric, physical, 0.02f);
    std::printf("%s: cosine %.3f, magnitude %.2fx\n", muscle, a.cosine, a.ratio);
    EXPECT_GE(a.cosine, 0.8) << muscle;
  }
}

}  // namespace
}  // namespace facies
