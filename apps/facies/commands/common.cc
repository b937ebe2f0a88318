#include "commands/common.h"

#include <cstdio>

#include "facies/core/error.h"
#include "facies/core/io/mesh_io.h"
#include "facies/model/ict_head.h"

namespace facies::cli {
namespace fs = std::filesystem;

Mesh LoadMeshOrBuiltin(const std::string& path) {
  return path.empty() ? LoadBuiltinHead() : ReadMesh(path);
}

void CheckNotAnInput(const fs::path& output, const std::vector<std::string>& inputs) {
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (!input.empty() && fs::equivalent(output, input, ec)) {
      throw Error(output.string() + ": refusing to overwrite the input file");
    }
  }
}

void CheckOutputFolder(const std::filesystem::path& output) {
  const std::filesystem::path folder = output.parent_path();
  std::error_code error;
  if (!folder.empty() && !std::filesystem::is_directory(folder, error)) {
    throw Error("cannot write '" + output.string() + "': the folder '" + folder.string() +
                "' does not exist");
  }
}

void PrintNotes(const std::vector<std::string>& notes) {
  for (const std::string& note : notes) std::fprintf(stderr, "facies: note: %s\n", note.c_str());
}

bool IsGltfPath(const std::string& path) {
  const auto format = MeshFormatFromString(fs::path(path).extension().string());
  return format == MeshFormat::kGlb || format == MeshFormat::kGltf;
}

std::string WithThousands(long long value) {
  std::string digits = std::to_string(value < 0 ? -value : value);
  for (int i = static_cast<int>(digits.size()) - 3; i > 0; i -= 3) digits.insert(i, ",");
  return value < 0 ? "-" + digits : digits;
}

}  // namespace facies::cli
