// facies render [MESH] [pose options] [--camera C] [--shading S] [--size WxH] -o face.png
#include <cstdio>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/rig_common.h"
#include "facies/core/error.h"
#include "facies/render/renderer.h"

namespace facies::cli {
namespace {

struct RenderCommandOptions {
  std::string mesh;
  std::string rig;
  std::vector<std::string> aus, emotions, arkit, muscles;
  bool clamp = false;
  std::string camera = "front";
  std::string shading = "phong";
  std::string size = "512x512";
  float yaw = 0.0f, pitch = 0.0f;
  bool wireframe = false;
  std::string output;
};

void RunRender(const RenderCommandOptions& o) {
  const std::string extension = std::filesystem::path(o.output).extension().string();
  if (extension != ".png") throw Error(o.output + ": facies render writes .png images");
  CheckNotAnInput(o.output, {o.mesh, o.rig});
  RenderOptions options;
  options.camera = CameraPresetFromString(o.camera);
  options.shading = ShadingFromString(o.shading);
  if (std::sscanf(o.size.c_str(), "%dx%d", &options.width, &options.height) != 2) {
    throw Error("--size: expected WIDTHxHEIGHT, got '" + o.size + "'");
  }
  options.orbit_yaw = o.yaw;
  options.orbit_pitch = o.pitch;
  options.wireframe = o.wireframe;
  try {
    options.Check();
  } catch (const Error& e) {
    throw Error(std::string("--size: ") + e.what());
  }
  Mesh mesh;
  if (o.aus.empty() && o.emotions.empty() && o.arkit.empty() && o.muscles.empty()) {
    mesh = LoadMeshOrBuiltin(o.mesh);
  } else {
    const Rig rig = LoadRig(o.mesh, o.rig);
    mesh = rig.Pose(BuildExpression(rig, o.aus, o.emotions, o.arkit, o.muscles, o.clamp));
  }
  Renderer renderer;
  WritePng(renderer.Render(mesh, options), o.output);
  std::printf("wrote %s (%dx%d, %s, %s camera; %s)\n", o.output.c_str(), options.width,
              options.height, ToString(options.shading), ToString(options.camera),
              renderer.Description().c_str());
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto o = std::make_shared<RenderCommandOptions>();
  CLI::App* command = app.add_subcommand("render", "Render a face, posed or not, to a PNG image");
  command->add_option("mesh", o->mesh, "Mesh to render (default: the built-in head)");
  command->add_option("--au", o->aus, "Action units, as for 'facies pose'")->delimiter(',');
  command->add_option("--emotion", o->emotions, "Emotions, as for 'facies pose'")->delimiter(',');
  command->add_option("--arkit", o->arkit, "ARKit shapes, as for 'facies pose'")->delimiter(',');
  command->add_option("--muscle", o->muscles, "Rig parameters, as for 'facies pose'")
      ->delimiter(',');
  command->add_option("--rig", o->rig, "Rig file (default: the built-in head's rig)");
  command->add_flag("--clamp", o->clamp, "Clamp out-of-range pose values");
  command
      ->add_option("--camera", o->camera,
                   "front, three-quarter[-left|-right], profile[-left|-right] or mouth")
      ->capture_default_str();
  command->add_option("--shading", o->shading, "flat, gouraud or phong")->capture_default_str();
  command->add_option("--size", o->size, "WIDTHxHEIGHT, up to 3840x2160")->capture_default_str();
  command->add_option("--yaw", o->yaw, "Orbit the camera, degrees toward the subject's left");
  command->add_option("--pitch", o->pitch, "Orbit the camera, degrees up");
  command->add_flag("--wireframe", o->wireframe, "Draw the mesh's edges over the shading");
  command->add_option("-o,--output", o->output, "PNG to write")->required();
  command->callback([o] { RunRender(*o); });
}

}  // namespace facies::cli
