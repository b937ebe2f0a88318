// facies info [MESH]: what a mesh holds; --formats: what this build reads and writes.
#include <cstdio>
#include <map>

#include "commands/animation_output.h"
#include "commands/commands.h"
#include "commands/common.h"
#include "facies/core/bounding_box.h"
#include "facies/core/error.h"
#include "facies/core/triangulation.h"

namespace facies::cli {
namespace {

struct InfoOptions {
  std::string mesh;
  bool landmarks = false;
  bool formats = false;
};

std::string Units(double meters_per_unit) {
  if (meters_per_unit == 0.01) return "centimetres";
  if (meters_per_unit == 0.001) return "millimetres";
  if (meters_per_unit == 1.0) return "metres";
  if (meters_per_unit <= 0) return "unknown";
  return std::to_string(meters_per_unit) + " m per unit";
}

void RunInfo(const InfoOptions& options) {
  if (options.formats) {
    if (!options.mesh.empty()) throw Error("--formats: lists the formats; give no mesh");
    std::printf("meshes      obj, ply, gltf, glb (read and written)\nanimations\n");
    std::string table = CliAnimationFormats().Table();
    for (size_t start = 0; start < table.size();) {
      const size_t end = table.find('\n', start);
      std::printf("  %s\n", table.substr(start, end - start).c_str());
      start = end + 1;
    }
    return;
  }
  const Mesh mesh = LoadMeshOrBuiltin(options.mesh);
  std::map<int, int> sizes;
  for (int f = 0; f < mesh.NumFaces(); ++f) ++sizes[mesh.FaceSize(f)];
  std::string breakdown;
  for (const auto& [size, count] : sizes) {
    if (!breakdown.empty()) breakdown += ", ";
    breakdown += WithThousands(count) + (size == 3   ? " triangles"
                                         : size == 4 ? " quads"
                                                     : " " + std::to_string(size) + "-gons");
  }
  std::printf("mesh        %s\n",
              options.mesh.empty() ? "built-in head (ICT-FaceKit)" : options.mesh.c_str());
  std::printf("vertices    %s\n", WithThousands(mesh.NumVertices()).c_str());
  std::printf("faces       %s (%s)\n", WithThousands(mesh.NumFaces()).c_str(), breakdown.c_str());
  std::printf("triangles   %s when triangulated\n",
              WithThousands(Triangulate(mesh).triangles.rows()).c_str());
  const char* layout = mesh.uv_layout() == UvLayout::kPerCorner   ? "per corner"
                       : mesh.uv_layout() == UvLayout::kPerVertex ? "per vertex"
                                                                  : "none";
  std::printf("uvs         %s (%s)\n", WithThousands(mesh.uvs.rows()).c_str(), layout);
  std::printf("materials   %zu", mesh.materials.size());
  for (size_t m = 0; m < mesh.materials.size(); ++m) {
    std::printf("%s%s", m == 0 ? ": " : ", ", mesh.materials[m].name.c_str());
  }
  std::printf("\nmorph targets %zu\n", mesh.morph_targets.size());
  std::printf("parts       %zu\n", mesh.parts.size());
  for (const Part& part : mesh.parts) {
    std::printf("  %-22s %7s vertices %7s faces\n", part.name.c_str(),
                WithThousands(static_cast<long long>(part.vertices.size())).c_str(),
                WithThousands(static_cast<long long>(part.faces.size())).c_str());
  }
  std::printf("landmarks   %zu%s\n", mesh.landmarks.size(),
              mesh.landmarks.empty() || options.landmarks ? "" : " (list them with --landmarks)");
  if (options.landmarks) {
    for (const Landmark& landmark : mesh.landmarks) {
      const auto p = mesh.positions.row(landmark.vertex);
      std::printf("  %-26s vertex %6d  (%8.3f, %8.3f, %8.3f)\n", landmark.name.c_str(),
                  landmark.vertex, p.x(), p.y(), p.z());
    }
  }
  const Box3f box = BoundingBox(mesh.positions);
  if (!box.isEmpty()) {
    const Vec3f size = box.sizes();
    std::printf("bounds      min (%.3f, %.3f, %.3f)  max (%.3f, %.3f, %.3f)\n", box.min().x(),
                box.min().y(), box.min().z(), box.max().x(), box.max().y(), box.max().z());
    std::printf("size        %.3f x %.3f x %.3f\n", size.x(), size.y(), size.z());
  }
  std::printf("units       %s\n", Units(mesh.meters_per_unit).c_str());
}

}  // namespace

void AddInfoCommand(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* command = app.add_subcommand(
      "info", "Show what a mesh holds: vertices, faces, UVs, parts, landmarks, bounds, units");
  command->add_option("mesh", options->mesh,
                      "OBJ, PLY, glTF or GLB file (default: the built-in head)");
  command->add_flag("--landmarks", options->landmarks, "List every landmark with its position");
  command->add_flag("--formats", options->formats,
                    "List the mesh and animation formats this build reads and writes");
  command->callback([options] { RunInfo(*options); });
}

}  // namespace facies::cli
