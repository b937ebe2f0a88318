// facies render [MESH] [pose options] [--camera C] [--shading S] [--size WxH] -o face.png
#include <cstdio>

#include "commands/animation_output.h"
#include "commands/commands.h"
#include "commands/common.h"
#include "commands/rig_common.h"
#include "facies/core/error.h"
#include "facies/render/renderer.h"

namespace facies::cli {
namespace {

struct RenderCommandOptions {
  std::string input;
  std::string mesh;
  std::string audio;
  double fps = 0.0;
  std::string rig;
  std::vector<std::string> aus, emotions, arkit, muscles;
  bool clamp = false;
  std::string camera = "portrait";
  std::string shading = "phong";
  std::string backend = "auto";
  std::string size = "512x512";
  float yaw = 0.0f, pitch = 0.0f;
  bool wireframe = false;
  bool muscles_overlay = false;
  PhysicsFlags physics;
  std::string output;
};

RenderOptions ParseOptions(const RenderCommandOptions& o) {
  RenderOptions options;
  options.camera = CameraPresetFromString(o.camera);
  options.shading = ShadingFromString(o.shading);
  options.orbit_yaw = o.yaw;
  options.orbit_pitch = o.pitch;
  options.wireframe = o.wireframe;
  ParseSize(o.size, &options);
  return options;
}

// An animation (scene, timeline, Live Link CSV or animated glTF) rendered frame by frame into
// an MP4, with the sound track when given.
void RenderVideo(const RenderCommandOptions& o, const RenderOptions& options) {
  const Rig rig = LoadRig(o.mesh, o.rig, o.physics);
  Renderer renderer(RenderBackendFromString(o.backend));  // before ffmpeg: no partial video
  const AnimationFormats formats = CliAnimationFormats(options, &renderer);
  Animation animation = ReadAnimation(o.input, rig, formats);
  if (!o.audio.empty()) animation.sound_file = o.audio;  // the given sound instead of the lines'
  AnimationWriteOptions write;
  write.format = "mp4";
  write.fps = o.fps;
  WriteAnimationFile(animation, rig, o.output, write, formats,
                     {o.input, o.mesh, o.rig, o.audio, o.physics.config}, true);
}

void RunRender(const RenderCommandOptions& o) {
  const std::string extension = std::filesystem::path(o.output).extension().string();
  if (extension != ".png" && extension != ".mp4")
    throw Error(o.output + ": facies render writes .png or .mp4");
  CheckNotAnInput(o.output, {o.input, o.mesh, o.rig, o.audio, o.physics.config});
  const RenderOptions options = ParseOptions(o);
  if (extension == ".mp4") {
    if (o.input.empty())
      throw Error(o.output +
                  ": a video needs an animation (scene, timeline, CSV or glTF) to render");
    RenderVideo(o, options);
    return;
  }
  if (!o.audio.empty()) throw Error("--audio: only a video (.mp4) has sound");
  const std::string mesh_path = o.input.empty() ? o.mesh : o.input;
  Mesh mesh;
  RenderOptions with_overlay = options;
  if (o.muscles_overlay) {
    const Rig rig = LoadRig(mesh_path, o.rig);
    for (size_t m = 0; m < rig.spec().muscles.size(); ++m) {
      // Linear muscles red, sphincters cyan, sheets yellow.
      const MuscleSpec& muscle = rig.spec().muscles[m];
      const Vec3f color = muscle.Is<SphincterMuscleSpec>() ? Vec3f(0.2f, 0.9f, 1.0f)
                          : muscle.Is<SheetMuscleSpec>()   ? Vec3f(1.0f, 0.85f, 0.2f)
                                                           : Vec3f(1.0f, 0.35f, 0.2f);
      for (const auto& [from, to] : rig.MuscleOutline(static_cast<int>(m)))
        with_overlay.overlay.push_back({from, to, color});
    }
  }
  const bool posed =
      !o.aus.empty() || !o.emotions.empty() || !o.arkit.empty() || !o.muscles.empty();
  if (!posed && !o.physics.on && o.physics.config.empty()) {
    mesh = LoadMeshOrBuiltin(mesh_path);
  } else {
    const Rig rig = LoadRig(mesh_path, o.rig, o.physics);
    mesh = rig.Pose(BuildExpression(rig, o.aus, o.emotions, o.arkit, o.muscles, o.clamp));
  }
  Renderer renderer(RenderBackendFromString(o.backend));
  WritePng(renderer.Render(mesh, with_overlay), o.output);
  std::printf("wrote %s (%dx%d, %s, %s camera; %s)\n", o.output.c_str(), options.width,
              options.height, ToString(options.shading), ToString(options.camera),
              renderer.Description().c_str());
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto o = std::make_shared<RenderCommandOptions>();
  CLI::App* command = app.add_subcommand("render", "Render a face, posed or not, to a PNG image");
  command->add_option(
      "input", o->input,
      "For a .png: the mesh (default: the built-in head). For an .mp4: the animation "
      "(scene, timeline, Live Link CSV or animated glTF)");
  command->add_option("--mesh", o->mesh,
                      "For a video: the head to animate (default: the built-in head)");
  command->add_option("--audio", o->audio, "For a video: a sound track (WAV) to mux");
  command->add_option("--fps", o->fps, "For a video: frames per second (default: the animation's)")
      ->check(FiniteNumber(1.0, 240.0));
  command->add_option("--au", o->aus, "Action units, as for 'facies pose'")->delimiter(',');
  command->add_option("--emotion", o->emotions, "Emotions, as for 'facies pose'")->delimiter(',');
  command->add_option("--arkit", o->arkit, "ARKit shapes, as for 'facies pose'")->delimiter(',');
  command->add_option("--muscle", o->muscles, "Rig parameters, as for 'facies pose'")
      ->delimiter(',');
  command->add_option("--rig", o->rig, "Rig file (default: the built-in head's rig)");
  command->add_flag("--clamp", o->clamp, "Clamp out-of-range pose values");
  command
      ->add_option("--camera", o->camera,
                   "portrait (head and shoulders), front, three-quarter[-left|-right], "
                   "profile[-left|-right], mouth or face")
      ->capture_default_str();
  command->add_option("--shading", o->shading, "flat, gouraud or phong")->capture_default_str();
  AddBackendOption(command, &o->backend);
  command->add_option("--size", o->size, "WIDTHxHEIGHT, up to 3840x2160")->capture_default_str();
  command->add_option("--yaw", o->yaw, "Orbit the camera, degrees toward the subject's left")
      ->check(FiniteNumber(-360.0, 360.0));
  command->add_option("--pitch", o->pitch, "Orbit the camera, degrees up")
      ->check(FiniteNumber(-90.0, 90.0));
  command->add_flag("--wireframe", o->wireframe, "Draw the mesh's edges over the shading");
  AddPhysicsOptions(command, &o->physics);
  command->add_flag(
      "--muscle-overlay", o->muscles_overlay,
      "Draw the rig's muscles over the face: linear ones (red) from bone to skin with "
      "their zone's ring, sphincters (cyan) as their ellipses");
  command->add_option("-o,--output", o->output, "PNG image or MP4 video (H.264, yuv420p, AAC)")
      ->required();
  command->callback([o] { RunRender(*o); });
}

}  // namespace facies::cli
