// facies rig info [--rig RIG] [MESH]: what a rig can move.
#include <cstdio>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/rig_common.h"
#include "facies/rig/expressions.h"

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
    const std::string type = i < spec.muscles.size() ? ToString(spec.muscles[i].type)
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

}  // namespace

void AddRigCommand(CLI::App& app) {
  CLI::App* rig = app.add_subcommand("rig", "Inspect rigs: 'facies rig info'");
  rig->require_subcommand(1);
  auto options = std::make_shared<RigInfoOptions>();
  CLI::App* info =
      rig->add_subcommand("info", "List a rig's muscles and jaw parameters with their ranges");
  info->add_option("mesh", options->mesh, "Mesh to fit the rig to (default: the built-in head)");
  info->add_option("--rig", options->rig, "Rig file (default: the built-in head's rig)");
  info->callback([options] { RunRigInfo(*options); });
}

}  // namespace facies::cli
