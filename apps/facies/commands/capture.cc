// facies calibrate | triangulate | reconstruct PROJECT.json: photogrammetry from a capture
// project (docs/formats.md): cameras from reference points, 3D points from several photos,
// and a personal, rigged head fitted to the measured landmarks.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "commands/commands.h"
#include "commands/common.h"
#include "facies/capture/capture_documents.h"
#include "facies/capture/capture_project.h"
#include "facies/capture/reconstruct_head.h"
#include "facies/capture/two_photo.h"
#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/image.h"
#include "facies/core/io/mesh_io.h"

namespace facies::cli {
namespace {

struct CaptureOptions {
  std::string project;
  std::string output;
  std::string two_photo;  // "FRONT,SIDE": the uncalibrated two-photo method instead
};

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
  WriteFileAtomically(o.output, CamerasDocument(project, solution));
  std::printf("wrote %s\n", o.output.c_str());
}

// The two-photo method: x, y from the front photo and z, y from the side one, no cameras.
void RunTwoPhoto(const CaptureOptions& o, const CaptureProject& project) {
  const size_t comma = o.two_photo.find(',');
  if (comma == std::string::npos) throw Error("--two-photo: expected FRONT,SIDE (photo names)");
  const std::vector<TwoPhotoPoint> points =
      TwoPhotoPoints(project, o.two_photo.substr(0, comma), o.two_photo.substr(comma + 1));
  const TwoPhotoResult result = TwoPhotoReconstruct(points);
  std::printf(
      "two-photo method: %zu points in both photos; side scale %.4f; heights agree to "
      "%.2f px RMS (front-photo pixels; orthographic assumption, docs/capture.md)\n",
      points.size(), result.side_scale, result.y_rms);
  if (o.output.empty()) return;
  CheckNotAnInput(o.output, {o.project});
  WriteFileAtomically(o.output, PointsDocument(points, result));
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
  WriteFileAtomically(o.output, PointsDocument(solution));
  std::printf("wrote %s\n", o.output.c_str());
}

void RunReconstruct(const CaptureOptions& o) {
  MeshFormatForPath(o.output);  // an unknown extension fails before any work
  CheckNotAnInput(o.output, {o.project});
  const CaptureProject project = ReadCaptureProject(o.project);
  const CaptureSolution solution = SolveCapture(project);
  PrintCalibration(project, solution);
  PrintPoints(solution);
  // The skin's texture beside the mesh, when the photos have images.
  std::filesystem::path texture = o.output;
  texture.replace_extension(".png");
  ReconstructOptions options;
  options.texture_file = texture.filename().string();
  const bool textured = std::any_of(project.photos.begin(), project.photos.end(),
                                    [](const CapturePhoto& p) { return !p.image.empty(); });
  if (textured) CheckNotAnInput(texture, {o.project});
  PersonalHead head;
  try {
    head = ReconstructHead(project, solution, options);
  } catch (const Error& e) {
    throw Error(o.project + ": " + e.what());
  }
  const ReconstructSummary& summary = head.summary;
  for (const std::string& warning : summary.warnings)
    std::fprintf(stderr, "facies: warning: %s\n", warning.c_str());
  std::printf("fitted the head to %d landmarks: %s\n", summary.landmarks,
              summary.fit.BriefReport().c_str());
  if (!head.texture.rgb.empty()) {
    WritePng(head.texture, texture);
    std::printf("wrote %s (%.0f%% of the skin seen in %d photos, the rest filled in)\n",
                texture.c_str(), 100 * summary.texture.seen, summary.textured_photos);
  }
  PrintNotes(WriteMesh(head.mesh, o.output));
  std::printf("wrote %s (%s vertices; the default rig fits it, face scale %.3f)\n",
              o.output.c_str(), WithThousands(head.mesh.NumVertices()).c_str(), summary.face_scale);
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
