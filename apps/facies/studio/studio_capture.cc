#include "studio/studio_capture.h"

#include <algorithm>

#include "facies/capture/capture_project.h"
#include "facies/capture/reconstruct_head.h"
#include "facies/core/error.h"
#include "facies/core/image.h"
#include "facies/core/io/mesh_io.h"
#include "studio/http_error.h"

namespace facies::studio {

namespace {

std::string Field(const nlohmann::json& request, const char* field) {
  if (!request.is_object() || !request.contains(field) || !request[field].is_string()) {
    throw Error(std::string(field) + ": expected a file name in the project");
  }
  return request[field].get<std::string>();
}

// The capture project, read only when it and every photo it names are in the studio's project
// (a project file may name "../../x.png"; the reader would open it).
CaptureProject ReadInside(const ProjectDir& project, const std::string& path) {
  const std::filesystem::path file = project.Existing(path);
  CaptureProject capture = ReadCaptureProject(file);
  const std::string folder = project.Relative(file.parent_path());
  for (const CapturePhoto& photo : capture.photos) {
    if (photo.image.empty()) continue;
    const std::string relative =
        folder.empty() || folder == "." ? photo.image : folder + "/" + photo.image;
    project.Existing(relative);  // 403 outside the project, 404 missing
  }
  return capture;
}

}  // namespace

nlohmann::json SolveCaptureProject(const ProjectDir& project, const nlohmann::json& request) {
  const CaptureProject capture = ReadInside(project, Field(request, "path"));
  const CaptureSolution solution = SolveCapture(capture);
  nlohmann::json photos = nlohmann::json::array();
  for (size_t c = 0; c < capture.photos.size(); ++c) {
    const CalibrationSummary& s = solution.calibrations[c];
    nlohmann::json residuals = nlohmann::json::object();
    size_t next = 0;  // the residuals come in the order of the photo's reference points
    for (const auto& [name, pixel] : capture.photos[c].pixels) {
      if (capture.reference_points.contains(name) && next < s.residuals.size()) {
        residuals[name] = s.residuals[next++];
      }
    }
    photos.push_back(
        {{"name", capture.photos[c].name}, {"rms_px", s.final_rms}, {"residuals", residuals}});
  }
  nlohmann::json points = nlohmann::json::object();
  for (const auto& [name, p] : solution.points) {
    points[name] = {{"rms_px", p.RmsResidual()},
                    {"angle_deg", p.angle_deg},
                    {"behind", p.behind},
                    {"small_angle", p.small_angle}};
  }
  return {{"photos", photos}, {"points", points}, {"warnings", solution.warnings}};
}

nlohmann::json ReconstructCaptureProject(const ProjectDir& project, const nlohmann::json& request) {
  const std::string output = Field(request, "output");
  MeshFormatForPath(output);  // an unknown extension fails before any work
  const bool overwrite = request.contains("overwrite") && request["overwrite"].is_boolean() &&
                         request["overwrite"].get<bool>();
  const CaptureProject capture = ReadInside(project, Field(request, "path"));
  const std::filesystem::path mesh_file = project.Create(output, overwrite);
  std::filesystem::path texture_file = mesh_file;
  texture_file.replace_extension(".png");
  const bool textured = std::any_of(capture.photos.begin(), capture.photos.end(),
                                    [](const CapturePhoto& p) { return !p.image.empty(); });
  if (textured) project.Create(project.Relative(texture_file), overwrite);
  ReconstructOptions options;
  options.texture_file = texture_file.filename().string();
  const PersonalHead head = ReconstructHead(capture, options);
  nlohmann::json files = nlohmann::json::array();
  if (!head.texture.rgb.empty()) {
    WritePng(head.texture, texture_file);
    files.push_back(project.Relative(texture_file));
  }
  const std::vector<std::string> notes = WriteMesh(head.mesh, mesh_file);
  files.insert(files.begin(), project.Relative(mesh_file));
  std::vector<std::string> warnings = head.summary.warnings;
  warnings.insert(warnings.end(), notes.begin(), notes.end());
  return {{"files", files},
          {"landmarks", head.summary.landmarks},
          {"fit", head.summary.fit.BriefReport()},
          {"warnings", warnings}};
}

}  // namespace facies::studio
