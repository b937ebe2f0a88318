#include "facies/rig/blendshapes.h"

#include "facies/core/error.h"
#include "facies/core/limits.h"
#include "facies/rig/expressions.h"

namespace facies {

const char* ToString(BlendshapeSet set) {
  switch (set) {
    case BlendshapeSet::kArkit:
      return "arkit";
    case BlendshapeSet::kActionUnits:
      return "aus";
    case BlendshapeSet::kParams:
      return "params";
  }
  return "arkit";
}

BlendshapeSet BlendshapeSetFromString(const std::string& name) {
  for (BlendshapeSet set :
       {BlendshapeSet::kArkit, BlendshapeSet::kActionUnits, BlendshapeSet::kParams}) {
    if (name == ToString(set)) return set;
  }
  throw Error("unknown blendshape set '" + Excerpt(name) + "' (expected arkit, aus or params)");
}

Mesh MakeBlendshapes(const Rig& rig, BlendshapeSet set) {
  Mesh mesh = rig.rest();
  mesh.morph_targets.clear();
  Positions posed;
  auto add = [&](const std::string& name, const RigParams& params) {
    rig.Deform(params, &posed);
    mesh.morph_targets.push_back({name, posed - rig.rest().positions});
  };
  switch (set) {
    case BlendshapeSet::kArkit:
      for (const std::string& name : ArkitBlendshapeNames()) {
        ExpressionBuilder builder(rig);
        builder.AddArkit(name, 1.0f);
        add(name, builder.Finish());
      }
      break;
    case BlendshapeSet::kActionUnits:
      for (int number : kFacsActionUnits) {
        ExpressionBuilder builder(rig);
        builder.AddActionUnit({number, 1.0f, 0});
        add("AU" + std::to_string(number), builder.Finish());
      }
      break;
    case BlendshapeSet::kParams:
      for (size_t i = 0; i < rig.params().size(); ++i) {
        const RigParam& param = rig.params()[i];
        RigParams params = rig.Neutral();
        params.values[i] = param.max;
        add(param.name, params);
        if (param.min < 0.0f) {
          params.values[i] = param.min;
          add(param.name + "_min", params);
        }
      }
      break;
  }
  return mesh;
}

}  // namespace facies
