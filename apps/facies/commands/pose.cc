// facies pose [MESH] --muscle NAME=K,... [--rig RIG] [--clamp] -o OUT: a posed face.
#include <cstdio>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/rig_common.h"
#include "facies/core/error.h"
#include "facies/core/io/mesh_io.h"

namespace facies::cli {
namespace {

struct PoseOptions {
  std::string mesh;
  std::string rig;
  std::vector<std::string> muscles;
  bool clamp = false;
  std::string output;
};

void RunPose(const PoseOptions& options) {
  MeshFormatForPath(options.output);  // refuse an unknown extension before any work
  CheckNotAnInput(options.output, {options.mesh, options.rig});
  const Rig rig = LoadRig(options.mesh, options.rig);
  RigParams params = rig.Neutral();
  SetParams(rig, ParseAssignments(options.muscles, "--muscle"), options.clamp, &params);
  const Mesh posed = rig.Pose(params);
  PrintNotes(WriteMesh(posed, options.output));
  std::printf("wrote %s (%s vertices)\n", options.output.c_str(),
              WithThousands(posed.NumVertices()).c_str());
}

}  // namespace

void AddPoseCommand(CLI::App& app) {
  auto options = std::make_shared<PoseOptions>();
  CLI::App* command =
      app.add_subcommand("pose", "Pose a face with its rig and write the posed mesh");
  command->add_option("mesh", options->mesh,
                      "Mesh with the 68 named landmarks (default: the built-in head)");
  command
      ->add_option(
          "--muscle", options->muscles,
          "Rig parameters NAME=VALUE: muscle contractions (0..1) and jaw_open, jaw_forward "
          "(0..1), jaw_side (-1..1); 'facies rig info' lists them")
      ->delimiter(',');
  command->add_option("--rig", options->rig, "Rig file (default: the built-in head's rig)");
  command->add_flag("--clamp", options->clamp,
                    "Clamp out-of-range values instead of refusing them");
  command->add_option("-o,--output", options->output, "Mesh to write (.obj, .ply, .gltf, .glb)")
      ->required();
  command->callback([options] { RunPose(*options); });
}

}  // namespace facies::cli
