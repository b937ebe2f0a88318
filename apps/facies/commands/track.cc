// facies track TAKE -o OUT: performance-driven animation. A marker take (C3D, TRC, CSV) with
// its marker set, or a face tracker's 2D landmarks (OpenFace CSV, 68-point CSV/JSON) with its
// camera, solved into the rig's parameters (docs/mocap.md) and written in any animation
// format, on the built-in head or retargeted to another (--mesh).
// facies markers SCENE -o TAKE.c3d: the markers of an animation, as a capture system would
// record them (noise, lost samples, head motion), to try a capture pipeline with.
#include <cstdio>
#include <memory>
#include <optional>
#include <string_view>

#include "commands/animation_output.h"
#include "commands/commands.h"
#include "commands/common.h"
#include "commands/progress.h"
#include "commands/rig_common.h"
#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/mocap/landmark_take.h"
#include "facies/mocap/lip_contact.h"
#include "facies/mocap/marker_io.h"
#include "facies/mocap/marker_set.h"
#include "facies/mocap/synthetic_take.h"
#include "facies/mocap/take_solve.h"
#include "facies/mocap/tracking_camera.h"
#include "facies/model/morphable_head.h"

namespace facies::cli {
namespace {

struct TrackOptions {
  std::string input;
  std::string kind = "auto";
  std::string markers;
  int neutral_frame = 0;
  std::string camera;
  std::string video_size;
  std::string mesh;
  std::string rig;
  double fps = 0.0;
  std::string targets;
  bool quantize = false;
  double filter_hz = -1.0;  // by the take
  double smoothness = -1.0, sparsity = -1.0;
  bool no_head = false;
  bool no_identity = false;
  std::string report;
  std::string backend = "auto";
  std::string output;
};

// Landmarks or markers: by extension, and for CSV by its header (a tracker's has x_0). A CSV
// read to look at its header is kept in `text`, for the reader.
bool IsLandmarkTake(const TrackOptions& options, std::optional<std::string>* text) {
  if (options.kind != "auto") return options.kind == "landmarks";
  const std::filesystem::path path(options.input);
  std::string extension = path.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".json") return true;
  if (extension != ".csv") return false;
  *text = ReadFileToString(path);
  const std::string_view header = std::string_view(**text).substr(0, 1 << 16);
  return header.find("x_0") != std::string_view::npos &&
         header.find("y_0") != std::string_view::npos;
}

TrackingCamera CameraFor(const TrackOptions& options) {
  if (!options.camera.empty() && !options.video_size.empty())
    throw Error("--video-size: the camera file (--camera) says the video's size; give one");
  if (!options.camera.empty()) return ReadTrackingCamera(options.camera);
  int width = 640, height = 480;  // OpenFace's assumption without a calibration
  if (!options.video_size.empty()) {
    const size_t x = options.video_size.find('x');
    if (x == std::string::npos || !ParseWhole(options.video_size.substr(0, x), &width) ||
        !ParseWhole(options.video_size.substr(x + 1), &height) || width < 1 || height < 1 ||
        width > limits::kMaxImageSide || height > limits::kMaxImageSide)
      throw Error("--video-size: expected WIDTHxHEIGHT in pixels (e.g. 1280x720), got '" +
                  Excerpt(options.video_size) + "'");
  }
  return DefaultTrackingCamera(width, height);
}

void RunTrack(const TrackOptions& options) {
  AnimationWriteOptions write;
  write.fps = options.fps;
  ParseTargets(options.targets, &write);
  write.quantize = options.quantize;
  const std::vector<std::string> inputs = {options.input, options.markers, options.camera,
                                           options.mesh,  options.rig,     options.report};
  CheckNotAnInput(options.output,
                  {options.input, options.markers, options.camera, options.mesh, options.rig});
  if (!options.report.empty()) {
    CheckNotAnInput(options.report, {options.input, options.markers, options.camera, options.mesh,
                                     options.rig, options.output});
    CheckOutputFolder(options.report);
    // Neither file exists yet, so CheckNotAnInput cannot tell them apart by identity.
    if (std::filesystem::weakly_canonical(std::filesystem::absolute(options.report)) ==
        std::filesystem::weakly_canonical(std::filesystem::absolute(options.output)))
      throw Error("--report: '" + options.report + "' is also the output (-o)");
  }
  const std::string format =
      AnimationFormatFor(options.output, write, CliAnimationFormats()).name();
  if (format == "wav" || format == "tsv" || format == "rhubarb-json")
    throw Error(options.output + ": a take has no " +
                (format == "wav" ? std::string("sound") : std::string("spoken phonemes")) +
                " to write as " + format + " (write .glb, .json, .csv, .pc2, .obj or .mp4)");
  const bool video = format == "mp4";
  CheckOutputFolder(options.output);
  // The head to drive, before the solve: a bad --mesh fails at once.
  const Rig solve_rig = LoadRig("", options.rig);
  const Rig rig = options.mesh.empty() ? solve_rig : LoadRig(options.mesh, options.rig);

  // The solve runs on the built-in head with the rig (the actor's own head fitted from the
  // neutral frame); the result drives the output head.
  TakeSolveOptions solve;
  solve.filter_hz = options.filter_hz;
  solve.actor.neutral_frame = options.neutral_frame;
  solve.actor.identity = !options.no_identity;
  solve.head_tracks = !options.no_head;
  if (options.smoothness >= 0) solve.solve.smoothness = options.smoothness;
  if (options.sparsity >= 0) solve.solve.sparsity = options.sparsity;
  std::unique_ptr<Progress> bar;
  solve.progress = [&](int done, int total) {
    if (done == 0) {
      bar = std::make_unique<Progress>("solving", total);
    } else {
      bar->Update(done);
    }
  };
  // The solve's own errors are about the take (too few markers, a neutral frame past its end):
  // they name it.
  const auto naming_the_take = [&](const auto& solve_it) {
    try {
      return solve_it();
    } catch (const Error& e) {
      const std::string what = e.what();
      if (what.starts_with(options.input)) throw;
      throw Error(options.input + ": " + what);
    }
  };
  const auto check_neutral = [&](int frames) {
    if (options.neutral_frame >= frames)
      throw Error(options.input + ": --neutral-frame " + std::to_string(options.neutral_frame) +
                  ": the take has " + std::to_string(frames) + " frames (0.." +
                  std::to_string(frames - 1) + ")");
  };
  TakeSolution solution = [&] {
    std::optional<std::string> text;
    if (IsLandmarkTake(options, &text)) {
      if (!options.markers.empty())
        throw Error("--markers: a landmark take has the tracker's 68 points; no marker set");
      const LandmarkTake take =
          text ? LandmarkTakeFromCsv(*text, options.input) : ReadLandmarkTake(options.input);
      check_neutral(take.NumFrames());
      const TrackingCamera camera = CameraFor(options);
      return naming_the_take([&] { return SolveLandmarkTake(take, solve_rig, camera, solve); });
    }
    if (!options.camera.empty() || !options.video_size.empty())
      throw Error("--camera and --video-size are for landmark takes; this is a marker take");
    const MarkerTake take =
        text ? MarkerTakeFromCsv(*text, options.input) : ReadMarkerTake(options.input);
    check_neutral(take.NumFrames());
    const MarkerSet set = options.markers.empty()
                              ? DefaultMarkerSet(solve_rig.rest())
                              : ReadMarkerSet(options.markers, solve_rig.rest());
    std::unique_ptr<MorphableHead> model;
    if (solve.actor.identity && solve.actor.neutral_frame >= 0)
      model = std::make_unique<MorphableHead>(MorphableHead::Load());
    return naming_the_take(
        [&] { return SolveMarkerTake(take, solve_rig, set, solve, model.get()); });
  }();
  std::printf("%s\n", solution.Summary().c_str());
  if (solution.actor.calibrated) {
    std::printf("actor: neutral markers %.2f mm from the head, %.2f mm after fitting the %s\n",
                solution.actor.rms_before_mm, solution.actor.rms_after_mm,
                solution.actor.identity_fitted ? "identity" : "head");
  }
  for (const std::string& label : solution.actor.unused)
    std::fprintf(stderr, "facies: note: marker '%s' is not in the marker set; left out\n",
                 label.c_str());
  for (const std::string& label : solution.actor.never_seen)
    std::fprintf(stderr, "facies: note: marker '%s' has no valid sample in the take; left out\n",
                 label.c_str());
  if (!options.mesh.empty()) {
    // Another head: where the lips touch on the actor's, they are sealed on this one too.
    const Timeline& solved = solution.animation.timeline;
    solution.animation.timeline = KeepLipContacts(solved, solved.fps, *solution.actor_rig, rig);
  }
#if FACIES_WITH_RENDER
  std::unique_ptr<Renderer> renderer;
  if (video) renderer = std::make_unique<Renderer>(RenderBackendFromString(options.backend));
  const AnimationFormats formats = CliAnimationFormats({}, renderer.get());
#else
  const AnimationFormats formats = CliAnimationFormats();
#endif
  WriteAnimationFile(solution.animation, rig, options.output, write, formats, inputs, video);
  // Last, so that a take whose animation could not be written leaves no report behind.
  if (!options.report.empty()) {
    WriteFileAtomically(options.report, solution.FrameTable());
    std::printf("wrote %s (%zu frames)\n", options.report.c_str(), solution.frames.size());
  }
}

struct MarkersOptions {
  std::string input;
  std::string markers;
  std::string mesh;
  std::string rig;
  double rate = 120.0;
  double noise = 0.5;
  double dropout = 0.0;
  double head_turn = 0.0;
  double head_sway = 0.0;
  uint64_t seed = 1;
  std::string output;
};

void RunMarkers(const MarkersOptions& options) {
  CheckNotAnInput(options.output, {options.input, options.markers, options.mesh, options.rig});
  CheckOutputFolder(options.output);
  const Rig rig = LoadRig(options.mesh, options.rig);
  const MarkerSet set = options.markers.empty() ? DefaultMarkerSet(rig.rest())
                                                : ReadMarkerSet(options.markers, rig.rest());
  const Animation animation = ReadAnimation(options.input, rig);
  SyntheticTakeOptions take;
  take.rate = options.rate;
  take.noise = options.noise;
  take.dropout = options.dropout;
  take.head_turn_deg = options.head_turn;
  take.head_sway_mm = options.head_sway;
  take.seed = options.seed;
  const MarkerTake markers = SampleMarkerTake(animation, rig, set, take);
  WriteMarkerTake(markers, options.output);
  std::printf("wrote %s (%d markers, %d frames at %s fps)\n", options.output.c_str(),
              markers.NumMarkers(), markers.NumFrames(), FormatNumber(markers.rate).c_str());
}

}  // namespace

void AddTrackCommand(CLI::App& app) {
  auto options = std::make_shared<TrackOptions>();
  CLI::App* command = app.add_subcommand(
      "track",
      "Solve a motion-capture take (C3D, TRC or CSV markers) or a face tracker's 2D landmarks "
      "(OpenFace CSV, 68-point CSV or JSON) into the rig's muscles, and write the animation");
  command->add_option("input", options->input, "The take (.c3d, .trc, .csv, .json)")->required();
  command
      ->add_option("--kind", options->kind,
                   "What the take holds: auto (by extension and header), markers or landmarks")
      ->check(CLI::IsMember({"auto", "markers", "landmarks"}));
  command->add_option("--markers", options->markers,
                      "Marker set (JSON; docs/formats.md; default: the 30-marker face layout)");
  command
      ->add_option("--neutral-frame", options->neutral_frame,
                   "Frame (from 0) where the actor holds a neutral face, to fit their head; "
                   "-1: none (default 0)")
      ->check(WholeNumber(-1, 100000000));
  command->add_option("--camera", options->camera,
                      "Landmark takes: the camera (facies_camera JSON or calibrate's cameras)");
  command->add_option("--video-size", options->video_size,
                      "Landmark takes without --camera: the video's WxH (default 640x480, a "
                      "50-degree lens)");
  command->add_option("--mesh", options->mesh,
                      "Head to drive (default: the built-in head); rigged with --rig");
  command->add_option("--rig", options->rig, "Rig file (default: the built-in head's rig)");
  command->add_option("--fps", options->fps, "Frame rate of the output (default: the take's)")
      ->check(FiniteNumber(1.0, 1000.0));
  command->add_option("--targets", options->targets, TargetsHelp("as animate"));
  command->add_flag("--quantize", options->quantize,
                    "glTF: morph-target displacements as 16-bit integers (as animate)");
  command
      ->add_option(
          "--filter", options->filter_hz,
          "Low-pass cutoff of the trajectories, Hz (0: none; default 10 for markers, 6 for "
          "landmarks)")
      ->check(FiniteNumber(0.0, 500.0));
  command
      ->add_option("--smoothness", options->smoothness,
                   "Weight of a parameter's change between frames (default 0.5)")
      ->check(FiniteNumber(0.0, 1e6));
  command
      ->add_option("--sparsity", options->sparsity,
                   "Weight of the prior that keeps unneeded muscles at rest (default 1)")
      ->check(FiniteNumber(0.0, 1e6));
  command->add_flag("--no-head", options->no_head,
                    "Leave the head's turn out (no head_yaw/pitch/roll tracks)");
  command->add_flag("--no-identity", options->no_identity,
                    "Fit the actor's head by a smooth correction only, not the morphable identity");
  command->add_option("--report", options->report,
                      "Per-frame report (TSV: RMS, worst marker, head pose, markers used)");
#if FACIES_WITH_RENDER
  AddBackendOption(command, &options->backend);
#endif
  command
      ->add_option("-o,--output", options->output,
                   "Output (.glb, .gltf, .json, .csv for ARKit curves, .pc2, .obj, .mp4)")
      ->required();
  command->callback([options] { RunTrack(*options); });

  auto markers = std::make_shared<MarkersOptions>();
  CLI::App* sample = app.add_subcommand(
      "markers",
      "Sample a marker take from an animation as a capture system would record it (noise, lost "
      "samples, head motion): C3D, TRC or CSV");
  sample->add_option("input", markers->input, "Scene, timeline, ARKit CSV or glTF animation")
      ->required();
  sample->add_option("--markers", markers->markers, "Marker set (default: the 30-marker layout)");
  sample->add_option("--mesh", markers->mesh, "Head (default: the built-in head)");
  sample->add_option("--rig", markers->rig, "Rig file (default: the built-in head's rig)");
  sample->add_option("--rate", markers->rate, "Frames per second (default 120)")
      ->check(FiniteNumber(1.0, 1000.0));
  sample->add_option("--noise", markers->noise, "Noise, mm (standard deviation; default 0.5)")
      ->check(FiniteNumber(0.0, 100.0));
  sample->add_option("--dropout", markers->dropout, "Fraction of samples lost (default 0)")
      ->check(FiniteNumber(0.0, 0.99));
  sample->add_option("--head-turn", markers->head_turn, "Head turn, degrees (default 0)")
      ->check(FiniteNumber(0.0, 45.0));
  sample->add_option("--head-sway", markers->head_sway, "Head sway, mm (default 0)")
      ->check(FiniteNumber(0.0, 500.0));
  sample->add_option("--seed", markers->seed, "Random seed (default 1)")
      ->check(UnsignedWholeNumber());
  sample->add_option("-o,--output", markers->output, "Take (.c3d, .trc, .csv)")->required();
  sample->callback([markers] { RunMarkers(*markers); });
}

}  // namespace facies::cli
