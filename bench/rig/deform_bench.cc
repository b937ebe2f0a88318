// One full deformation of the built-in head (every muscle, the jaw, tongue, lids and eyes
// active) with the precomputed rig, against the naive loop over all vertices x all muscles
// that evaluates Waters' formulas every frame, in the same binary.
#include <benchmark/benchmark.h>

#include "facies/model/ict_head.h"
#include "facies/rig/muscle_models.h"
#include "facies/rig/rig.h"

namespace {

using namespace facies;
const std::filesystem::path kData = FACIES_TEST_DATA_DIR;

struct Fixture {
  Fixture()
      : rig(Rig::Build(ReadRigSpec(kData / "rigs" / "ict_default.json"), LoadBuiltinHead(kData))) {
    params = rig.Neutral();
    for (size_t i = 0; i < params.values.size(); ++i) params.values[i] = 0.5f * rig.params()[i].max;
    positions.resize(rig.rest().NumVertices(), 3);
    // The naive loop gets each muscle's region mask as a dense array and its fitted geometry.
    for (size_t m = 0; m < rig.spec().muscles.size(); ++m) {
      const Rig::Influence& influence = rig.influence(static_cast<int>(m));
      std::vector<float> mask(rig.rest().NumVertices(), 0.0f);
      for (size_t i = 0; i < influence.vertices.size(); ++i)
        mask[influence.vertices[i]] = influence.mask[i];
      masks.push_back(std::move(mask));
    }
  }
  // Bytes one precomputed deformation reads and writes: the rest copy and output, and per
  // influenced vertex its index, displacement and the position it updates.
  double BytesPerDeform() const {
    const double vertex = 3 * sizeof(float);
    double bytes = 2 * rig.rest().NumVertices() * vertex;
    bytes += static_cast<double>(rig.NumInfluences()) * (sizeof(int32_t) + vertex + 2 * vertex);
    return bytes;
  }
  Rig rig;
  RigParams params;
  Positions positions;
  std::vector<std::vector<float>> masks;
};

Fixture& Shared() {
  static Fixture fixture;
  return fixture;
}

void BM_DeformPrecomputed(benchmark::State& state) {
  Fixture& f = Shared();
  for (auto _ : state) {
    f.rig.Deform(f.params, &f.positions);
    benchmark::DoNotOptimize(f.positions.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * f.BytesPerDeform()));
  state.counters["influences"] = static_cast<double>(f.rig.NumInfluences());
}
BENCHMARK(BM_DeformPrecomputed)->Unit(benchmark::kMicrosecond);

void BM_DeformPrecomputedThreads(benchmark::State& state) {
  Fixture& f = Shared();
  ThreadPool pool(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    f.rig.Deform(f.params, &f.positions, &pool);
    benchmark::DoNotOptimize(f.positions.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * f.BytesPerDeform()));
}
BENCHMARK(BM_DeformPrecomputedThreads)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();

// Baseline: every muscle's formula at every vertex, every frame. It covers the muscles only
// (the precomputed run also does the jaw, tongue, lids and eyes), so the ratio understates
// the gain.
void BM_DeformNaive(benchmark::State& state) {
  Fixture& f = Shared();
  const Rig& rig = f.rig;
  const RigSpec& spec = rig.spec();
  const Positions& rest = rig.rest().positions;
  const Positions& normals = rig.rest_normals();
  // Each muscle placed the way Rig::Build does (landmark + offset * face scale), every kind.
  std::vector<PlacedMuscle> placed;
  for (const MuscleSpec& m : spec.muscles) placed.push_back(rig.Place(m, m.name));
  Positions displaced(rest.rows(), 3);
  for (auto _ : state) {
    displaced = rest;
    for (size_t m = 0; m < spec.muscles.size(); ++m) {
      const float k = f.params.values[m];
      for (Eigen::Index v = 0; v < rest.rows(); ++v) {
        const Vec3f d = MuscleDisplacement(placed[m], rest.row(v), normals.row(v), k);
        displaced.row(v) += f.masks[m][v] * d.transpose();
      }
    }
    benchmark::DoNotOptimize(displaced.data());
  }
}
BENCHMARK(BM_DeformNaive)->Unit(benchmark::kMicrosecond);

// The one-off cost of fitting the rig to the head (regions, every muscle's influence).
void BM_BuildRig(benchmark::State& state) {
  const Mesh head = LoadBuiltinHead(kData);
  const RigSpec spec = ReadRigSpec(kData / "rigs" / "ict_default.json");
  for (auto _ : state) benchmark::DoNotOptimize(Rig::Build(spec, head));
}
BENCHMARK(BM_BuildRig)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
