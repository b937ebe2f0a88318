// Helpers shared by the verbs: loading the input mesh (or the built-in head) and reporting.
#pragma once

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "facies/core/limits.h"
#include "facies/core/mesh.h"

namespace facies::cli {

// The mesh at `path` (parts and materials that declare no role get the kit's where they have
// its names: AssignIctRoles), or the built-in head when `path` is empty.
Mesh LoadMeshOrBuiltin(const std::string& path);
// Refuses to write over an input file (same file, whatever the spelling of the path).
void CheckNotAnInput(const std::filesystem::path& output, const std::vector<std::string>& inputs);
// Throws facies::Error when the output's folder does not exist (before any long work).
void CheckOutputFolder(const std::filesystem::path& output);
// Prints the notes a writer returned, one "facies: note: ..." line each, to stderr.
void PrintNotes(const std::vector<std::string>& notes);
// Whether the path names a glTF file (.glb or .gltf).
bool IsGltfPath(const std::string& path);
// "26,719"
std::string WithThousands(long long value);

// Whether `text` is exactly a whole number (decimal digits, a leading '-' for signed T) that
// fits T; then *value holds it.
template <typename T>
bool ParseWhole(std::string_view text, T* value) {
  const auto result = std::from_chars(text.data(), text.data() + text.size(), *value);
  return !text.empty() && result.ec == std::errc() && result.ptr == text.data() + text.size();
}

// CLI11 checks of an option's text as typed, before it is converted: CLI::Range lets "nan"
// through and CLI11's integer conversions wrap values out of the type's range.
// A finite number in [min, max] ((min, max] when `exclusive_min`).
CLI::Validator FiniteNumber(double min, double max, bool exclusive_min = false);
// A whole number in [min, max], written in decimal digits (a leading '-' when min < 0).
CLI::Validator WholeNumber(int64_t min, int64_t max);
// A whole number in [0, 2^64 - 1].
CLI::Validator UnsignedWholeNumber();

// --backend auto|gl|cpu, on every verb that renders (facies::RenderBackendFromString reads it).
void AddBackendOption(CLI::App* command, std::string* backend);

// --voice, --rate and --pitch, on every verb that synthesises speech (SynthesisOptions).
void AddVoiceOptions(CLI::App* command, std::string* voice, int* rate, int* pitch);

}  // namespace facies::cli
