// facies convert IN OUT: any supported mesh format to any other.
#include <cstdio>

#include "commands/commands.h"
#include "commands/common.h"
#include "facies/core/io/gltf.h"
#include "facies/core/io/mesh_io.h"

namespace facies::cli {
namespace {

struct ConvertOptions {
  std::string input;
  std::string output;
};

bool IsGltf(MeshFormat format) { return format == MeshFormat::kGltf || format == MeshFormat::kGlb; }

void RunConvert(const ConvertOptions& options) {
  const MeshFormat out_format = MeshFormatForPath(options.output);  // before any work
  CheckNotAnInput(options.output, {options.input});
  const MeshFormat in_format = DetectMeshFormat(options.input);
  Mesh mesh;
  if (IsGltf(in_format) && IsGltf(out_format)) {
    // glTF to glTF keeps the weight animations too.
    const GltfScene scene = ReadGltf(options.input);
    WriteGltf(scene, options.output);
    mesh = scene.mesh;
  } else {
    mesh = ReadMesh(options.input);
    PrintNotes(WriteMesh(mesh, options.output));
  }
  std::printf("wrote %s (%s, %s vertices, %s faces)\n", options.output.c_str(),
              ToString(out_format), WithThousands(mesh.NumVertices()).c_str(),
              WithThousands(mesh.NumFaces()).c_str());
}

}  // namespace

void AddConvertCommand(CLI::App& app) {
  auto options = std::make_shared<ConvertOptions>();
  CLI::App* command = app.add_subcommand(
      "convert",
      "Convert a mesh between OBJ, PLY, glTF and GLB (the format follows the extension)");
  command->add_option("input", options->input, "Mesh to read")->required();
  command->add_option("output", options->output, "Mesh to write (.obj, .ply, .gltf, .glb)")
      ->required();
  command->callback([options] { RunConvert(*options); });
}

}  // namespace facies::cli
