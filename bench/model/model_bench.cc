// NURBS evaluation (points per second on a bicubic 32 x 32 rational control net): on a
// 1024 x 1024 grid of (u, v) against OpenCASCADE's cached evaluation of the same surface
// (GeomAdaptor_Surface, where OpenCASCADE is installed: the outside baseline), and at random
// points with and without derivatives. Polygonising a 256^3 grid by marching cubes, against
// VTK's vtkFlyingEdges3D and vtkMarchingCubes on the same grid on one thread (where VTK is
// installed: the outside baselines) and against sampling the field into it.
#include <benchmark/benchmark.h>

#include <random>
#ifdef FACIES_HAVE_OCCT
#include <GeomAdaptor_Surface.hxx>
#include <Geom_BSplineSurface.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <map>
#endif
#ifdef FACIES_HAVE_VTK
#include "vtk_baseline.h"
#endif

#include "facies/model/implicit.h"
#include "facies/model/marching_cubes.h"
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

std::vector<double> Steps(int n) {
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = static_cast<double>(i) / (n - 1);
  return t;
}

void BM_NurbsGrid(benchmark::State& state) {
  const NurbsSurface s = Bicubic32();
  const std::vector<double> us = Steps(1024), vs = Steps(1024);
  for (auto _ : state) benchmark::DoNotOptimize(s.EvaluateGrid(us, vs));
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(us.size() * vs.size()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_NurbsGrid)->Unit(benchmark::kMillisecond)->UseRealTime();

#ifdef FACIES_HAVE_OCCT
// The same surface as an OpenCASCADE B-spline: knots as distinct values and multiplicities.
Handle(Geom_BSplineSurface) ToOcct(const NurbsSurface& s) {
  TColgp_Array2OfPnt poles(1, s.count_u, 1, s.count_v);
  TColStd_Array2OfReal weights(1, s.count_u, 1, s.count_v);
  for (int i = 0; i < s.count_u; ++i) {
    for (int j = 0; j < s.count_v; ++j) {
      const Eigen::Vector3d& p = s.points[i * s.count_v + j];
      poles.SetValue(i + 1, j + 1, gp_Pnt(p.x(), p.y(), p.z()));
      weights.SetValue(i + 1, j + 1, s.weights[i * s.count_v + j]);
    }
  }
  auto distinct = [](const std::vector<double>& knots) {
    std::map<double, int> m;
    for (double k : knots) ++m[k];
    TColStd_Array1OfReal values(1, static_cast<int>(m.size()));
    TColStd_Array1OfInteger mults(1, static_cast<int>(m.size()));
    int n = 1;
    for (const auto& [k, count] : m) values.SetValue(n, k), mults.SetValue(n++, count);
    return std::make_pair(values, mults);
  };
  const auto [uk, um] = distinct(s.knots_u);
  const auto [vk, vm] = distinct(s.knots_v);
  return new Geom_BSplineSurface(poles, weights, uk, vk, um, vm, s.degree_u, s.degree_v);
}

void BM_NurbsGridOpenCascade(benchmark::State& state) {
  const NurbsSurface s = Bicubic32();
  const GeomAdaptor_Surface surface(ToOcct(s));
  const std::vector<double> us = Steps(1024), vs = Steps(1024);
  // Checked against facies' own evaluation, so both compute the same surface.
  const std::vector<Eigen::Vector3d> ours = s.EvaluateGrid(us, vs);
  double worst = 0.0;
  std::vector<Eigen::Vector3d> out(us.size() * vs.size());
  for (auto _ : state) {
    for (size_t a = 0; a < us.size(); ++a) {
      for (size_t b = 0; b < vs.size(); ++b) {
        gp_Pnt p;
        surface.D0(us[a], vs[b], p);
        out[a * vs.size() + b] = Eigen::Vector3d(p.X(), p.Y(), p.Z());
      }
    }
    benchmark::DoNotOptimize(out.data());
  }
  for (size_t n = 0; n < out.size(); ++n) worst = std::max(worst, (out[n] - ours[n]).norm());
  if (worst > 1e-9) state.SkipWithError("OpenCASCADE evaluates another surface");
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(us.size() * vs.size()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_NurbsGridOpenCascade)->Unit(benchmark::kMillisecond)->UseRealTime();
#endif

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

#ifdef FACIES_HAVE_VTK
void VtkContour(benchmark::State& state, bool flying_edges) {
  const VoxelGrid& grid = Grid256();
  const double origin[3] = {grid.origin.x(), grid.origin.y(), grid.origin.z()};
  const bench::VtkGridPtr image =
      bench::MakeVtkGrid(grid.values.data(), grid.nx, grid.ny, grid.nz, grid.spacing, origin);
  size_t triangles = 0;
  for (auto _ : state) triangles = bench::VtkContour(*image, flying_edges);
  state.counters["triangles"] = static_cast<double>(triangles);
}
void BM_Polygonise256VtkFlyingEdges(benchmark::State& state) { VtkContour(state, true); }
BENCHMARK(BM_Polygonise256VtkFlyingEdges)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
void BM_Polygonise256VtkMarchingCubes(benchmark::State& state) { VtkContour(state, false); }
BENCHMARK(BM_Polygonise256VtkMarchingCubes)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
#endif

}  // namespace

BENCHMARK_MAIN();
