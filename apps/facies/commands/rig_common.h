// What the rig verbs share: loading a rig for a mesh and reading NAME=VALUE lists.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "CLI/CLI.hpp"
#include "facies/rig/rig.h"

namespace facies::cli {

// --physics and --physics-config (docs/physics.md): the layered tissue simulation after the
// rig's geometric stages.
struct PhysicsFlags {
  bool on = false;
  std::string config;  // a physics configuration file (implies on)
};
void AddPhysicsOptions(CLI::App* command, PhysicsFlags* flags);

// The rig (a file, or the default rig) fitted to the mesh (a file, or the built-in head), with
// the tissue physics as its skin stage when the flags ask for it.
Rig LoadRig(const std::string& mesh_path, const std::string& rig_path,
            const PhysicsFlags& physics = {});
// "name=value" items; throws facies::Error naming the option and the item.
std::vector<std::pair<std::string, float>> ParseAssignments(const std::vector<std::string>& items,
                                                            const std::string& option);
// Sets rig parameters by name: unknown names list close matches; values outside a parameter's
// range are refused unless `clamp`.
void SetParams(const Rig& rig, const std::vector<std::pair<std::string, float>>& values, bool clamp,
               RigParams* params);

// Rig parameters from the pose options: --au, --emotion, --arkit and --muscle lists, added up
// and clamped to each parameter's range. Single values outside their range (an AU at 1.5, a
// muscle at -0.2) are refused unless `clamp`.
RigParams BuildExpression(const Rig& rig, const std::vector<std::string>& aus,
                          const std::vector<std::string>& emotions,
                          const std::vector<std::string>& arkit,
                          const std::vector<std::string>& muscles, bool clamp);

}  // namespace facies::cli
