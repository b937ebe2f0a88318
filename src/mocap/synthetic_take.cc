#include "facies/mocap/synthetic_take.h"

#include <cmath>
#include <random>

#include "facies/anim/animation_io.h"
#include "facies/core/error.h"

namespace facies {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The head's extra motion at time t: slow, smooth, different periods on each axis.
RigidPose HeadMotion(double t, const SyntheticTakeOptions& options, double units_per_mm) {
  const double turn = options.head_turn_deg * kPi / 180.0;
  RigidPose pose;
  pose.rotation =
      (Eigen::AngleAxisd(turn * std::sin(2 * kPi * t / 3.1), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(0.5 * turn * std::sin(2 * kPi * t / 2.3 + 1.0), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const double sway = options.head_sway_mm * units_per_mm;
  pose.translation =
      sway * Eigen::Vector3d(std::sin(2 * kPi * t / 2.7), 0.3 * std::sin(2 * kPi * t / 1.9),
                             0.5 * std::cos(2 * kPi * t / 3.7));
  return pose;
}

double MmPerUnit(const Rig& rig) { return 1000.0 * rig.rest().MetersPerUnitOrCm(); }

void CheckOptions(const SyntheticTakeOptions& options) {
  if (!(options.rate >= 1.0 && options.rate <= 1000.0)) throw Error("rate: must be in 1..1000");
  if (!(options.noise >= 0) || !std::isfinite(options.noise)) throw Error("noise: must be >= 0");
  if (!(options.dropout >= 0 && options.dropout < 1)) throw Error("dropout: must be in [0, 1)");
}

}  // namespace

Eigen::Matrix3d FacingCamera() { return Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal(); }

MarkerTake SampleMarkerTake(const Animation& animation, const Rig& rig, const MarkerSet& set,
                            const SyntheticTakeOptions& options, std::vector<RigidPose>* poses) {
  CheckOptions(options);
  const double mm = MmPerUnit(rig);
  MarkerTake take;
  take.rate = options.rate;
  take.meters_per_unit = 0.001;
  for (const MarkerPlacement& m : set.markers) take.labels.push_back(m.name);
  std::vector<bool> occluded(set.markers.size(), false);
  for (const std::string& name : options.occluded) {
    const int m = take.FindMarker(name);
    if (m < 0) throw Error("occluded: no marker '" + name + "' in the marker set");
    occluded[m] = true;
  }
  std::mt19937_64 random(options.seed);
  std::normal_distribution<double> noise(0.0, options.noise);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const Positions& normals = rig.rest_normals();
  if (poses != nullptr) poses->clear();
  ForEachPosedFrame(animation, rig, options.rate, {}, [&](int frame, const Positions& posed) {
    const double t = frame / options.rate;
    const RigidPose world = HeadMotion(t, options, 1.0);  // world_from_rig, in mm
    if (poses != nullptr) poses->push_back(world);
    for (size_t m = 0; m < set.markers.size(); ++m) {
      const MarkerPlacement& marker = set.markers[m];
      Eigen::Vector3d p = marker.point.cast<double>();
      if (!marker.vertices.empty()) {
        p.setZero();
        Eigen::Vector3d n = Eigen::Vector3d::Zero();
        for (size_t k = 0; k < marker.vertices.size(); ++k) {
          p += marker.weights[k] * posed.row(marker.vertices[k]).cast<double>().transpose();
          n += marker.weights[k] * normals.row(marker.vertices[k]).cast<double>().transpose();
        }
        if (n.norm() > 0) p += marker.height * n.normalized();
      }
      Eigen::Vector3d x = world.rotation * (mm * p) + world.translation;
      for (int k = 0; k < 3; ++k) x(k) += noise(random);
      const bool lost = (occluded[m] && t >= options.occluded_from && t < options.occluded_to) ||
                        uniform(random) < options.dropout;
      take.positions.push_back(lost ? Vec3f::Constant(NAN) : x.cast<float>().eval());
      take.residuals.push_back(lost ? -1.0f : static_cast<float>(options.noise));
    }
  });
  return take;
}

LandmarkTake SampleLandmarkTake(const Animation& animation, const Rig& rig,
                                const TrackingCamera& camera, double distance,
                                const SyntheticTakeOptions& options,
                                std::vector<RigidPose>* poses) {
  CheckOptions(options);
  const std::vector<Landmark>& landmarks = rig.rest().landmarks;
  if (landmarks.size() != static_cast<size_t>(kTrackedLandmarks))
    throw Error("the rig's head needs its 68 landmarks for a tracker's take, it has " +
                std::to_string(landmarks.size()));
  LandmarkTake take;
  take.rate = options.rate;
  std::mt19937_64 random(options.seed);
  std::normal_distribution<double> noise(0.0, options.noise);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  if (poses != nullptr) poses->clear();
  const double units_per_mm = 1.0 / MmPerUnit(rig);
  ForEachPosedFrame(animation, rig, options.rate, {}, [&](int frame, const Positions& posed) {
    const double t = frame / options.rate;
    const RigidPose motion = HeadMotion(t, options, units_per_mm);
    RigidPose head;  // camera_from_rig
    head.rotation = FacingCamera() * motion.rotation;
    head.translation = FacingCamera() * motion.translation + Eigen::Vector3d(0, 0, distance);
    if (poses != nullptr) poses->push_back(head);
    take.times.push_back(t);
    take.confidence.push_back(1.0f);
    for (int i = 0; i < kTrackedLandmarks; ++i) {
      const Eigen::Vector3d p = posed.row(landmarks[i].vertex).cast<double>().transpose();
      Eigen::Vector2d pixel = camera.camera.Project(head.Apply(p));
      pixel += Eigen::Vector2d(noise(random), noise(random));
      const bool lost = uniform(random) < options.dropout;
      take.points.push_back(lost ? Vec2f::Constant(NAN) : pixel.cast<float>().eval());
    }
  });
  return take;
}

}  // namespace facies
