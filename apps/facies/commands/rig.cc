// facies rig info | blendshapes | fit | calibrate: what a rig can move, its shapes, fitting it to
// a head and calibrating it on measured shapes.
#include <unistd.h>

#include <cstdio>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/rig_common.h"
#include "facies/calibrate/rig_calibration.h"
#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/io/gltf.h"
#include "facies/core/io/mesh_io.h"
#include "facies/rig/blendshapes.h"
#include "facies/rig/expressions.h"
#include "facies/rig/landmark_fit.h"

namespace facies::cli {
namespace {

struct RigInfoOptions {
  std::string mesh;
  std::string rig;
};

void RunRigInfo(const RigInfoOptions& options) {
  const Rig rig = LoadRig(options.mesh, options.rig);
  const RigSpec& spec = rig.spec();
  std::printf("rig         %s (%s muscles, %s)\n", spec.name.c_str(), ToString(spec.linear_model),
              ToString(spec.combine));
  std::printf("face scale  %.3f (%s to %s)\n", rig.face_scale(), spec.scale_from.c_str(),
              spec.scale_to.c_str());
  std::printf("parameters  %zu\n", rig.params().size());
  for (size_t i = 0; i < rig.params().size(); ++i) {
    const RigParam& param = rig.params()[i];
    const bool direct = i + spec.direct.size() >= rig.params().size();  // they come last
    const std::string type = i < spec.muscles.size() ? spec.muscles[i].type()
                             : direct                ? "direct"
                                                     : param.name.substr(0, param.name.find('_'));
    const size_t moved =
        i < spec.muscles.size() ? rig.influence(static_cast<int>(i)).vertices.size() : 0;
    std::printf("  %-44s %-9s [%g, %g]", param.name.c_str(), type.c_str(), param.min, param.max);
    if (i < spec.muscles.size())
      std::printf("  %6s vertices", WithThousands(static_cast<long long>(moved)).c_str());
    std::printf("\n");
  }
  std::printf("action units %zu:", spec.action_units.size());
  for (const auto& [number, config] : spec.action_units) std::printf(" %s", number.c_str());
  std::printf("\n  (each also as L<n> and R<n>; intensity 0..1 or A-E)\n");
  std::printf("emotions    ");
  for (Emotion emotion : kEmotions) std::printf(" %s", ToString(emotion));
  std::printf("\narkit       %zu blendshapes:", spec.arkit.size());
  for (const auto& [name, config] : spec.arkit) std::printf(" %s", name.c_str());
  std::printf("\n");
}

struct BlendshapesOptions {
  std::string mesh;
  std::string rig;
  std::string set = "arkit";
  std::string output;
};

void RunBlendshapes(const BlendshapesOptions& options) {
  if (!IsGltfPath(options.output)) {
    throw Error(options.output +
                ": blendshapes need glTF (.glb or .gltf): OBJ and PLY hold no morph targets");
  }
  CheckNotAnInput(options.output, {options.mesh, options.rig});
  const BlendshapeSet set = BlendshapeSetFromString(options.set);
  const Rig rig = LoadRig(options.mesh, options.rig);
  const Mesh mesh = MakeBlendshapes(rig, set);
  WriteGltf(mesh, options.output);
  std::printf("wrote %s (%zu %s morph targets on %s vertices)\n", options.output.c_str(),
              mesh.morph_targets.size(), ToString(set), WithThousands(mesh.NumVertices()).c_str());
}

struct FitOptions {
  std::string mesh;
  std::string landmarks;
  std::string rig;
  std::string output;
};

void RunFit(const FitOptions& options) {
  MeshFormatForPath(options.output);
  CheckNotAnInput(options.output, {options.mesh, options.landmarks, options.rig});
  Mesh mesh = ReadMesh(options.mesh);
  ApplyLandmarkFile(options.landmarks, &mesh);
  const RigSpec spec = options.rig.empty() ? DefaultRigSpec() : ReadRigSpec(options.rig);
  const Rig rig = Rig::Build(spec, mesh);  // proves the rig fits, or names what is missing
  size_t moving = 0;
  for (size_t m = 0; m < spec.muscles.size(); ++m)
    moving += rig.influence(static_cast<int>(m)).vertices.empty() ? 0 : 1;
  PrintNotes(WriteMesh(mesh, options.output));
  std::printf("wrote %s: %d landmarks, face scale %.3f, %zu of %zu muscles move vertices\n",
              options.output.c_str(), static_cast<int>(mesh.landmarks.size()), rig.face_scale(),
              moving, spec.muscles.size());
}

struct CalibrateOptions {
  std::string mesh;
  std::string rig;
  std::string targets;
  std::string output;
  std::string report;
  int iterations = RigCalibrationOptions{}.max_iterations;
  int threads = 2;  // the result does not depend on it
};

void RunCalibrate(const CalibrateOptions& options) {
  CheckNotAnInput(options.output, {options.mesh, options.rig, options.targets});
  if (!options.report.empty()) {
    CheckNotAnInput(options.report, {options.mesh, options.rig, options.targets, options.output});
  }
  const Mesh head = LoadMeshOrBuiltin(options.mesh);
  const RigSpec seed = options.rig.empty() ? DefaultRigSpec() : ReadRigSpec(options.rig);
  const std::vector<ExampleShape> examples = ReadExampleShapes(options.targets, head);
  RigCalibrationOptions calibration;
  calibration.max_iterations = options.iterations;
  calibration.threads = options.threads;
  const bool terminal = ::isatty(STDERR_FILENO) == 1;
  calibration.progress = [&](int iteration, double cost) {
    if (terminal) std::fprintf(stderr, "\rcalibrating: iteration %3d, cost %.4e", iteration, cost);
  };
  std::fprintf(stderr, "calibrating %s on %zu example shapes of %s\n",
               options.rig.empty() ? "the default rig" : options.rig.c_str(), examples.size(),
               options.targets.c_str());
  const CalibratedRig result = CalibrateRig(seed, head, examples, calibration);
  if (terminal) std::fprintf(stderr, "\n");
  const std::string table = result.summary.Table();
  WriteFileAtomically(options.output, FormatRigSpec(result.spec));
  if (!options.report.empty())
    WriteFileAtomically(options.report, result.summary.BriefReport() + "\n\n" + table);
  std::printf("%s\n%s\n%s\nwrote %s\n", table.c_str(), result.summary.BriefReport().c_str(),
              options.report.empty() ? "" : ("wrote " + options.report).c_str(),
              options.output.c_str());
}

}  // namespace

void AddRigCommand(CLI::App& app) {
  CLI::App* rig = app.add_subcommand("rig", "Rigs: info, blendshapes, fit, calibrate");
  rig->require_subcommand(1);
  auto options = std::make_shared<RigInfoOptions>();
  CLI::App* info = rig->add_subcommand(
      "info", "List a rig's parameters (muscles, jaw, eyes, head, direct) with their ranges");
  info->add_option("mesh", options->mesh, "Mesh to fit the rig to (default: the built-in head)");
  info->add_option("--rig", options->rig, "Rig file (default: the built-in head's rig)");
  info->callback([options] { RunRigInfo(*options); });

  auto shapes = std::make_shared<BlendshapesOptions>();
  CLI::App* blendshapes = rig->add_subcommand(
      "blendshapes",
      "Write the head with the rig's shapes as glTF morph targets (ARKit's 52 by default)");
  blendshapes->add_option("mesh", shapes->mesh,
                          "Mesh to fit the rig to (default: the built-in head)");
  blendshapes->add_option("--rig", shapes->rig, "Rig file (default: the built-in head's rig)");
  blendshapes
      ->add_option("--set", shapes->set,
                   "arkit (52, ARKit's names), aus (FACS) or params (each rig parameter)")
      ->capture_default_str();
  blendshapes->add_option("-o,--output", shapes->output, "GLB or glTF to write")->required();
  blendshapes->callback([shapes] { RunBlendshapes(*shapes); });

  auto fit = std::make_shared<FitOptions>();
  CLI::App* fit_command = rig->add_subcommand(
      "fit",
      "Give a head the 68 landmarks the rig is written against, and check that the rig fits it");
  fit_command->add_option("mesh", fit->mesh, "Head to rig (OBJ, PLY, glTF, GLB)")->required();
  fit_command->add_option("--landmarks", fit->landmarks, "Landmark file (JSON, docs/formats.md)")
      ->required();
  fit_command->add_option("--rig", fit->rig, "Rig file (default: the built-in head's rig)");
  fit_command
      ->add_option("-o,--output", fit->output,
                   "The head with its landmarks (.glb keeps them, as do .obj/.ply)")
      ->required();
  fit_command->callback([fit] { RunFit(*fit); });

  auto calibrate = std::make_shared<CalibrateOptions>();
  CLI::App* calibrate_command = rig->add_subcommand(
      "calibrate",
      "Fit a rig's muscles and recipes to measured example shapes (nonlinear least squares)");
  calibrate_command->add_option("mesh", calibrate->mesh, "Head (default: the built-in head)");
  calibrate_command
      ->add_option("--targets", calibrate->targets,
                   "Example shapes: a shape index (.json beside its .f32, as the ICT-FaceKit's "
                   "expression_shapes.json) or a folder of <label>.obj/.ply/.glb posed heads")
      ->required();
  calibrate_command->add_option("--rig", calibrate->rig,
                                "Seed rig file (default: the built-in head's rig)");
  calibrate_command->add_option("-o,--output", calibrate->output, "Calibrated rig file to write")
      ->required();
  calibrate_command->add_option("--report", calibrate->report,
                                "Also write the per-shape report to this file");
  calibrate_command->add_option("--iterations", calibrate->iterations, "Most solver iterations")
      ->check(WholeNumber(1, 1000))
      ->capture_default_str();
  calibrate_command
      ->add_option("-j,--threads", calibrate->threads, "Threads (the result does not depend on it)")
      ->check(WholeNumber(1, limits::kMaxThreads))
      ->capture_default_str();
  calibrate_command->callback([calibrate] { RunCalibrate(*calibrate); });
}

}  // namespace facies::cli
