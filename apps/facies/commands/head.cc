// facies head [--identity-seed N | --identity w1,w2,...] -o OUT: the built-in head, optionally
// as a new identity of the morphable model.
#include <cstdio>
#include <optional>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/rig_common.h"
#include "facies/core/error.h"
#include "facies/core/io/mesh_io.h"
#include "facies/model/conformation.h"
#include "facies/model/ict_head.h"
#include "facies/model/morphable_head.h"

namespace facies::cli {
namespace {

struct HeadOptions {
  std::optional<uint64_t> seed;
  std::vector<float> weights;
  float scale = 1.0f;
  std::vector<std::string> params;
  bool list_params = false;
  std::string output;
};

void RunHead(const HeadOptions& options) {
  if (options.list_params) {
    std::printf("%-16s %7s %7s %7s  %s\n", "parameter", "min", "neutral", "max", "what");
    for (const ConformationParam& p : ConformationParams()) {
      std::printf("%-16s %7.2f %7.2f %7.2f  %s\n", p.name.c_str(), p.min, p.neutral, p.max,
                  p.description.c_str());
    }
    std::printf(
        "(scales are factors; offsets are in face-scale units, the inter-ocular "
        "distance)\n");
    return;
  }
  if (options.output.empty()) throw CLI::RequiredError("--output");  // a usage error, exit 2
  MeshFormatForPath(options.output);  // refuse an unknown extension before any work
  Mesh mesh;
  std::string what = "the neutral built-in head";
  if (options.seed || !options.weights.empty()) {
    const MorphableHead model = MorphableHead::Load();
    if (options.seed) {
      mesh = model.Sample(*options.seed, options.scale);
      what = "identity seed " + std::to_string(*options.seed);
    } else {
      Eigen::VectorXf weights = Eigen::Map<const Eigen::VectorXf>(
          options.weights.data(), static_cast<Eigen::Index>(options.weights.size()));
      try {
        mesh = model.Apply(weights);
      } catch (const Error& e) {
        throw Error(std::string("--identity: ") + e.what());
      }
      what = std::to_string(options.weights.size()) + " identity weights";
    }
  } else {
    mesh = LoadBuiltinHead();
  }
  if (!options.params.empty()) {
    mesh = ApplyConformation(mesh, ParseAssignments(options.params, "--param"));
    what += " with " + std::to_string(options.params.size()) + " conformation parameters";
  }
  PrintNotes(WriteMesh(mesh, options.output));
  std::printf("wrote %s (%s: %s vertices, %s faces, %zu parts, %zu landmarks)\n",
              options.output.c_str(), what.c_str(), WithThousands(mesh.NumVertices()).c_str(),
              WithThousands(mesh.NumFaces()).c_str(), mesh.parts.size(), mesh.landmarks.size());
}

}  // namespace

void AddHeadCommand(CLI::App& app) {
  auto options = std::make_shared<HeadOptions>();
  CLI::App* command = app.add_subcommand(
      "head", "Write the built-in head, optionally as a new identity of its morphable model");
  auto* seed = command
                   ->add_option("--identity-seed", options->seed,
                                "Draw the 100 identity weights from N(0, 1) with this seed")
                   ->check(UnsignedWholeNumber());
  auto* weights = command
                      ->add_option("--identity", options->weights,
                                   "Identity weights w1,w2,... (missing ones are 0)")
                      ->delimiter(',')
                      ->check(FiniteNumber(-100.0, 100.0));
  seed->excludes(weights);
  command
      ->add_option("--identity-scale", options->scale,
                   "Standard deviation of the drawn weights (with --identity-seed)")
      ->check(FiniteNumber(0.0, 3.0))
      ->needs(seed);
  command
      ->add_option("--param", options->params,
                   "Conformation parameters (Parke): jaw_width=1.1,nose_length=0.9 (see "
                   "--list-params); applied after the identity")
      ->delimiter(',');
  command->add_flag("--list-params", options->list_params, "List the conformation parameters");
  command->add_option("-o,--output", options->output, "Mesh to write (.obj, .ply, .gltf, .glb)");
  command->callback([options] { RunHead(*options); });
}

}  // namespace facies::cli
