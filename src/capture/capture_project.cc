#include "facies/capture/capture_project.h"

#include <nlohmann/json.hpp>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/json_text.h"

namespace facies {
namespace {

using nlohmann::json;

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw Error(where + ": " + what);
}

template <int N>
Eigen::Matrix<double, N, 1> Vector(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != N) Fail(where, "expected " + std::to_string(N) + " numbers");
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) {
    if (!j[i].is_number()) Fail(where, "expected " + std::to_string(N) + " numbers");
    out(i) = j[i].get<double>();
  }
  if (!out.allFinite()) Fail(where, "not finite");
  return out;
}

}  // namespace

CaptureProject ParseCaptureProject(std::string_view text, std::string_view source_view,
                                   const std::filesystem::path& folder) {
  const std::string source(source_view);
  CheckJsonNesting(text, source);
  const json root = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded()) Fail(source, "not valid JSON");
  if (!root.is_object() || !root.contains("facies_capture"))
    Fail(source, "expected a capture project ({\"facies_capture\": 1, ...})");
  if (!root["facies_capture"].is_number_integer() ||
      root["facies_capture"].get<int>() != kCaptureProjectVersion) {
    Fail(source, "facies_capture: version " + root["facies_capture"].dump() +
                     " is not one this facies reads (1)");
  }
  CaptureProject project;
  project.folder = folder;
  if (root.contains("reference_points")) {
    const json& refs = root["reference_points"];
    if (!refs.is_object()) Fail(source, "reference_points: expected {name: [x, y, z]}");
    for (const auto& [name, value] : refs.items())
      project.reference_points[name] = Vector<3>(value, source + ": reference_points." + name);
  }
  if (!root.contains("photos") || !root["photos"].is_array() || root["photos"].empty())
    Fail(source, "photos: expected an array of photos");
  const json& photos = root["photos"];
  for (size_t i = 0; i < photos.size(); ++i) {
    const json& p = photos[i];
    const std::string where = source + ": photos[" + std::to_string(i) + "]";
    if (!p.is_object()) Fail(where, "expected {\"name\": ..., \"points\": {...}}");
    CapturePhoto photo;
    photo.name = p.contains("name") && p["name"].is_string() ? p["name"].get<std::string>()
                                                             : "photo " + std::to_string(i);
    if (p.contains("image")) {
      if (!p["image"].is_string()) Fail(where, "image: expected a file name");
      photo.image = p["image"].get<std::string>();
    }
    if (!p.contains("points") || !p["points"].is_object())
      Fail(where, "points: expected {name: [x, y]} (measured pixels)");
    for (const auto& [name, value] : p["points"].items())
      photo.pixels[name] = Vector<2>(value, where + ".points." + name);
    project.photos.push_back(std::move(photo));
  }
  if (root.contains("options")) {
    const json& o = root["options"];
    const std::string where = source + ": options";
    if (!o.is_object()) Fail(where, "expected an object");
    auto flag = [&](const char* name, bool* value) {
      if (!o.contains(name)) return;
      if (!o[name].is_boolean()) Fail(where + "." + name, "expected true or false");
      *value = o[name].get<bool>();
    };
    flag("distortion", &project.calibration.distortion);
    flag("refine", &project.calibration.refine);
    flag("bundle_adjust", &project.bundle_adjust);
    flag("ransac", &project.triangulation.ransac);
    try {
      project.calibration.Check();
    } catch (const Error& e) {
      Fail(where, e.what());
    }
  }
  return project;
}

CaptureProject ReadCaptureProject(const std::filesystem::path& path) {
  return ParseCaptureProject(ReadFileToString(path), path.string(), path.parent_path());
}

CaptureSolution SolveCapture(const CaptureProject& project) {
  CaptureSolution out;
  for (const CapturePhoto& photo : project.photos) {
    std::vector<Correspondence> points;
    for (const auto& [name, pixel] : photo.pixels) {
      const auto ref = project.reference_points.find(name);
      if (ref != project.reference_points.end()) points.push_back({ref->second, pixel, name});
    }
    CalibrationSummary summary;
    try {
      out.cameras.push_back(Calibrate(points, project.calibration, &summary));
    } catch (const Error& e) {
      throw Error("photo '" + photo.name + "': " + e.what());
    }
    out.calibrations.push_back(summary);
  }
  // The other named points, by name, with the photos that show them.
  std::map<std::string, std::vector<Observation>> seen;
  for (size_t c = 0; c < project.photos.size(); ++c) {
    for (const auto& [name, pixel] : project.photos[c].pixels) {
      if (!project.reference_points.contains(name))
        seen[name].push_back({static_cast<int>(c), pixel});
    }
  }
  for (const auto& [name, observations] : seen) {
    if (observations.size() >= 2) {
      out.points[name] = TriangulatePoint(out.cameras, observations, project.triangulation);
    } else {
      out.warnings.push_back("'" + name + "' is measured in only one photo ('" +
                             project.photos[observations[0].camera].name + "'): skipped");
    }
  }
  if (project.bundle_adjust && !out.points.empty()) {
    std::vector<Eigen::Vector3d> positions;
    std::vector<PointObservation> observations;
    BundleOptions options;
    std::map<std::string, int> index;
    for (const auto& [name, x] : project.reference_points) {
      index[name] = static_cast<int>(positions.size());
      options.fixed_points.push_back(index[name]);
      positions.push_back(x);
    }
    for (const auto& [name, point] : out.points) {
      index[name] = static_cast<int>(positions.size());
      positions.push_back(point.x_in_world);
    }
    for (size_t c = 0; c < project.photos.size(); ++c) {
      for (const auto& [name, pixel] : project.photos[c].pixels) {
        // Only reference points and triangulated points are indexed.
        const auto it = index.find(name);
        if (it != index.end()) observations.push_back({static_cast<int>(c), it->second, pixel});
      }
    }
    out.bundle = BundleAdjust(observations, &out.cameras, &positions, options);
    out.bundle_adjusted = true;
    for (auto& [name, point] : out.points) {
      point.x_in_world = positions[index[name]];
      point.residuals.clear();
      for (const Observation& o : seen[name])
        point.residuals.push_back(
            (out.cameras[o.camera].Project(point.x_in_world) - o.pixel).norm());
    }
  }
  return out;
}

}  // namespace facies
