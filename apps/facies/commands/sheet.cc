// facies sheet (--au all|1,2,.. | --emotion all|... | --arkit all|... | --viseme all|... |
// --param all|GROUP|name,...) -o
// sheet.png: a labelled grid of renders, one per shape, to check a rig at a glance.
#include <algorithm>
#include <cstdio>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/progress.h"
#include "commands/rig_common.h"
#include "facies/calibrate/rig_calibration.h"
#include "facies/core/error.h"
#include "facies/render/contact_sheet.h"
#include "facies/render/renderer.h"
#include "facies/rig/example_shapes.h"
#include "facies/rig/expressions.h"

namespace facies::cli {
namespace {

struct SheetOptions {
  std::string mesh, rig;
  std::string aus, emotions, arkit, visemes, params, examples;
  std::string camera = "face";
  int size = 256;
  int columns = 6;
  std::string output;
};

std::vector<std::string> Split(const std::string& list) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= list.size()) {
    const size_t comma = list.find(',', start);
    const std::string item =
        list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!item.empty()) out.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

void RunSheet(const SheetOptions& o) {
  if (std::filesystem::path(o.output).extension() != ".png")
    throw Error(o.output + ": a contact sheet is a .png");
  CheckNotAnInput(o.output, {o.mesh, o.rig, o.examples});
  const int chosen = !o.aus.empty() + !o.emotions.empty() + !o.arkit.empty() + !o.visemes.empty() +
                     !o.params.empty() + !o.examples.empty();
  if (chosen != 1) {
    throw Error(
        "choose one of --au, --emotion, --arkit, --viseme, --param (a list, or 'all') or "
        "--examples");
  }
  const Rig rig = LoadRig(o.mesh, o.rig);
  std::vector<std::string> labels;
  std::vector<RigParams> poses;
  std::vector<Mesh> meshes;  // posed directly (the examples), rendered after the poses
  if (!o.examples.empty()) {
    // Each measured example beside the rig's shape for its label.
    for (const ExampleShape& example : ReadExampleShapes(o.examples, rig.rest())) {
      const std::optional<Positions> made = RigShapeForLabel(rig, example.label);
      if (!made) continue;
      Mesh measured = rig.rest(), ours = rig.rest();
      measured.positions += example.offsets;
      ours.positions += *made;
      meshes.push_back(std::move(measured));
      labels.push_back(example.label);
      meshes.push_back(std::move(ours));
      labels.push_back("rig");
    }
  } else if (!o.aus.empty()) {
    std::vector<std::string> units = Split(o.aus);
    if (o.aus == "all") {
      units.clear();
      for (int number : kFacsActionUnits) units.push_back(std::to_string(number));
    }
    for (const std::string& unit : units) {
      ExpressionBuilder builder(rig);
      builder.AddActionUnit(ParseActionUnit(unit, ""));
      poses.push_back(builder.Finish());
      labels.push_back("AU" + unit);
    }
  } else if (!o.emotions.empty()) {
    std::vector<std::string> names = Split(o.emotions);
    if (o.emotions == "all") {
      names.clear();
      for (Emotion e : kEmotions) names.push_back(ToString(e));
    }
    for (const std::string& name : names) {
      ExpressionBuilder builder(rig);
      builder.AddEmotion(EmotionFromString(name), 1.0f);
      poses.push_back(builder.Finish());
      labels.push_back(name);
    }
  } else if (!o.params.empty()) {
    // Each parameter at its maximum, and those that go below zero at their minimum too.
    std::vector<std::string> names;
    if (o.params == "all") {
      for (const RigParam& param : rig.params()) names.push_back(param.name);
    } else {
      for (const std::string& item : Split(o.params)) {
        const auto group = std::find_if(rig.spec().groups.begin(), rig.spec().groups.end(),
                                        [&](const auto& g) { return g.first == item; });
        if (group != rig.spec().groups.end()) {
          names.insert(names.end(), group->second.begin(), group->second.end());
        } else {
          names.push_back(item);
        }
      }
    }
    for (const std::string& name : names) {
      const int index = rig.FindParam(name);
      if (index < 0)
        throw Error("--param: '" + name + "' is neither a parameter nor a group of the rig");
      const RigParam& param = rig.params()[index];
      for (float value : {param.max, param.min}) {
        if (value == 0.0f) continue;
        RigParams pose = rig.Neutral();
        pose.values[index] = value;
        poses.push_back(pose);
        labels.push_back(param.min < 0.0f ? name + (value > 0 ? " +" : " -") : name);
      }
    }
  } else if (!o.visemes.empty()) {
    const std::vector<std::string> names = o.visemes == "all" ? VisemeNames() : Split(o.visemes);
    for (const std::string& name : names) {
      ExpressionBuilder builder(rig);
      builder.AddViseme(name, 1.0f);
      poses.push_back(builder.Finish());
      labels.push_back(name);
    }
  } else {
    const std::vector<std::string> names =
        o.arkit == "all" ? ArkitBlendshapeNames() : Split(o.arkit);
    for (const std::string& name : names) {
      ExpressionBuilder builder(rig);
      builder.AddArkit(name, 1.0f);
      poses.push_back(builder.Finish());
      labels.push_back(name);
    }
  }
  RenderOptions options;
  options.width = options.height = o.size;
  options.camera = CameraPresetFromString(o.camera);
  options.Check();
  Renderer renderer;
  std::vector<Image> tiles;
  Progress progress("sheet", static_cast<int>(poses.size() + meshes.size()), "renders");
  for (const RigParams& pose : poses) {
    tiles.push_back(renderer.Render(rig.Pose(pose), options));
    progress.Update(static_cast<int>(tiles.size()));
  }
  for (const Mesh& mesh : meshes) {
    tiles.push_back(renderer.Render(mesh, options));
    progress.Update(static_cast<int>(tiles.size()));
  }
  const Image sheet = ContactSheet(tiles, labels, std::max(1, o.columns));
  WritePng(sheet, o.output);
  std::printf("wrote %s (%zu renders, %dx%d)\n", o.output.c_str(), tiles.size(), sheet.width,
              sheet.height);
}

}  // namespace

void AddSheetCommand(CLI::App& app) {
  auto o = std::make_shared<SheetOptions>();
  CLI::App* command =
      app.add_subcommand("sheet",
                         "A labelled grid of renders: every AU, emotion, ARKit shape, "
                         "viseme or rig parameter");
  command->add_option("mesh", o->mesh, "Mesh (default: the built-in head)");
  command->add_option("--rig", o->rig, "Rig file (default: the built-in head's rig)");
  command->add_option("--au", o->aus, "Action units: 'all' or a list 1,2,L12");
  command->add_option("--emotion", o->emotions, "Emotions: 'all' or a list");
  command->add_option("--arkit", o->arkit, "ARKit shapes: 'all' or a list");
  command->add_option("--viseme", o->visemes, "Visemes (sil, PP, FF, ... ou): 'all' or a list");
  command->add_option("--param", o->params,
                      "Rig parameters at their limits: 'all', a group (direct, brows, mouth, "
                      "...) or a list of names");
  command->add_option("--examples", o->examples,
                      "Measured example shapes (as for rig calibrate), each beside the rig's "
                      "shape for its label");
  command->add_option("--camera", o->camera, "Camera preset (as for render)")
      ->capture_default_str();
  command->add_option("--size", o->size, "Size of each render, pixels")
      ->check(WholeNumber(32, 1024))
      ->capture_default_str();
  command->add_option("--columns", o->columns, "Renders per row")
      ->check(WholeNumber(1, 20))
      ->capture_default_str();
  command->add_option("-o,--output", o->output, "PNG to write")->required();
  command->callback([o] { RunSheet(*o); });
}

}  // namespace facies::cli
