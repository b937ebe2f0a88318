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
  std::vector<std::string> aus;
  std::vector<std::string> emotions;
  std::vector<std::string> arkit;
  bool clamp = false;
  PhysicsFlags physics;
  std::string output;
};

void RunPose(const PoseOptions& options) {
  MeshFormatForPath(options.output);  // refuse an unknown extension before any work
  CheckNotAnInput(options.output, {options.mesh, options.rig, options.physics.config});
  const Rig rig = LoadRig(options.mesh, options.rig, options.physics);
  const RigParams params = BuildExpression(rig, options.aus, options.emotions, options.arkit,
                                           options.muscles, options.clamp);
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
      ->add_option("--au", options->aus,
                   "FACS action units N=INTENSITY (0..1 or A-E), L<n>/R<n> for one side: "
                   "--au 12=0.8,6=C")
      ->delimiter(',');
  command
      ->add_option("--emotion", options->emotions,
                   "Emotions NAME=INTENSITY: neutral, happiness, sadness, surprise, fear, anger, "
                   "disgust, contempt")
      ->delimiter(',');
  command
      ->add_option("--arkit", options->arkit,
                   "ARKit blendshapes NAME=WEIGHT (0..1): --arkit jawOpen=0.4,mouthSmileLeft=1")
      ->delimiter(',');
  command
      ->add_option("--muscle", options->muscles,
                   "Rig parameters NAME=VALUE: muscles (0..1), jaw, tongue, eyelids and eyes; "
                   "'facies rig info' lists them with their ranges")
      ->delimiter(',');
  command->add_option("--rig", options->rig, "Rig file (default: the built-in head's rig)");
  command->add_flag("--clamp", options->clamp,
                    "Clamp out-of-range values instead of refusing them (sums of several "
                    "expressions are always clamped to each parameter's range)");
  AddPhysicsOptions(command, &options->physics);
  command->add_option("-o,--output", options->output, "Mesh to write (.obj, .ply, .gltf, .glb)")
      ->required();
  command->callback([options] { RunPose(*options); });
}

}  // namespace facies::cli
