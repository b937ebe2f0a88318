// facies animate SCENE|TIMELINE|CSV -o OUT: evaluates an animation and writes it for engines
// and tools: GLB/glTF (morph targets + weight animation, or baked), JSON timeline, ARKit CSV,
// PC2 point cache.
#include <cstdio>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/rig_common.h"
#include "facies/anim/animation_export.h"
#include "facies/anim/arkit_retarget.h"
#include "facies/anim/scene.h"
#include "facies/anim/timeline_io.h"
#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/io/obj.h"
#include "facies/speech/spoken_scene.h"

namespace facies::cli {
namespace {

struct AnimateOptions {
  std::string input;
  std::string mesh;
  std::string rig;
  double fps = 0.0;
  std::string targets;
  bool baked = false;
  std::string output;
};

bool AllArkit(const Timeline& timeline) {
  for (const Layer& layer : timeline.layers) {
    for (const Track& track : layer.tracks) {
      if (!track.name.starts_with("arkit:")) return false;
    }
  }
  return true;
}

void RunAnimate(const AnimateOptions& options) {
  const std::string extension = std::filesystem::path(options.output).extension().string();
  const bool gltf = IsGltfPath(options.output);
  if (!gltf && extension != ".json" && extension != ".csv" && extension != ".pc2" &&
      extension != ".obj") {
    throw Error(options.output + ": unknown animation format '" + extension +
                "' (expected .glb, .gltf, .json, .csv, .pc2 or .obj for a sequence)");
  }
  CheckNotAnInput(options.output, {options.input, options.mesh, options.rig});
  const Rig rig = LoadRig(options.mesh, options.rig);
  Audio lines;  // what a scene's "say" lines speak: written beside the output as a WAV
  const Timeline timeline = ReadSpokenAnimation(options.input, rig, &lines);
  if (!lines.samples.empty()) {
    std::filesystem::path wav = options.output;
    wav.replace_extension(".wav");
    CheckNotAnInput(wav, {options.input});
    WriteWav(lines, wav);
    std::printf("wrote %s (the scene's lines, %.2f s)\n", wav.c_str(), lines.Duration());
  }
  const double fps = options.fps > 0 ? options.fps : timeline.fps;
  if (extension == ".json") {
    WriteTimeline(timeline, options.output);
    std::printf("wrote %s (%zu layers, %.2f s)\n", options.output.c_str(), timeline.layers.size(),
                timeline.duration);
    return;
  }
  if (extension == ".csv") {
    // ARKit weights: as they are, or the rig's motion retargeted onto ARKit's shapes.
    const Timeline arkit = AllArkit(timeline) ? timeline : RetargetToArkit(timeline, rig, fps);
    const auto frames = SampleArkitWeights(arkit, fps);
    WriteFileAtomically(options.output, ArkitCsvToString(frames, fps));
    std::printf("wrote %s (%zu frames at %g fps%s)\n", options.output.c_str(), frames.size(), fps,
                AllArkit(timeline) ? "" : ", retargeted onto ARKit's shapes");
    return;
  }
  const TimelineSampler sampler(timeline, rig);

  const KeyStates states(timeline, AnimationFolder(options.input), rig.rest().NumVertices());
  if (extension == ".obj") {
    // An OBJ sequence: OUT_0000.obj, OUT_0001.obj, ... (one MTL shared by all).
    const std::filesystem::path base = std::filesystem::path(options.output).replace_extension();
    Mesh frame = rig.rest();
    RigParams params;
    const int frames = sampler.NumFrames(fps);
    char suffix[16];
    for (int f = 0; f < frames; ++f) {
      PoseAt(rig, sampler, &states, f / fps, &params, &frame.positions);
      std::snprintf(suffix, sizeof(suffix), "_%04d.obj", f);
      WriteObj(frame, base.string() + suffix);
    }
    std::printf("wrote %s_0000.obj .. %s_%04d.obj (%d frames at %g fps)\n", base.c_str(),
                base.c_str(), frames - 1, frames, fps);
    return;
  }
  if (extension == ".pc2") {
    std::vector<Positions> frames(sampler.NumFrames(fps));
    RigParams params;
    for (size_t f = 0; f < frames.size(); ++f) {
      PoseAt(rig, sampler, &states, static_cast<double>(f) / fps, &params, &frames[f]);
    }
    WritePointCache(frames, fps, options.output);
    std::printf("wrote %s (%zu frames of %s points; set the scene to %g fps)\n",
                options.output.c_str(), frames.size(),
                WithThousands(rig.rest().NumVertices()).c_str(), fps);
    return;
  }
  std::string targets =
      options.targets.empty() ? (AllArkit(timeline) ? "arkit" : "params") : options.targets;
  GltfScene scene;
  if (options.baked) {
    scene = MakeBakedAnimation(rig, sampler, fps, &states);
    targets = "baked";
  } else if (targets == "arkit") {
    if (!states.empty())
      throw Error(options.input + ": key states need --targets params or --baked, not arkit");
    scene = MakeArkitAnimation(rig, timeline, fps);
  } else if (targets == "params") {
    scene = MakeParamsAnimation(rig, sampler, fps, &states);
  } else {
    throw Error("--targets: unknown value '" + targets + "' (expected params or arkit)");
  }
  WriteGltf(scene, options.output);
  std::printf("wrote %s (%zu %s morph targets, %d frames at %g fps)\n", options.output.c_str(),
              scene.mesh.morph_targets.size(), targets.c_str(), sampler.NumFrames(fps), fps);
}

}  // namespace

void AddAnimateCommand(CLI::App& app) {
  auto options = std::make_shared<AnimateOptions>();
  CLI::App* command = app.add_subcommand("animate",
                                         "Evaluate a scene, timeline or ARKit CSV and write it as "
                                         "GLB, JSON timeline, ARKit CSV or PC2");
  command
      ->add_option(
          "input", options->input,
          "Scene (.json), timeline (.json), Live Link Face CSV or glTF with a weight animation")
      ->required();
  command->add_option("--mesh", options->mesh,
                      "Head with the 68 landmarks (default: the built-in head)");
  command->add_option("--rig", options->rig, "Rig file (default: the built-in head's rig)");
  command->add_option("--fps", options->fps, "Frame rate of the output (default: the input's)")
      ->check(FiniteNumber(1.0, 240.0));
  command->add_option(
      "--targets", options->targets,
      "glTF morph targets: params (the rig's own shapes) or arkit (the 52; needs arkit: tracks). "
      "Default: arkit for ARKit-only animations, else params");
  command->add_flag("--baked", options->baked,
                    "glTF with one exact morph target per frame (large; docs/formats.md)");
  command
      ->add_option("-o,--output", options->output,
                   "Output (.glb, .gltf, .json, .csv, .pc2, or .obj for an OBJ sequence)")
      ->required();
  command->callback([options] { RunAnimate(*options); });
}

}  // namespace facies::cli
