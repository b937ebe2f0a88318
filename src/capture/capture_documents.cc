#include "facies/capture/capture_documents.h"

#include <nlohmann/json.hpp>

#include "facies/core/check.h"

namespace facies {
namespace {

using nlohmann::ordered_json;

ordered_json Rows(const Eigen::MatrixXd& m) {
  ordered_json rows = ordered_json::array();
  for (int r = 0; r < m.rows(); ++r) {
    ordered_json row = ordered_json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

ordered_json Point(const Eigen::Vector3d& x) { return {x.x(), x.y(), x.z()}; }

}  // namespace

std::string CamerasDocument(const CaptureProject& project, const CaptureSolution& solution) {
  FACIES_CHECK(solution.cameras.size() == project.photos.size() &&
               solution.calibrations.size() == project.photos.size());
  ordered_json cameras = ordered_json::array();
  for (size_t c = 0; c < project.photos.size(); ++c) {
    const Camera& camera = solution.cameras[c];
    cameras.push_back({{"photo", project.photos[c].name},
                       {"K", Rows(camera.intrinsics.K())},
                       {"R", Rows(camera.rotation)},
                       {"t", Point(camera.translation)},
                       {"distortion", {camera.distortion.k1, camera.distortion.k2}},
                       {"P", Rows(camera.Projection())},
                       {"rms_px", solution.calibrations[c].final_rms}});
  }
  return ordered_json{{"facies_cameras", 1}, {"cameras", cameras}}.dump(1) + "\n";
}

std::string PointsDocument(const CaptureSolution& solution) {
  ordered_json points = ordered_json::object();
  for (const auto& [name, p] : solution.points) {
    ordered_json flags = ordered_json::array();
    if (p.behind) flags.push_back("behind");
    if (p.small_angle) flags.push_back("small_angle");
    points[name] = {{"x", Point(p.x_in_world)},
                    {"rms_px", p.RmsResidual()},
                    {"angle_deg", p.angle_deg},
                    {"flags", flags}};
  }
  return ordered_json{{"facies_points", 1}, {"points", points}}.dump(1) + "\n";
}

std::string PointsDocument(const std::vector<TwoPhotoPoint>& points, const TwoPhotoResult& result) {
  FACIES_CHECK(points.size() == result.points.size());
  ordered_json out = ordered_json::object();
  for (size_t i = 0; i < points.size(); ++i) out[points[i].name] = {{"x", Point(result.points[i])}};
  return ordered_json{{"facies_points", 1}, {"units", "front-photo pixels"}, {"points", out}}.dump(
             1) +
         "\n";
}

}  // namespace facies
