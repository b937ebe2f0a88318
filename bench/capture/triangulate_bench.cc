// Triangulating 1,000,000 points seen in 2 and in 8 views by both linear methods (and at
// 10,000 and 100,000 points, to show the cost is linear), and calibrating from 6, 100 and
// 10,000 reference points. OpenCV's cv::triangulatePoints would be the baseline where OpenCV
// is installed; it is not a dependency here (see docs/performance.md).
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <random>

#include "facies/capture/calibration.h"
#include "facies/capture/point_triangulation.h"

namespace {

using namespace facies;

// Cameras on a circle around a head-sized cloud of points, 0.5 px of pixel noise.
struct Scene {
  std::vector<Camera> cameras;
  std::vector<Matrix34d> projections;
  std::vector<Eigen::Vector3d> points;
  std::vector<double> pixels;  // per point: x, y per view
};

Scene MakeScene(size_t num_points, int views) {
  Scene s;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (int v = 0; v < views; ++v) {
    const double yaw = (v / std::max(1.0, views - 1.0) - 0.5) * 1.4;
    const Eigen::Vector3d eye(60 * std::sin(yaw), 5.0 * (v % 2), 60 * std::cos(yaw));
    s.cameras.push_back(Camera::LookAt({1800, 1800, 640, 480, 0}, eye, Eigen::Vector3d::Zero(),
                                       Eigen::Vector3d::UnitY()));
    s.projections.push_back(s.cameras.back().Projection());
  }
  s.points.resize(num_points);
  s.pixels.resize(num_points * 2 * views);
  for (size_t i = 0; i < num_points; ++i) {
    s.points[i] = Eigen::Vector3d(u(rng), u(rng), u(rng));
    for (int v = 0; v < views; ++v) {
      const Eigen::Vector2d p = s.cameras[v].Project(s.points[i]);
      s.pixels[(i * views + v) * 2] = p.x() + noise(rng);
      s.pixels[(i * views + v) * 2 + 1] = p.y() + noise(rng);
    }
  }
  return s;
}

const Scene& Cached(size_t points, int views) {
  static std::vector<std::pair<std::pair<size_t, int>, Scene>> cache;
  for (const auto& [key, scene] : cache) {
    if (key == std::pair(points, views)) return scene;
  }
  cache.emplace_back(std::pair(points, views), MakeScene(points, views));
  return cache.back().second;
}

// Args: points, views, method (0 normal equations, 1 SVD).
void BM_Triangulate(benchmark::State& state) {
  const size_t n = static_cast<size_t>(state.range(0));
  const Scene& s = Cached(n, static_cast<int>(state.range(1)));
  const auto method =
      state.range(2) == 1 ? TriangulationMethod::kSvd : TriangulationMethod::kNormalEquations;
  std::vector<Eigen::Vector3d> out(n);
  for (auto _ : state) {
    TriangulateLinear(s.projections, s.pixels.data(), n, method, out.data());
    benchmark::DoNotOptimize(out.data());
  }
  double error = 0.0;
  for (size_t i = 0; i < n; ++i) error += (out[i] - s.points[i]).norm();
  state.counters["mean_error_cm"] = error / n;
  state.counters["ns_per_point"] = benchmark::Counter(
      static_cast<double>(n) * state.iterations(),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert, benchmark::Counter::kIs1000);
}
BENCHMARK(BM_Triangulate)
    ->ArgsProduct({{1000000}, {2, 8}, {0, 1}})
    ->ArgsProduct({{10000, 100000}, {8}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_Calibrate(benchmark::State& state) {
  const Scene& s = Cached(static_cast<size_t>(state.range(0)), 1);
  std::vector<Correspondence> points;
  for (size_t i = 0; i < s.points.size(); ++i)
    points.push_back({s.points[i], {s.pixels[2 * i], s.pixels[2 * i + 1]}, ""});
  for (auto _ : state) benchmark::DoNotOptimize(Calibrate(points));
}
BENCHMARK(BM_Calibrate)->Arg(6)->Arg(100)->Arg(10000)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
