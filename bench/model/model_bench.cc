// NURBS evaluation (points per second on a bicubic 32 x 32 control net), points alone against
// points with first and second derivatives (the baseline), and polygonising a 256^3 grid
// against sampling the field into it. OpenCASCADE's Geom_BSplineSurface and VTK's
// vtkFlyingEdges3D would be the outside baselines; neither is installed (docs/performance.md).
#include <benchmark/benchmark.h>

#include <random>

#include "facies/model/implicit.h"
#include "facies/model/nurbs.h"

namespace {

using namespace facies;

NurbsSurface Bicubic32() {
  NurbsSurface s;
  s.degree_u = s.degree_v = 3;
  s.count_u = s.count_v = 32;
  for (auto* knots : {&s.knots_u, &s.knots_v}) {
    for (int i = 0; i < 4; ++i) knots->push_back(0.0);
    for (int i = 1; i < 29; ++i) knots->push_back(i / 29.0);
    for (int i = 0; i < 4; ++i) knots->push_back(1.0);
  }
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> r(-0.2, 0.2);
  for (int i = 0; i < 32; ++i) {
    for (int j = 0; j < 32; ++j) {
      s.points.emplace_back(i + r(rng), j + r(rng), r(rng));
      s.weights.push_back(1.0 + 0.5 * (r(rng) + 0.2));
    }
  }
  return s;
}

std::vector<std::pair<double, double>> Parameters(int n) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::pair<double, double>> out(n);
  for (auto& p : out) p = {u(rng), u(rng)};
  return out;
}

void BM_NurbsEvaluate(benchmark::State& state) {
  const NurbsSurface s = Bicubic32();
  const auto uv = Parameters(10000);
  for (auto _ : state) {
    for (const auto& [u, v] : uv) benchmark::DoNotOptimize(s.Evaluate(u, v));
  }
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(uv.size()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_NurbsEvaluate)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_NurbsDerivatives(benchmark::State& state) {
  const NurbsSurface s = Bicubic32();
  const auto uv = Parameters(10000);
  for (auto _ : state) {
    for (const auto& [u, v] : uv) benchmark::DoNotOptimize(s.Derive(u, v));
  }
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(uv.size()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_NurbsDerivatives)->Unit(benchmark::kMillisecond)->UseRealTime();

const VoxelGrid& Grid256() {
  static const VoxelGrid grid =
      SampleField(implicit::Torus(Eigen::Vector3d::Zero(), 0.6, 0.25),
                  Eigen::Vector3d::Constant(-1), Eigen::Vector3d::Constant(1), 2.0 / 255);
  return grid;
}

void BM_SampleField256(benchmark::State& state) {
  const ImplicitField torus = implicit::Torus(Eigen::Vector3d::Zero(), 0.6, 0.25);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        SampleField(torus, Eigen::Vector3d::Constant(-1), Eigen::Vector3d::Constant(1), 2.0 / 255));
  }
}
BENCHMARK(BM_SampleField256)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void BM_Polygonise256(benchmark::State& state) {
  const VoxelGrid& grid = Grid256();
  size_t triangles = 0;
  for (auto _ : state) {
    const Mesh mesh = Polygonise(grid);
    triangles = mesh.NumFaces();
  }
  state.counters["triangles"] = static_cast<double>(triangles);
}
BENCHMARK(BM_Polygonise256)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
