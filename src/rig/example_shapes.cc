#include "facies/rig/example_shapes.h"

#include <algorithm>
#include <cstring>
#include <nlohmann/json.hpp>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/io/mesh_io.h"
#include "facies/core/limits.h"
#include "facies_internal/json_fields.h"

namespace facies {
namespace fs = std::filesystem;
namespace {

constexpr int64_t kMaxShapes = 10000;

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
  const nlohmann::json document = internal::ParseJson(index_json, src);
  const internal::Field index(document, src);
  index.Object("{\"shape\": [N, V, 3], \"shapes\": [...]}");
  const std::vector<internal::Field> shape =
      index.Get("shape", "[shapes, vertices, 3]").Elements("[shapes, vertices, 3]", 3);
  const int64_t count = shape[0].AsInteger(1, kMaxShapes);
  const int64_t vertices = shape[1].AsInteger(1, limits::kMaxMeshVertices);
  if (!(shape[2].AsNumber() == 3)) shape[2].Expected("3 (x, y, z)");
  if (vertices != num_vertices) {
    shape[1].Fail("the shapes have " + std::to_string(vertices) + " vertices, the head has " +
                  std::to_string(num_vertices));
  }
  const std::string names_wanted = "an array of " + std::to_string(count) + " names";
  const std::vector<internal::Field> names =
      index.Get("shapes", names_wanted).Elements(names_wanted, static_cast<size_t>(count));
  const uint64_t expected = static_cast<uint64_t>(count) * vertices * 3 * sizeof(float);
  if (data.size() != expected) {
    throw Error(src + ": the data file has " + std::to_string(data.size()) + " bytes, expected " +
                std::to_string(expected) + " (" + std::to_string(count) + " shapes of " +
                std::to_string(vertices) + " vertices, float32)");
  }
  std::vector<ExampleShape> shapes;
  for (int64_t i = 0; i < count; ++i) {
    const internal::Field& name = names[static_cast<size_t>(i)];
    const std::string where = name.Where();
    const std::string what =
        "a name of 1 to " + std::to_string(limits::kMaxIdLength) + " characters";
    const std::string label = name.AsString(what);
    if (label.empty() || label.size() > limits::kMaxIdLength) name.Expected(what);
    ExampleShape example{label, Positions(vertices, 3)};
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
