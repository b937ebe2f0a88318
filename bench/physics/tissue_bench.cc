// The tissue of the built-in face (default spacing): one force evaluation (what one symplectic
// step costs), single thread and two threads, against a naive loop in the same binary (double
// precision, a std::vector of Eigen vectors, the springs in build order and no scratch reuse);
// one implicit step and one static solve of a smile; a talking-head-like sequence's frames.
#include <benchmark/benchmark.h>

#include "facies/model/ict_head.h"
#include "facies/physics/tissue_stage.h"
#include "facies/rig/rig.h"

namespace {

using namespace facies;
const std::filesystem::path kData = FACIES_TEST_DATA_DIR;

struct Fixture {
  Fixture()
      : rig(Rig::Build(ReadRigSpec(kData / "rigs" / "ict_default.json"), LoadBuiltinHead(kData))),
        simulation(BuildTissueMesh(rig)) {
    const TissueMesh& mesh = simulation.mesh();
    // A state a little off rest, so that every spring and prism has work.
    x = mesh.rest;
    for (int node = 0; node < mesh.NumNodes(); ++node)
      x.row(node) +=
          0.01f * Vec3f(std::sin(node * 0.37f), std::cos(node * 0.11f), 0.5f).transpose();
    v = Positions::Zero(mesh.NumNodes(), 3);
  }
  // Bytes one force evaluation streams: per spring its record and its two nodes' position,
  // velocity and force; per prism its record and six nodes' position and force.
  double BytesPerEvaluation() const {
    const TissueMesh& mesh = simulation.mesh();
    const double node = 3 * sizeof(float);
    return static_cast<double>(mesh.springs.size()) * (sizeof(TissueSpring) + 2 * 3 * node) +
           static_cast<double>(mesh.prisms.size()) * (sizeof(TissuePrism) + 6 * 2 * node);
  }
  void Count(benchmark::State& state) const {
    const TissueMesh& mesh = simulation.mesh();
    state.counters["nodes"] = mesh.NumNodes();
    state.counters["springs"] = static_cast<double>(mesh.springs.size());
    state.counters["prisms"] = static_cast<double>(mesh.prisms.size());
    state.counters["springs_per_s"] = benchmark::Counter(
        static_cast<double>(state.iterations() * mesh.springs.size()), benchmark::Counter::kIsRate);
    state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * BytesPerEvaluation()));
  }
  Rig rig;
  TissueSimulation simulation;
  Positions x, v, f;
  TissueForceScratch scratch;
};

Fixture& Shared() {
  static Fixture fixture;
  return fixture;
}

void BM_TissueForces(benchmark::State& state) {
  Fixture& s = Shared();
  const TissueMesh& mesh = s.simulation.mesh();
  for (auto _ : state) {
    TissueForces(mesh, s.x, &s.v, mesh.rest, &s.f);
    benchmark::DoNotOptimize(s.f.data());
  }
  s.Count(state);
}
BENCHMARK(BM_TissueForces)->Unit(benchmark::kMillisecond);

void BM_TissueForcesThreads(benchmark::State& state) {
  Fixture& s = Shared();
  const TissueMesh& mesh = s.simulation.mesh();
  ThreadPool pool(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    TissueForces(mesh, s.x, &s.v, mesh.rest, &s.f, &pool, &s.scratch);
    benchmark::DoNotOptimize(s.f.data());
  }
  s.Count(state);
}
BENCHMARK(BM_TissueForcesThreads)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The naive loop: what a first implementation writes.
void BM_TissueForcesNaive(benchmark::State& state) {
  Fixture& s = Shared();
  const TissueMesh& mesh = s.simulation.mesh();
  std::vector<Eigen::Vector3d> x(mesh.NumNodes()), v(mesh.NumNodes());
  for (int n = 0; n < mesh.NumNodes(); ++n) {
    x[n] = s.x.row(n).cast<double>().transpose();
    v[n] = s.v.row(n).cast<double>().transpose();
  }
  for (auto _ : state) {
    std::vector<Eigen::Vector3d> f(mesh.NumNodes(), Eigen::Vector3d::Zero());
    for (const TissueSpring& spring : mesh.springs) {
      const Eigen::Vector3d d = x[spring.b] - x[spring.a];
      const double length = d.norm();
      const double stretch = length - spring.rest;
      const double force = stretch <= spring.knee
                               ? spring.k * stretch
                               : spring.k * spring.knee + spring.k_high * (stretch - spring.knee);
      const Eigen::Vector3d pull =
          force / length * d + spring.damping * (v[spring.b] - v[spring.a]);
      f[spring.a] += pull;
      f[spring.b] -= pull;
    }
    for (const TissuePrism& prism : mesh.prisms) {
      Eigen::Vector3d p[6], g[6];
      for (int k = 0; k < 6; ++k) {
        p[k] = x[prism.nodes[k]];
        g[k].setZero();
      }
      double det = 0;
      for (int t = 0; t < 3; ++t) {
        const Eigen::Vector3d e1 = p[t + 1] - p[t], e2 = p[t + 2] - p[t], e3 = p[t + 3] - p[t];
        det += e1.dot(e2.cross(e3));
        g[t + 1] += e2.cross(e3);
        g[t + 2] += e3.cross(e1);
        g[t + 3] += e1.cross(e2);
        g[t] -= e2.cross(e3) + e3.cross(e1) + e1.cross(e2);
      }
      const double volume = -det / 6;
      const double scale = prism.bulk * (volume - prism.rest_volume) / prism.rest_volume / 6;
      for (int k = 0; k < 6; ++k) f[prism.nodes[k]] += scale * g[k];
    }
    benchmark::DoNotOptimize(f.data());
  }
  s.Count(state);
}
BENCHMARK(BM_TissueForcesNaive)->Unit(benchmark::kMillisecond);

// The built-in rig with the default tissue stage, and a full smile on it.
struct Smiling {
  Rig rig = Shared().rig;
  std::shared_ptr<TissueStage> stage = AddTissuePhysics(&rig);
  RigParams smile = [this] {
    RigParams params = rig.Neutral();
    params.values[rig.FindParam("zygomaticus_major_left")] = 1.0f;
    params.values[rig.FindParam("zygomaticus_major_right")] = 1.0f;
    return params;
  }();
  Positions posed;
};

// One implicit step at a frame of 60 fps, from a smile's static rest.
void BM_TissueImplicitStep(benchmark::State& state) {
  Smiling s;
  s.rig.Deform(s.smile, &s.posed);
  TissueSimulation& simulation = s.stage->simulation();
  for (auto _ : state) simulation.StepImplicit(1.0 / 60);
  state.counters["nodes"] = simulation.mesh().NumNodes();
}
BENCHMARK(BM_TissueImplicitStep)->Unit(benchmark::kMillisecond)->Iterations(5);

// A single pose: the static solve of a smile from the geometric first guess.
void BM_TissueStaticSmile(benchmark::State& state) {
  Smiling s;
  for (auto _ : state) s.rig.Deform(s.smile, &s.posed);
  state.counters["iterations"] = s.stage->last_iterations();
}
BENCHMARK(BM_TissueStaticSmile)->Unit(benchmark::kMillisecond)->Iterations(2);

// Frames of a sequence at 30 fps (the default integrator and substeps): a smile coming on and
// the jaw opening, as speech does, per frame.
void BM_TissueSequenceFrame(benchmark::State& state) {
  Fixture& s = Shared();
  Rig rig = s.rig;
  std::shared_ptr<TissueStage> stage = AddTissuePhysics(&rig);
  const int jaw = rig.FindParam("jaw_open"), smile = rig.FindParam("zygomaticus_major_left");
  RigParams params = rig.Neutral();
  Positions posed;
  const SkinSequence sequence(rig, 30);
  rig.Deform(params, &posed);  // the first frame: a static solve
  int frame = 0;
  for (auto _ : state) {
    ++frame;
    params.values[jaw] = 0.5f + 0.5f * std::sin(frame * 0.9f);
    params.values[smile] = 0.5f + 0.5f * std::sin(frame * 0.3f);
    rig.Deform(params, &posed);
  }
  state.counters["animation_fps_per_wall_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TissueSequenceFrame)->Unit(benchmark::kMillisecond)->Iterations(10)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
