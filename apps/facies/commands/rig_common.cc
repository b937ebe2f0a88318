#include "commands/rig_common.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "commands/common.h"
#include "facies/core/error.h"
#include "facies/core/names.h"
#include "facies/physics/tissue_stage.h"
#include "facies/rig/expressions.h"

namespace facies::cli {

void AddPhysicsOptions(CLI::App* command, PhysicsFlags* flags) {
  command->add_flag("--physics", flags->on,
                    "Simulate the layered skin tissue under the rig's muscles (slower; "
                    "docs/physics.md)");
  command->add_option("--physics-config", flags->config,
                      "Physics configuration JSON: thicknesses, stiffness, damping, integrator, "
                      "substeps (implies --physics)");
}

Rig LoadRig(const std::string& mesh_path, const std::string& rig_path,
            const PhysicsFlags& physics) {
  // The configuration is read before the slow work, so that a bad one fails at once.
  const PhysicsConfig config =
      physics.config.empty() ? PhysicsConfig{} : ReadPhysicsConfig(physics.config);
  const Mesh mesh = LoadMeshOrBuiltin(mesh_path);
  const RigSpec spec = rig_path.empty() ? DefaultRigSpec() : ReadRigSpec(rig_path);
  Rig rig = Rig::Build(spec, mesh);
  if (physics.on || !physics.config.empty()) AddTissuePhysics(&rig, config);
  return rig;
}

std::vector<std::pair<std::string, float>> ParseAssignments(const std::vector<std::string>& items,
                                                            const std::string& option) {
  std::vector<std::pair<std::string, float>> out;
  for (const std::string& item : items) {
    const size_t eq = item.find('=');
    float value = 0.0f;
    const char* begin = item.data() + (eq == std::string::npos ? 0 : eq + 1);
    const char* end = item.data() + item.size();
    const auto result = std::from_chars(begin, end, value);
    if (eq == std::string::npos || eq == 0 || result.ec != std::errc() || result.ptr != end ||
        !std::isfinite(value)) {
      throw Error(option + ": expected NAME=VALUE with a finite number, got '" + Excerpt(item) +
                  "'");
    }
    out.emplace_back(item.substr(0, eq), value);
  }
  return out;
}

void SetParams(const Rig& rig, const std::vector<std::pair<std::string, float>>& values, bool clamp,
               RigParams* params) {
  std::vector<std::string> names;
  for (const RigParam& param : rig.params()) names.push_back(param.name);
  for (const auto& [name, value] : values) {
    const int index = rig.FindParam(name);
    if (index < 0) throw Error(UnknownNameMessage("rig parameter", name, names));
    const RigParam& param = rig.params()[index];
    if (!(value >= param.min && value <= param.max)) {
      if (!clamp) {
        throw Error(name + "=" + std::to_string(value) + " is outside [" +
                    std::to_string(param.min) + ", " + std::to_string(param.max) +
                    "] (use --clamp to clamp it)");
      }
    }
    params->values[index] = std::clamp(value, param.min, param.max);
  }
}

namespace {

float CheckUnit(const std::string& option, const std::string& name, float value, bool clamp) {
  if (value >= 0.0f && value <= 1.0f) return value;
  if (!clamp) {
    throw Error(option + ": " + name + "=" + std::to_string(value) +
                " is outside [0, 1] (use --clamp to clamp it)");
  }
  return std::clamp(value, 0.0f, 1.0f);
}

// Splits "name=value" where the value may be a FACS letter.
std::pair<std::string, std::string> SplitAssignment(const std::string& item,
                                                    const std::string& option) {
  const size_t eq = item.find('=');
  if (eq == 0 || eq + 1 == item.size())
    throw Error(option + ": expected NAME=VALUE, got '" + Excerpt(item) + "'");
  if (eq == std::string::npos) return {item, ""};  // full intensity
  return {item.substr(0, eq), item.substr(eq + 1)};
}

}  // namespace

RigParams BuildExpression(const Rig& rig, const std::vector<std::string>& aus,
                          const std::vector<std::string>& emotions,
                          const std::vector<std::string>& arkit,
                          const std::vector<std::string>& muscles, bool clamp) {
  ExpressionBuilder builder(rig);
  for (const std::string& item : aus) {
    const auto [name, intensity] = SplitAssignment(item, "--au");
    ActionUnit unit;
    try {
      unit = ParseActionUnit(name, intensity);
    } catch (const Error& e) {
      throw Error(std::string("--au: ") + e.what());
    }
    unit.intensity = CheckUnit("--au", name, unit.intensity, clamp);
    builder.AddActionUnit(unit);
  }
  for (const std::string& item : emotions) {
    const auto [name, intensity] = SplitAssignment(item, "--emotion");
    float value = 1.0f;
    try {
      value = intensity.empty() ? 1.0f : FacsIntensity(intensity);
    } catch (const Error& e) {
      throw Error(std::string("--emotion: ") + e.what());
    }
    builder.AddEmotion(EmotionFromString(name), CheckUnit("--emotion", name, value, clamp));
  }
  for (const auto& [name, value] : ParseAssignments(arkit, "--arkit")) {
    builder.AddArkit(name, CheckUnit("--arkit", name, value, clamp));
  }
  RigParams direct = rig.Neutral();
  SetParams(rig, ParseAssignments(muscles, "--muscle"), clamp, &direct);
  for (size_t i = 0; i < direct.values.size(); ++i) {
    if (direct.values[i] != 0.0f) builder.AddParam(rig.params()[i].name, direct.values[i]);
  }
  return builder.Finish();
}

}  // namespace facies::cli
