// facies sheet (--au all|1,2,.. | --emotion all|... | --arkit all|... | --viseme all|... |
// --param all|GROUP|name,...) -o
// sheet.png: a labelled grid of renders, one per shape, to check a rig at a glance.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <tuple>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/progress.h"
#include "commands/rig_common.h"
#include "facies/calibrate/rig_calibration.h"
#include "facies/core/error.h"
#include "facies/render/contact_sheet.h"
#include "facies/render/renderer.h"
#include "facies/rig/example_shapes.h"
#include "facies/rig/pose_catalog.h"

namespace facies::cli {
namespace {

struct SheetCommandOptions {
  std::string mesh, rig;
  std::string aus, emotions, arkit, visemes, params, examples;
  std::string camera = "face";
  std::string backend = "auto";
  int size = 256;
  int columns = 6;
  PhysicsFlags physics;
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

void RunSheet(const SheetCommandOptions& o) {
  if (std::filesystem::path(o.output).extension() != ".png")
    throw Error(o.output + ": a contact sheet is a .png");
  CheckNotAnInput(o.output, {o.mesh, o.rig, o.examples, o.physics.config});
  const int chosen = !o.aus.empty() + !o.emotions.empty() + !o.arkit.empty() + !o.visemes.empty() +
                     !o.params.empty() + !o.examples.empty();
  if (chosen != 1) {
    throw Error(
        "choose one of --au, --emotion, --arkit, --viseme, --param (a list, or 'all') or "
        "--examples");
  }
  RenderOptions render;
  render.width = render.height = o.size;
  render.camera = CameraPresetFromString(o.camera);
  render.Check();
  const Rig rig = LoadRig(o.mesh, o.rig, o.physics);
  const bool physics = !rig.skin_stages().empty();
  std::unique_ptr<Progress> progress;
  SheetOptions options;
  options.render = render;
  options.columns = o.columns;
  options.progress = [&progress](int done, int total) {
    if (done == 0)
      progress = std::make_unique<Progress>("sheet", total, "renders");
    else
      progress->Update(done);
  };
  Renderer renderer(RenderBackendFromString(o.backend));
  Image sheet;
  size_t renders = 0;
  if (!o.examples.empty()) {
    // Each measured example beside the rig's shape for its label.
    std::vector<Mesh> meshes;
    std::vector<std::string> labels;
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
    sheet = RenderMeshSheet(meshes, labels, options, &renderer);
    renders = meshes.size();
  } else {
    const auto [catalog, list, option] =
        !o.aus.empty()        ? std::tuple(PoseCatalog::kActionUnits, o.aus, "--au")
        : !o.emotions.empty() ? std::tuple(PoseCatalog::kEmotions, o.emotions, "--emotion")
        : !o.params.empty()   ? std::tuple(PoseCatalog::kParams, o.params, "--param")
        : !o.visemes.empty()  ? std::tuple(PoseCatalog::kVisemes, o.visemes, "--viseme")
                              : std::tuple(PoseCatalog::kArkit, o.arkit, "--arkit");
    std::vector<NamedPose> poses;
    try {
      poses = CatalogPoses(rig, catalog, list == "all" ? std::vector<std::string>{} : Split(list));
    } catch (const Error& e) {
      throw Error(std::string(option) + ": " + e.what());
    }
    if (physics) {
      // Each pose as the geometric rig makes it, beside the simulated tissue's.
      std::vector<Mesh> meshes;
      std::vector<std::string> labels;
      for (const NamedPose& pose : poses) {
        Mesh geometric = rig.rest();
        rig.DeformGeometry(pose.params, &geometric.positions);
        meshes.push_back(std::move(geometric));
        labels.push_back(pose.label);
        meshes.push_back(rig.Pose(pose.params));
        labels.push_back(pose.label + " physics");
      }
      sheet = RenderMeshSheet(meshes, labels, options, &renderer);
      renders = meshes.size();
    } else {
      sheet = RenderPoseSheet(rig, poses, options, &renderer);
      renders = poses.size();
    }
  }
  WritePng(sheet, o.output);
  std::printf("wrote %s (%zu renders, %dx%d)\n", o.output.c_str(), renders, sheet.width,
              sheet.height);
}

}  // namespace

void AddSheetCommand(CLI::App& app) {
  auto o = std::make_shared<SheetCommandOptions>();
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
  AddPhysicsOptions(command, &o->physics);
  command->add_option("--columns", o->columns, "Renders per row")
      ->check(WholeNumber(1, 20))
      ->capture_default_str();
  AddBackendOption(command, &o->backend);
  command->add_option("-o,--output", o->output, "PNG to write")->required();
  command->callback([o] { RunSheet(*o); });
}

}  // namespace facies::cli
