#include "commands/common.h"

#include <cmath>
#include <cstdio>

#include "facies/core/error.h"
#include "facies/core/io/mesh_io.h"
#include "facies/core/limits.h"
#include "facies/model/ict_head.h"

namespace facies::cli {
namespace fs = std::filesystem;

Mesh LoadMeshOrBuiltin(const std::string& path) {
  if (path.empty()) return LoadBuiltinHead();
  Mesh mesh = ReadMesh(path);
  AssignIctRoles(&mesh);  // a file that stores no roles but has the kit's names
  return mesh;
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

CLI::Validator FiniteNumber(double min, double max, bool exclusive_min) {
  const std::string range =
      (exclusive_min ? "(" : "[") + FormatNumber(min) + ", " + FormatNumber(max) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double value = 0;
        const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
        const bool number = !text.empty() && result.ec == std::errc() &&
                            result.ptr == text.data() + text.size() && std::isfinite(value);
        if (number && (exclusive_min ? value > min : value >= min) && value <= max) return {};
        return "expected a number in " + range + ", got '" + Excerpt(text) + "'";
      },
      "NUMBER in " + range);
}

CLI::Validator WholeNumber(int64_t min, int64_t max) {
  const std::string range = std::to_string(min) + ".." + std::to_string(max);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        int64_t value = 0;
        if (ParseWhole(text, &value) && value >= min && value <= max) return {};
        return "expected a whole number in " + range + ", got '" + Excerpt(text) + "'";
      },
      "INTEGER in " + range);
}

CLI::Validator UnsignedWholeNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        uint64_t value = 0;
        if (ParseWhole(text, &value)) return {};
        return "expected a whole number in 0..18446744073709551615, got '" + Excerpt(text) + "'";
      },
      "INTEGER >= 0");
}

void AddBackendOption(CLI::App* command, std::string* backend) {
  command
      ->add_option("--backend", *backend,
                   "auto (a GPU through EGL when there is one, else the CPU rasterizer), gl "
                   "(OpenGL whatever the driver, llvmpipe without a GPU) or cpu")
      ->check(CLI::IsMember({"auto", "gl", "cpu"}))
      ->capture_default_str();
}

void AddVoiceOptions(CLI::App* command, std::string* voice, int* rate, int* pitch) {
  command->add_option("--voice", *voice, "espeak-ng voice (see 'facies voices')")
      ->capture_default_str();
  command->add_option("--rate", *rate, "Words per minute (80-450)")
      ->check(WholeNumber(80, 450))
      ->capture_default_str();
  command->add_option("--pitch", *pitch, "Base pitch (0-100)")
      ->check(WholeNumber(0, 100))
      ->capture_default_str();
}

}  // namespace facies::cli
