// facies calibrate | triangulate | reconstruct PROJECT.json: photogrammetry from a capture
// project (docs/formats.md): cameras from reference points, 3D points from several photos,
// and a personal, rigged head fitted to the measured landmarks.
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands/commands.h"
#include "commands/common.h"
#include "facies/capture/capture_project.h"
#include "facies/capture/face_fit.h"
#include "facies/capture/texture.h"
#include "facies/capture/two_photo.h"
#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/image.h"
#include "facies/core/io/mesh_io.h"
#include "facies/core/names.h"
#include "facies/model/morphable_head.h"
#include "facies/rig/rig.h"
#include "facies/rig/rig_spec.h"

namespace facies::cli {
namespace {

using nlohmann::ordered_json;

struct CaptureOptions {
  std::string project;
  std::string output;
  std::string two_photo;  // "FRONT,SIDE": the uncalibrated two-photo method instead
};

ordered_json Rows(const Eigen::MatrixXd& m) {
  ordered_json rows = ordered_json::array();
  for (int r = 0; r < m.rows(); ++r) {
    ordered_json row = ordered_json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

void PrintCalibration(const CaptureProject& project, const CaptureSolution& solution) {
  for (size_t c = 0; c < project.photos.size(); ++c) {
    const CalibrationSummary& s = solution.calibrations[c];
    const Intrinsics& k = solution.cameras[c].intrinsics;
    std::printf("photo '%s': %zu reference points, %s; f = %.1f x %.1f px, centre (%.1f, %.1f)\n",
                project.photos[c].name.c_str(), s.residuals.size(), s.BriefReport().c_str(), k.fx,
                k.fy, k.cx, k.cy);
    // Each reference point's residual, largest first (a mismeasured point stands out).
    std::vector<std::pair<double, std::string>> residuals;
    size_t next = 0;  // the residuals come in the order the photo's points are listed
    for (const auto& [name, pixel] : project.photos[c].pixels) {
      if (project.reference_points.contains(name) && next < s.residuals.size())
        residuals.emplace_back(s.residuals[next++], name);
    }
    std::sort(residuals.rbegin(), residuals.rend());
    std::printf("  residuals (px):");
    for (const auto& [r, name] : residuals) std::printf(" %s %.2f", name.c_str(), r);
    std::printf("\n");
  }
}

void PrintPoints(const CaptureSolution& solution) {
  for (const std::string& warning : solution.warnings)
    std::fprintf(stderr, "facies: warning: %s\n", warning.c_str());
  if (solution.bundle_adjusted) std::printf("%s\n", solution.bundle.BriefReport().c_str());
  int flagged = 0;
  for (const auto& [name, p] : solution.points) {
    if (p.behind || p.small_angle) {
      std::printf("  %s: %s%s (widest angle between rays %.1f degrees)\n", name.c_str(),
                  p.behind ? "behind a camera " : "",
                  p.small_angle ? "poorly determined depth" : "", p.angle_deg);
      ++flagged;
    }
  }
  double sum = 0.0;
  int n = 0;
  for (const auto& [name, p] : solution.points) {
    for (double r : p.residuals) sum += r * r, ++n;
  }
  std::printf("%zu points triangulated, reprojection RMS %.3f px, %d flagged\n",
              solution.points.size(), n > 0 ? std::sqrt(sum / n) : 0.0, flagged);
}

void RunCalibrate(const CaptureOptions& o) {
  const CaptureProject project = ReadCaptureProject(o.project);
  CaptureProject calibrate_only = project;
  calibrate_only.bundle_adjust = false;
  const CaptureSolution solution = SolveCapture(calibrate_only);
  PrintCalibration(project, solution);
  if (o.output.empty()) return;
  CheckNotAnInput(o.output, {o.project});
  ordered_json cameras = ordered_json::array();
  for (size_t c = 0; c < project.photos.size(); ++c) {
    const Camera& camera = solution.cameras[c];
    cameras.push_back(
        {{"photo", project.photos[c].name},
         {"K", Rows(camera.intrinsics.K())},
         {"R", Rows(camera.rotation)},
         {"t", {camera.translation.x(), camera.translation.y(), camera.translation.z()}},
         {"distortion", {camera.distortion.k1, camera.distortion.k2}},
         {"P", Rows(camera.Projection())},
         {"rms_px", solution.calibrations[c].final_rms}});
  }
  WriteFileAtomically(o.output,
                      ordered_json{{"facies_cameras", 1}, {"cameras", cameras}}.dump(1) + "\n");
  std::printf("wrote %s\n", o.output.c_str());
}

// The two-photo method: x, y from the front photo and z, y from the side one, no cameras.
void RunTwoPhoto(const CaptureOptions& o, const CaptureProject& project) {
  const size_t comma = o.two_photo.find(',');
  if (comma == std::string::npos) throw Error("--two-photo: expected FRONT,SIDE (photo names)");
  const CapturePhoto* front = nullptr;
  const CapturePhoto* side = nullptr;
  std::vector<std::string> names;
  for (const CapturePhoto& photo : project.photos) {
    names.push_back(photo.name);
    if (photo.name == o.two_photo.substr(0, comma)) front = &photo;
    if (photo.name == o.two_photo.substr(comma + 1)) side = &photo;
  }
  if (front == nullptr)
    throw Error(UnknownNameMessage("photo", o.two_photo.substr(0, comma), names));
  if (side == nullptr)
    throw Error(UnknownNameMessage("photo", o.two_photo.substr(comma + 1), names));
  std::vector<TwoPhotoPoint> points;
  for (const auto& [name, pixel] : front->pixels) {
    const auto it = side->pixels.find(name);
    if (it != side->pixels.end()) points.push_back({name, pixel, it->second});
  }
  const TwoPhotoResult result = TwoPhotoReconstruct(points);
  std::printf(
      "two-photo method: %zu points in both photos; side scale %.4f; heights agree to "
      "%.2f px RMS (front-photo pixels; orthographic assumption, docs/capture.md)\n",
      points.size(), result.side_scale, result.y_rms);
  if (o.output.empty()) return;
  CheckNotAnInput(o.output, {o.project});
  ordered_json out = ordered_json::object();
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& x = result.points[i];
    out[points[i].name] = {{"x", {x.x(), x.y(), x.z()}}};
  }
  WriteFileAtomically(
      o.output,
      ordered_json{{"facies_points", 1}, {"units", "front-photo pixels"}, {"points", out}}.dump(1) +
          "\n");
  std::printf("wrote %s\n", o.output.c_str());
}

void RunTriangulate(const CaptureOptions& o) {
  const CaptureProject project = ReadCaptureProject(o.project);
  if (!o.two_photo.empty()) {
    RunTwoPhoto(o, project);
    return;
  }
  const CaptureSolution solution = SolveCapture(project);
  PrintCalibration(project, solution);
  PrintPoints(solution);
  if (o.output.empty()) return;
  CheckNotAnInput(o.output, {o.project});
  ordered_json points = ordered_json::object();
  for (const auto& [name, p] : solution.points) {
    ordered_json flags = ordered_json::array();
    if (p.behind) flags.push_back("behind");
    if (p.small_angle) flags.push_back("small_angle");
    points[name] = {{"x", {p.x_in_world.x(), p.x_in_world.y(), p.x_in_world.z()}},
                    {"rms_px", p.RmsResidual()},
                    {"angle_deg", p.angle_deg},
                    {"flags", flags}};
  }
  WriteFileAtomically(o.output,
                      ordered_json{{"facies_points", 1}, {"points", points}}.dump(1) + "\n");
  std::printf("wrote %s\n", o.output.c_str());
}

void RunReconstruct(const CaptureOptions& o) {
  MeshFormatForPath(o.output);  // an unknown extension fails before any work
  CheckNotAnInput(o.output, {o.project});
  const CaptureProject project = ReadCaptureProject(o.project);
  const CaptureSolution solution = SolveCapture(project);
  PrintCalibration(project, solution);
  PrintPoints(solution);
  const MorphableHead model = MorphableHead::Load();
  std::vector<MeasuredLandmark> landmarks;
  std::vector<std::string> names;
  for (const Landmark& l : model.neutral().landmarks) names.push_back(l.name);
  for (const auto& [name, p] : solution.points) {
    if (model.neutral().FindLandmark(name) == nullptr) {
      // Not a landmark: a typo is likelier than a deliberate extra point near a landmark name.
      const std::vector<std::string> close = CloseMatches(name, names, 1);
      if (!close.empty()) {
        std::fprintf(stderr,
                     "facies: warning: '%s' is not one of the 68 landmarks (did you mean '%s'?): "
                     "triangulated, not used for the head\n",
                     name.c_str(), close[0].c_str());
      }
      continue;
    }
    if (p.behind) {
      std::fprintf(stderr, "facies: warning: '%s' triangulates behind a camera: not used\n",
                   name.c_str());
      continue;
    }
    landmarks.push_back({name, p.x_in_world});
  }
  if (landmarks.size() < 4) {
    throw Error(o.project +
                ": a head needs at least 4 of the 68 landmarks (facies info "
                "--landmarks) measured in two photos or more; found " +
                std::to_string(landmarks.size()));
  }
  FaceFitSummary fit;
  Mesh head = FitPersonalHead(model, landmarks, {}, &fit);
  std::printf("fitted the head to %zu landmarks: %s\n", landmarks.size(),
              fit.BriefReport().c_str());
  const Rig rig = Rig::Build(DefaultRigSpec(), head);  // the default rig fits it
  // The skin's texture from the photos that have images, beside the mesh.
  std::vector<Image> images;
  std::vector<TexturePhoto> photos;
  images.reserve(project.photos.size());
  for (size_t c = 0; c < project.photos.size(); ++c) {
    if (project.photos[c].image.empty()) continue;
    try {
      images.push_back(ReadPng(project.folder / project.photos[c].image));
    } catch (const Error& e) {
      throw Error("photo '" + project.photos[c].name + "': " + e.what());
    }
    photos.push_back({&images.back(), solution.cameras[c]});
  }
  if (!photos.empty()) {
    std::vector<int32_t> skin;
    for (const char* part : {"face", "head_and_neck"}) {
      if (const Part* p = head.FindPart(part))
        skin.insert(skin.end(), p->faces.begin(), p->faces.end());
    }
    std::filesystem::path texture = o.output;
    texture.replace_extension(".png");
    CheckNotAnInput(texture, {o.project});
    TextureSummary summary;
    WritePng(BakeTexture(head, photos, skin, {}, &summary), texture);
    std::vector<bool> textured(head.materials.size(), false);
    for (int32_t f : skin) {
      if (!head.face_materials.empty() && head.face_materials[f] >= 0)
        textured[head.face_materials[f]] = true;
    }
    for (size_t m = 0; m < head.materials.size(); ++m) {
      if (!textured[m]) continue;
      head.materials[m].diffuse_map = texture.filename().string();
      head.materials[m].diffuse = Vec3f::Ones();  // the texture carries the colour
    }
    std::printf("wrote %s (%.0f%% of the skin seen in %zu photos, the rest filled in)\n",
                texture.c_str(), 100 * summary.seen, photos.size());
  }
  PrintNotes(WriteMesh(head, o.output));
  std::printf("wrote %s (%s vertices; the default rig fits it, face scale %.3f)\n",
              o.output.c_str(), WithThousands(head.NumVertices()).c_str(), rig.face_scale());
}

CLI::App* Add(CLI::App& app, const char* name, const char* help, void (*run)(const CaptureOptions&),
              bool output_required) {
  auto o = std::make_shared<CaptureOptions>();
  CLI::App* command = app.add_subcommand(name, help);
  command->add_option("project", o->project, "Capture project (.json, docs/formats.md)")
      ->required();
  auto* out = command->add_option("-o,--output", o->output, "Output file");
  if (output_required) out->required();
  if (std::string(name) == "triangulate") {
    command->add_option("--two-photo", o->two_photo,
                        "FRONT,SIDE: the uncalibrated two-photo method on these two photos");
  }
  command->callback([o, run] { run(*o); });
  return command;
}

}  // namespace

void AddCaptureCommands(CLI::App& app) {
  Add(app, "calibrate",
      "Calibrate each photo's camera from its reference points (DLT + refinement)", RunCalibrate,
      false);
  Add(app, "triangulate",
      "Calibrate, then triangulate every point seen in two photos or more (and bundle-adjust)",
      RunTriangulate, false);
  Add(app, "reconstruct",
      "Calibrate, triangulate and fit a personal, rigged head to the measured landmarks",
      RunReconstruct, true);
}

}  // namespace facies::cli
