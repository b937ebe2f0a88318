#include "facies/rig/example_shapes.h"

#include <algorithm>
#include <cstring>
#include <nlohmann/json.hpp>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/io/mesh_io.h"
#include "facies/core/json_text.h"
#include "facies/core/limits.h"

namespace facies {
namespace fs = std::filesystem;
namespace {

constexpr int64_t kMaxShapes = 10000;

int64_t Count(const nlohmann::json& value, const std::string& where, int64_t max) {
  if (!value.is_number_unsigned() || value.get<uint64_t>() < 1 ||
      value.get<uint64_t>() > static_cast<uint64_t>(max)) {  // max > 0
    throw Error(where + ": expected a whole number from 1 to " + std::to_string(max) + ", got " +
                Excerpt(value.dump()));
  }
  return value.get<int64_t>();
}

bool IsMeshFile(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".obj" || ext == ".ply" || ext == ".gltf" || ext == ".glb";
}

}  // namespace

std::vector<ExampleShape> ParseExampleShapes(std::string_view index_json, std::string_view data,
                                             std::string_view source, int num_vertices) {
  const std::string src(source);
  CheckJsonNesting(index_json, src);
  const nlohmann::json index = nlohmann::json::parse(index_json.begin(), index_json.end(), nullptr,
                                                     /*allow_exceptions=*/false);
  if (index.is_discarded()) throw Error(src + ": not valid JSON");
  if (!index.is_object()) throw Error(src + ": expected {\"shape\": [N, V, 3], \"shapes\": [...]}");
  const auto shape = index.find("shape");
  if (shape == index.end() || !shape->is_array() || shape->size() != 3) {
    throw Error(src + ": shape: expected [shapes, vertices, 3]");
  }
  const int64_t count = Count((*shape)[0], src + ": shape[0]", kMaxShapes);
  const int64_t vertices = Count((*shape)[1], src + ": shape[1]", limits::kMaxMeshVertices);
  if ((*shape)[2] != 3) throw Error(src + ": shape[2]: expected 3 (x, y, z)");
  if (vertices != num_vertices) {
    throw Error(src + ": shape[1]: the shapes have " + std::to_string(vertices) +
                " vertices, the head has " + std::to_string(num_vertices));
  }
  const auto names = index.find("shapes");
  if (names == index.end() || !names->is_array() || static_cast<int64_t>(names->size()) != count) {
    throw Error(src + ": shapes: expected an array of " + std::to_string(count) + " names");
  }
  const uint64_t expected = static_cast<uint64_t>(count) * vertices * 3 * sizeof(float);
  if (data.size() != expected) {
    throw Error(src + ": the data file has " + std::to_string(data.size()) + " bytes, expected " +
                std::to_string(expected) + " (" + std::to_string(count) + " shapes of " +
                std::to_string(vertices) + " vertices, float32)");
  }
  std::vector<ExampleShape> shapes;
  for (int64_t i = 0; i < count; ++i) {
    const std::string where = src + ": shapes[" + std::to_string(i) + "]";
    const nlohmann::json& name = (*names)[i];
    if (!name.is_string() || name.get<std::string>().empty() ||
        name.get<std::string>().size() > limits::kMaxIdLength) {
      throw Error(where + ": expected a name of 1 to " + std::to_string(limits::kMaxIdLength) +
                  " characters");
    }
    ExampleShape example{name.get<std::string>(), Positions(vertices, 3)};
    for (const ExampleShape& other : shapes) {
      if (other.label == example.label)
        throw Error(where + ": '" + Excerpt(example.label) + "' is named twice");
    }
    // Positions is row-major #V by 3, the file's layout.
    std::memcpy(example.offsets.data(), data.data() + i * vertices * 3 * sizeof(float),
                vertices * 3 * sizeof(float));
    if (!example.offsets.allFinite()) throw Error(where + ": a non-finite offset");
    if (example.offsets.cwiseAbs().maxCoeff() > limits::kMaxCoordinate)
      throw Error(where + ": an offset beyond " + FormatNumber(limits::kMaxCoordinate));
    shapes.push_back(std::move(example));
  }
  return shapes;
}

std::vector<ExampleShape> ReadExampleShapes(const fs::path& path, const Mesh& rest) {
  if (!fs::is_directory(path)) {
    fs::path data = path;
    data.replace_extension(".f32");
    return ParseExampleShapes(ReadFileToString(path), ReadFileToString(data), path.string(),
                              rest.NumVertices());
  }
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(path)) {
    if (IsMeshFile(entry.path())) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    throw Error(path.string() + ": no example shapes (expected <label>.obj, .ply, .gltf or .glb)");
  }
  std::vector<ExampleShape> shapes;
  for (const fs::path& file : files) {
    const Mesh mesh = ReadMesh(file);
    if (mesh.NumVertices() != rest.NumVertices()) {
      throw Error(file.string() + ": " + std::to_string(mesh.NumVertices()) +
                  " vertices, the head has " + std::to_string(rest.NumVertices()) +
                  " (an example is the head posed, vertex for vertex)");
    }
    shapes.push_back({file.stem().string(), mesh.positions - rest.positions});
  }
  return shapes;
}

std::string ArkitLabel(std::string_view label) {
  std::string out(label);
  for (const auto& [suffix, side] :
       {std::pair<std::string, std::string>{"_L", "Left"}, {"_R", "Right"}}) {
    if (out.size() > 2 && out.ends_with(suffix)) {
      const std::string base = out.substr(0, out.size() - 2);
      // ARKit's unsided shapes keep the kit's sided name.
      if (base == "browInnerUp" || base == "cheekPuff" || base == "mouthRollUpper") return out;
      return base + side;
    }
  }
  return out;
}

}  // namespace facies
