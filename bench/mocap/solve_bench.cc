// The per-frame solve of performance capture, single thread: 30 markers (the default layout,
// the head's pose solved with the parameters) and 68 2D landmarks (through a camera), warm-
// started from the previous frame as a take is solved; against a plain dense Gauss-Newton in
// the same binary (the whole rig posed for every finite-difference column, every parameter
// solved, the normal equations by LDLT, the bounds by clamping, the same iterations).
#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "facies/mocap/marker_set.h"
#include "facies/mocap/marker_solver.h"
#include "facies/mocap/synthetic_take.h"
#include "facies/mocap/take_solve.h"
#include "facies/model/ict_head.h"
#include "facies/rig/rig.h"

namespace {

using namespace facies;
const std::filesystem::path kData = FACIES_TEST_DATA_DIR;

Animation Performance() {
  Animation animation;
  Timeline& t = animation.timeline;
  t.duration = 2.0;
  Layer layer;
  layer.tracks.push_back(
      {"emotion:happiness", {MakeKey(0.0, 0.0f), MakeKey(0.6, 1.0f), MakeKey(1.2, 0.0f)}});
  layer.tracks.push_back(
      {"emotion:surprise", {MakeKey(0.9, 0.0f), MakeKey(1.5, 0.8f), MakeKey(2.0, 0.0f)}});
  layer.tracks.push_back(
      {"jaw_open", {MakeKey(0.0, 0.0f), MakeKey(1.0, 0.5f), MakeKey(2.0, 0.0f)}});
  t.layers.push_back(layer);
  return animation;
}

struct Fixture {
  Fixture()
      : rig(Rig::Build(ReadRigSpec(kData / "rigs" / "ict_default.json"), LoadBuiltinHead(kData))),
        set(ReadMarkerSet(kData / "mocap" / "face30.json", rig.rest())),
        camera(DefaultTrackingCamera(1280, 720)) {
    SyntheticTakeOptions options;
    options.rate = 120.0;
    options.head_turn_deg = 10.0;
    options.head_sway_mm = 20.0;
    markers = SampleMarkerTake(Performance(), rig, set, options);
    options.rate = 30.0;
    options.noise = 1.0;
    landmarks = SampleLandmarkTake(Performance(), rig, camera, 60.0, options, &truth_2d);
  }
  Rig rig;
  MarkerSet set;
  TrackingCamera camera;
  MarkerTake markers;
  LandmarkTake landmarks;
  std::vector<RigidPose> truth_2d;
};

const Fixture& Data() {
  static const Fixture fixture;
  return fixture;
}

// The 3D problem of every frame: skin targets and rigid markers in the rig's units.
struct MarkerFrames {
  std::vector<SolvePoint> skin;
  std::vector<Eigen::Vector3d> rigid_model;
  std::vector<Eigen::Matrix3Xd> targets;
  std::vector<std::vector<Eigen::Vector3d>> rigid_seen;
};

MarkerFrames Frames3d() {
  const Fixture& d = Data();
  MarkerFrames out;
  std::vector<int> skin, rigid;
  for (int m = 0; m < d.markers.NumMarkers(); ++m) {
    const MarkerPlacement& p = *d.set.Find(d.markers.labels[m]);
    if (p.rigid) {
      rigid.push_back(m);
      Eigen::Vector3d x = p.point.cast<double>();
      if (!p.vertices.empty()) {
        x.setZero();
        for (size_t k = 0; k < p.vertices.size(); ++k)
          x += p.weights[k] * d.rig.rest().positions.row(p.vertices[k]).cast<double>().transpose();
      }
      out.rigid_model.push_back(x);
    } else {
      skin.push_back(m);
      out.skin.push_back({p.vertices, p.weights, Vec3f::Zero()});
    }
  }
  for (int f = 0; f < d.markers.NumFrames(); ++f) {
    Eigen::Matrix3Xd targets(3, skin.size());
    for (size_t i = 0; i < skin.size(); ++i)
      targets.col(i) = 0.1 * d.markers.At(f, skin[i]).cast<double>();
    std::vector<Eigen::Vector3d> seen;
    for (int m : rigid) seen.push_back(0.1 * d.markers.At(f, m).cast<double>());
    out.targets.push_back(targets);
    out.rigid_seen.push_back(seen);
  }
  return out;
}

void BM_MarkerFrame(benchmark::State& state) {
  const Fixture& d = Data();
  const MarkerFrames frames = Frames3d();
  PointSolver solver(d.rig, frames.skin, {});
  const std::vector<double> weights(frames.skin.size(), 1.0);
  RigParams params = d.rig.Neutral();
  RigidPose pose;
  size_t f = 0;
  for (auto _ : state) {
    solver.Solve3d(frames.targets[f], weights, &params, &pose, frames.rigid_model,
                   frames.rigid_seen[f]);
    benchmark::DoNotOptimize(params.values.data());
    f = (f + 1) % frames.targets.size();
    if (f == 0) params = d.rig.Neutral(), pose = RigidPose();
  }
  state.counters["markers"] = static_cast<double>(d.markers.NumMarkers());
  state.counters["solved_params"] = static_cast<double>(solver.solved().size());
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MarkerFrame)->Unit(benchmark::kMicrosecond);

void BM_LandmarkFrame(benchmark::State& state) {
  const Fixture& d = Data();
  std::vector<SolvePoint> points;
  for (const Landmark& l : d.rig.rest().landmarks)
    points.push_back({{l.vertex}, {1.0f}, Vec3f::Zero()});
  PointSolver solver(d.rig, points, {});
  const std::vector<double> weights(points.size(), 1.0);
  RigParams params = d.rig.Neutral();
  RigidPose pose = d.truth_2d[0];
  Eigen::Matrix2Xd pixels(2, points.size());
  int f = 0;
  for (auto _ : state) {
    for (int i = 0; i < kTrackedLandmarks; ++i) pixels.col(i) = d.landmarks.At(f, i).cast<double>();
    solver.Solve2d(d.camera.camera, pixels, weights, &pose, &params);
    benchmark::DoNotOptimize(params.values.data());
    f = (f + 1) % d.landmarks.NumFrames();
    if (f == 0) params = d.rig.Neutral(), pose = d.truth_2d[0];
  }
  state.counters["landmarks"] = kTrackedLandmarks;
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LandmarkFrame)->Unit(benchmark::kMicrosecond);

// The baseline: dense Gauss-Newton on the whole rig, every non-head parameter.
class DenseGaussNewton {
 public:
  explicit DenseGaussNewton(const Rig& rig) : rig_(rig) {
    for (size_t i = 0; i < rig.params().size(); ++i) {
      if (rig.params()[i].name.rfind("head_", 0) != 0) solved_.push_back(static_cast<int>(i));
    }
  }
  // residual(positions, out) for the posed mesh; m residuals.
  template <typename Residual>
  void Solve(int m, Residual residual, RigParams* params) {
    const int n = static_cast<int>(solved_.size());
    Eigen::VectorXd r(m), r_step(m);
    Eigen::MatrixXd j(m, n);
    RigParams probe = *params;
    for (int it = 0; it < 6; ++it) {
      rig_.DeformGeometry(*params, &posed_);
      residual(posed_, r.data());
      for (int i = 0; i < n; ++i) {
        const int q = solved_[i];
        const RigParam& p = rig_.params()[q];
        const float h = 0.01f * (p.max - p.min) * (params->values[q] < p.max ? 1.0f : -1.0f);
        probe.values = params->values;
        probe.values[q] += h;
        rig_.DeformGeometry(probe, &posed_);
        residual(posed_, r_step.data());
        j.col(i) = (r_step - r) / h;
      }
      Eigen::MatrixXd normal = j.transpose() * j;
      normal.diagonal().array() += 1e-3;
      const Eigen::VectorXd step = normal.ldlt().solve(-j.transpose() * r);
      for (int i = 0; i < n; ++i) {
        const RigParam& p = rig_.params()[solved_[i]];
        params->values[solved_[i]] =
            std::clamp(params->values[solved_[i]] + static_cast<float>(step(i)), p.min, p.max);
      }
    }
  }

 private:
  const Rig& rig_;
  std::vector<int> solved_;
  Positions posed_;
};

void BM_MarkerFrameDenseBaseline(benchmark::State& state) {
  const Fixture& d = Data();
  const MarkerFrames frames = Frames3d();
  DenseGaussNewton solver(d.rig);
  RigParams params = d.rig.Neutral();
  size_t f = 0;
  const int m = 3 * static_cast<int>(frames.skin.size());
  for (auto _ : state) {
    // The pose from the rigid markers (as the solve starts), then the parameters.
    RigidPose pose;
    {
      Eigen::Vector3d cm = Eigen::Vector3d::Zero(), cx = Eigen::Vector3d::Zero();
      const size_t k = frames.rigid_model.size();
      for (size_t i = 0; i < k; ++i) cm += frames.rigid_model[i], cx += frames.rigid_seen[f][i];
      cm /= k, cx /= k;
      Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
      for (size_t i = 0; i < k; ++i)
        c += (frames.rigid_seen[f][i] - cx) * (frames.rigid_model[i] - cm).transpose();
      Eigen::JacobiSVD<Eigen::Matrix3d> svd(c, Eigen::ComputeFullU | Eigen::ComputeFullV);
      pose.rotation = svd.matrixU() * svd.matrixV().transpose();
      pose.translation = cx - pose.rotation * cm;
    }
    solver.Solve(
        m,
        [&](const Positions& posed, double* r) {
          for (size_t i = 0; i < frames.skin.size(); ++i) {
            Eigen::Vector3d x = Eigen::Vector3d::Zero();
            for (size_t k = 0; k < frames.skin[i].vertices.size(); ++k)
              x += frames.skin[i].weights[k] *
                   posed.row(frames.skin[i].vertices[k]).cast<double>().transpose();
            const Eigen::Vector3d e = pose.Apply(x) - frames.targets[f].col(i);
            r[3 * i] = e.x(), r[3 * i + 1] = e.y(), r[3 * i + 2] = e.z();
          }
        },
        &params);
    benchmark::DoNotOptimize(params.values.data());
    f = (f + 1) % frames.targets.size();
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MarkerFrameDenseBaseline)->Unit(benchmark::kMillisecond);

void BM_LandmarkFrameDenseBaseline(benchmark::State& state) {
  const Fixture& d = Data();
  DenseGaussNewton solver(d.rig);
  RigParams params = d.rig.Neutral();
  int f = 0;
  const std::vector<Landmark>& landmarks = d.rig.rest().landmarks;
  for (auto _ : state) {
    const RigidPose& pose = d.truth_2d[f];  // the baseline is given the pose
    solver.Solve(
        2 * kTrackedLandmarks,
        [&](const Positions& posed, double* r) {
          for (int i = 0; i < kTrackedLandmarks; ++i) {
            const Eigen::Vector3d x = posed.row(landmarks[i].vertex).cast<double>().transpose();
            const Eigen::Vector2d e =
                d.camera.camera.Project(pose.Apply(x)) - d.landmarks.At(f, i).cast<double>();
            r[2 * i] = e.x(), r[2 * i + 1] = e.y();
          }
        },
        &params);
    benchmark::DoNotOptimize(params.values.data());
    f = (f + 1) % d.landmarks.NumFrames();
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LandmarkFrameDenseBaseline)->Unit(benchmark::kMillisecond);

// A whole take through the facade (filter, actor calibration, head pose, solve, timeline).
void BM_MarkerTake(benchmark::State& state) {
  const Fixture& d = Data();
  for (auto _ : state) {
    const TakeSolution solution = SolveMarkerTake(d.markers, d.rig, d.set);
    benchmark::DoNotOptimize(solution.frames.data());
  }
  state.counters["frames"] = d.markers.NumFrames();
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * d.markers.NumFrames(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MarkerTake)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
