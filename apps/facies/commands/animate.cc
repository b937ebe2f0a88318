// facies animate SCENE|TIMELINE|CSV -o OUT: evaluates an animation and writes it for engines
// and tools: GLB/glTF (morph targets + weight animation, or baked), JSON timeline, ARKit CSV,
// PC2 point cache.
#include <cstdio>
#include <memory>

#include "commands/animation_output.h"
#include "commands/commands.h"
#include "commands/common.h"
#include "commands/rig_common.h"
#include "facies/core/error.h"

namespace facies::cli {
namespace {

struct AnimateOptions {
  std::string input;
  std::string mesh;
  std::string rig;
  double fps = 0.0;
  std::string targets;
  bool baked = false;
  bool quantize = false;
  PhysicsFlags physics;
  std::string backend = "auto";
  std::string output;
};

void RunAnimate(const AnimateOptions& options) {
  AnimationWriteOptions write;
  write.fps = options.fps;
  ParseTargets(options.targets, &write);
  if (options.baked) write.targets = "baked";
  write.quantize = options.quantize;
  const bool video =
      AnimationFormatFor(options.output, write, CliAnimationFormats()).name() == "mp4";
  CheckNotAnInput(options.output,
                  {options.input, options.mesh, options.rig, options.physics.config});
  const Rig rig = LoadRig(options.mesh, options.rig, options.physics);
#if FACIES_WITH_RENDER
  std::unique_ptr<Renderer> renderer;
  // Before any output: no EGL, no file.
  if (video) renderer = std::make_unique<Renderer>(RenderBackendFromString(options.backend));
  const AnimationFormats formats = CliAnimationFormats({}, renderer.get());
#else
  const AnimationFormats formats = CliAnimationFormats();
#endif
  const Animation animation = ReadAnimation(options.input, rig, formats);
  WriteAnimationFile(animation, rig, options.output, write, formats,
                     {options.input, options.mesh, options.rig, options.physics.config}, video);
}

}  // namespace

void AddAnimateCommand(CLI::App& app) {
  auto options = std::make_shared<AnimateOptions>();
  CLI::App* command = app.add_subcommand("animate",
                                         "Evaluate a scene, timeline or ARKit CSV and write it as "
                                         "GLB, JSON timeline, ARKit CSV, PC2, OBJ sequence or MP4");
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
  command->add_option("--targets", options->targets,
                      TargetsHelp("arkit for ARKit-only animations, else params"));
  command->add_flag("--quantize", options->quantize,
                    "glTF: morph-target displacements as 16-bit integers (KHR_mesh_quantization; "
                    "smaller, engines must support the extension)");
  command->add_flag("--baked", options->baked,
                    "glTF with one exact morph target per frame (large; docs/formats.md; "
                    "always with --physics)");
  AddPhysicsOptions(command, &options->physics);
#if FACIES_WITH_RENDER
  AddBackendOption(command, &options->backend);
#endif
  command
      ->add_option("-o,--output", options->output,
                   "Output (.glb, .gltf, .json, .csv, .pc2, .obj for an OBJ sequence, .mp4; "
                   "the sound of a scene's lines beside it as .wav)")
      ->required();
  command->callback([options] { RunAnimate(*options); });
}

}  // namespace facies::cli
