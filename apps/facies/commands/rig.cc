// facies rig info [--rig RIG] [MESH]: what a rig can move.
#include <cstdio>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/rig_common.h"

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
    const char* type = i < spec.muscles.size() ? ToString(spec.muscles[i].type) : "jaw";
    const size_t moved =
        i < spec.muscles.size() ? rig.influence(static_cast<int>(i)).vertices.size() : 0;
    std::printf("  %-44s %-9s [%g, %g]", param.name.c_str(), type, param.min, param.max);
    if (i < spec.muscles.size())
      std::printf("  %6s vertices", WithThousands(static_cast<long long>(moved)).c_str());
    std::printf("\n");
  }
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
