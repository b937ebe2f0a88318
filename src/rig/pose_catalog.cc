#include "facies/rig/pose_catalog.h"

#include <algorithm>

#include "facies/core/error.h"
#include "facies/core/names.h"
#include "facies/rig/expressions.h"

namespace facies {
namespace {

std::vector<std::string> AllNames(const Rig& rig, PoseCatalog catalog) {
  std::vector<std::string> names;
  switch (catalog) {
    case PoseCatalog::kActionUnits:
      for (int number : kFacsActionUnits) names.push_back(std::to_string(number));
      break;
    case PoseCatalog::kEmotions:
      for (Emotion e : kEmotions) names.push_back(ToString(e));
      break;
    case PoseCatalog::kArkit:
      names = ArkitBlendshapeNames();
      break;
    case PoseCatalog::kVisemes:
      names = VisemeNames();
      break;
    case PoseCatalog::kParams:
      for (const RigParam& param : rig.params()) names.push_back(param.name);
      break;
  }
  return names;
}

// A group of the rig stands for its parameters.
std::vector<std::string> ExpandGroups(const Rig& rig, const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const std::string& name : names) {
    const auto& groups = rig.spec().groups;
    const auto group =
        std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == name; });
    if (group != groups.end())
      out.insert(out.end(), group->second.begin(), group->second.end());
    else
      out.push_back(name);
  }
  return out;
}

void AddParam(const Rig& rig, const std::string& name, std::vector<NamedPose>* poses) {
  const int index = rig.FindParam(name);
  if (index < 0) {
    std::vector<std::string> known = AllNames(rig, PoseCatalog::kParams);
    for (const auto& group : rig.spec().groups) known.push_back(group.first);
    throw Error(UnknownNameMessage("parameter or group", name, known));
  }
  const RigParam& param = rig.params()[index];
  for (float value : {param.max, param.min}) {
    if (value == 0.0f) continue;
    RigParams pose = rig.Neutral();
    pose.values[index] = value;
    poses->push_back({param.min < 0.0f ? name + (value > 0 ? " +" : " -") : name, pose});
  }
}

}  // namespace

std::vector<NamedPose> CatalogPoses(const Rig& rig, PoseCatalog catalog,
                                    const std::vector<std::string>& names) {
  const std::vector<std::string> items = names.empty() ? AllNames(rig, catalog)
                                         : catalog == PoseCatalog::kParams
                                             ? ExpandGroups(rig, names)
                                             : names;
  std::vector<NamedPose> poses;
  for (const std::string& name : items) {
    if (catalog == PoseCatalog::kParams) {
      AddParam(rig, name, &poses);
      continue;
    }
    ExpressionBuilder builder(rig);
    std::string label = name;
    switch (catalog) {
      case PoseCatalog::kActionUnits:
        builder.AddActionUnit(ParseActionUnit(name, ""));
        label = "AU" + name;
        break;
      case PoseCatalog::kEmotions:
        builder.AddEmotion(EmotionFromString(name), 1.0f);
        break;
      case PoseCatalog::kArkit:
        builder.AddArkit(name, 1.0f);
        break;
      case PoseCatalog::kVisemes:
        builder.AddViseme(name, 1.0f);
        break;
      case PoseCatalog::kParams:
        break;
    }
    poses.push_back({label, builder.Finish()});
  }
  return poses;
}

}  // namespace facies
