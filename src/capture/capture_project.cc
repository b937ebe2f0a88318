#include "facies/capture/capture_project.h"

#include <nlohmann/json.hpp>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies_internal/json_fields.h"

namespace facies {
namespace {

using internal::Field;

template <int N>
Eigen::Matrix<double, N, 1> Vector(const Field& value) {
  return value.AsVector<N>(std::to_string(N) + " numbers");
}

}  // namespace

CaptureProject ParseCaptureProject(std::string_view text, std::string_view source_view,
                                   const std::filesystem::path& folder) {
  const std::string source(source_view);
  const nlohmann::json document = internal::ParseJson(text, source);
  const Field root(document, source);
  if (!root.Has("facies_capture"))
    throw Error(source + ": expected a capture project ({\"facies_capture\": 1, ...})");
  root.Get("facies_capture").AsVersion(kCaptureProjectVersion);
  CaptureProject project;
  project.folder = folder;
  if (const auto refs = root.Find("reference_points")) {
    for (const auto& [name, value] : refs->Members("{name: [x, y, z]}"))
      project.reference_points[name] = Vector<3>(value);
  }
  const Field photos = root.Get("photos", "an array of photos");
  if (!photos.IsArray() || photos.Size() == 0) photos.Expected("an array of photos");
  for (const Field& p : photos.Elements("an array of photos")) {
    p.Object("{\"name\": ..., \"points\": {...}}");
    CapturePhoto photo;
    // An unnamed (or oddly named) photo is called by its place in the list.
    const std::optional<Field> name = p.Find("name");
    photo.name = name && name->IsString() ? name->AsString()
                                          : "photo " + std::to_string(project.photos.size());
    if (p.Has("image")) photo.image = p.String("image", std::nullopt, "a file name");
    const Field points = p.Get("points", "{name: [x, y]} (measured pixels)");
    for (const auto& [point, value] : points.Members("{name: [x, y]} (measured pixels)"))
      photo.pixels[point] = Vector<2>(value);
    project.photos.push_back(std::move(photo));
  }
  if (const auto o = root.Find("options")) {
    o->Object();
    for (const auto& [key, value] : {std::pair{"distortion", &project.calibration.distortion},
                                     std::pair{"refine", &project.calibration.refine},
                                     std::pair{"bundle_adjust", &project.bundle_adjust},
                                     std::pair{"ransac", &project.triangulation.ransac}}) {
      *value = o->Bool(key, *value);
    }
    try {
      project.calibration.Check();
    } catch (const Error& e) {
      o->Fail(e.what());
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
