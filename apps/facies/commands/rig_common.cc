#include "commands/rig_common.h"

#include <algorithm>
#include <charconv>

#include "commands/common.h"
#include "facies/core/error.h"
#include "facies/core/names.h"

namespace facies::cli {

Rig LoadRig(const std::string& mesh_path, const std::string& rig_path) {
  const Mesh mesh = LoadMeshOrBuiltin(mesh_path);
  const RigSpec spec = rig_path.empty() ? DefaultRigSpec() : ReadRigSpec(rig_path);
  return Rig::Build(spec, mesh);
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
    if (eq == std::string::npos || eq == 0 || result.ec != std::errc() || result.ptr != end) {
      throw Error(option + ": expected NAME=VALUE, got '" + item + "'");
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

}  // namespace facies::cli
