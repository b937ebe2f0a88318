// facies head [--identity-seed N | --identity w1,w2,...] -o OUT: the built-in head, optionally
// as a new identity of the morphable model.
#include <cstdio>
#include <optional>

#include "commands/commands.h"
#include "commands/common.h"
#include "facies/core/error.h"
#include "facies/core/io/mesh_io.h"
#include "facies/model/ict_head.h"
#include "facies/model/morphable_head.h"

namespace facies::cli {
namespace {

struct HeadOptions {
  std::optional<uint64_t> seed;
  std::vector<float> weights;
  float scale = 1.0f;
  std::string output;
};

void RunHead(const HeadOptions& options) {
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
  auto* seed = command->add_option("--identity-seed", options->seed,
                                   "Draw the 100 identity weights from N(0, 1) with this seed");
  auto* weights = command
                      ->add_option("--identity", options->weights,
                                   "Identity weights w1,w2,... (missing ones are 0)")
                      ->delimiter(',');
  seed->excludes(weights);
  command
      ->add_option("--identity-scale", options->scale,
                   "Standard deviation of the drawn weights (with --identity-seed)")
      ->check(CLI::Range(0.0f, 3.0f))
      ->needs(seed);
  command->add_option("-o,--output", options->output, "Mesh to write (.obj, .ply, .gltf, .glb)")
      ->required();
  command->callback([options] { RunHead(*options); });
}

}  // namespace facies::cli
