#include "support/synthetic_capture.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace facies::test {

SyntheticCapture MakeSyntheticCapture(const Mesh& head, const SyntheticOptions& options) {
  SyntheticCapture out;
  std::mt19937_64 rng(options.seed);
  const Part* face = head.FindPart("face");
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (int v : face->vertices) centre += head.positions.row(v).cast<double>().transpose();
  centre /= static_cast<double>(face->vertices.size());
  const Intrinsics k{options.focal_px, options.focal_px * 1.002, 640.0, 480.0, 0.0};
  for (int c = 0; c < options.num_cameras; ++c) {
    const double t = options.num_cameras == 1 ? 0.5 : c / (options.num_cameras - 1.0);
    const double yaw = (t - 0.5) * options.spread_deg * M_PI / 180.0;
    const double pitch = (c % 2 == 0 ? 8.0 : -5.0) * M_PI / 180.0;
    const Eigen::Vector3d eye =
        centre + options.distance * Eigen::Vector3d(std::sin(yaw) * std::cos(pitch),
                                                    std::sin(pitch),
                                                    std::cos(yaw) * std::cos(pitch));
    out.cameras.push_back(Camera::LookAt(k, eye, centre, Eigen::Vector3d::UnitY()));
  }
  if (options.landmarks) {
    for (const Landmark& l : head.landmarks)
      out.points.push_back(head.positions.row(l.vertex).cast<double>().transpose());
  }
  // Distinct random vertices of the face skin (not the landmarks' own).
  std::vector<int32_t> pool = face->vertices;
  std::shuffle(pool.begin(), pool.end(), rng);
  for (int32_t v : pool) {
    if (static_cast<int>(out.points.size()) >=
        (options.landmarks ? 68 : 0) + options.num_random_points)
      break;
    const bool landmark = std::any_of(head.landmarks.begin(), head.landmarks.end(),
                                      [&](const Landmark& l) { return l.vertex == v; });
    if (!landmark) out.points.push_back(head.positions.row(v).cast<double>().transpose());
  }
  std::normal_distribution<double> noise(0.0, options.noise_px);
  for (size_t c = 0; c < out.cameras.size(); ++c) {
    for (size_t p = 0; p < out.points.size(); ++p) {
      const Camera& camera = out.cameras[c];
      // Seen when in front and facing the camera loosely (the far side of the head is not).
      const Eigen::Vector3d to_camera = (camera.Centre() - out.points[p]).normalized();
      const Eigen::Vector3d outward = (out.points[p] - centre).normalized();
      if (!camera.InFront(out.points[p]) || to_camera.dot(outward) < 0.1) continue;
      const Eigen::Vector2d pixel = camera.Project(out.points[p]);
      out.true_pixels.push_back(pixel);
      out.observations.push_back({static_cast<int>(c), static_cast<int>(p),
                                  pixel + Eigen::Vector2d(noise(rng), noise(rng))});
    }
  }
  return out;
}

}  // namespace facies::test
