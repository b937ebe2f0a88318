#include "facies/core/io/gltf.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/json_text.h"
#include "facies/core/limits.h"
#include "facies/core/normals.h"
#include "facies/core/triangulation.h"
#include "io/gltf_model_builder.h"
#include "io/gltf_morph_targets.h"
#include "io/metadata.h"

namespace facies {
namespace fs = std::filesystem;
namespace {

using nlohmann::json;

constexpr const char* kVertexIdAttribute = "_VERTEX_ID";
// The OBJ-convention UV, written only when glTF's flip (v' = 1 - v) would lose bits of it.
constexpr const char* kExactUvAttribute = "_FACIES_UV";

// ---------------------------------------------------------------------------------------------
// Writing

tinygltf::Value ToValue(const json& j) {
  if (j.is_object()) {
    tinygltf::Value::Object object;
    for (const auto& [key, value] : j.items()) object[key] = ToValue(value);
    return tinygltf::Value(std::move(object));
  }
  if (j.is_array()) {
    tinygltf::Value::Array array;
    for (const json& value : j) array.push_back(ToValue(value));
    return tinygltf::Value(std::move(array));
  }
  if (j.is_string()) return tinygltf::Value(j.get<std::string>());
  if (j.is_boolean()) return tinygltf::Value(j.get<bool>());
  if (j.is_number_integer()) return tinygltf::Value(j.get<int>());
  if (j.is_number()) return tinygltf::Value(j.get<double>());
  return tinygltf::Value();
}

float FlipV(float v) { return static_cast<float>(1.0 - static_cast<double>(v)); }

tinygltf::Material ToGltf(const Material& m) {
  tinygltf::Material out;
  out.name = m.name;
  out.pbrMetallicRoughness.baseColorFactor = {m.diffuse.x(), m.diffuse.y(), m.diffuse.z(),
                                              m.opacity};
  out.pbrMetallicRoughness.metallicFactor = 0.0;
  // Blinn-Phong exponent to GGX roughness, the usual alpha = sqrt(2 / (n + 2)) match.
  out.pbrMetallicRoughness.roughnessFactor =
      std::clamp(std::sqrt(2.0 / (m.shininess + 2.0)), 0.0, 1.0);
  if (m.opacity < 1.0f) out.alphaMode = "BLEND";
  out.extras = ToValue({{"facies",
                         {{"specular", {m.specular.x(), m.specular.y(), m.specular.z()}},
                          {"shininess", m.shininess}}}});
  return out;
}

void AddAnimation(const MorphAnimation& animation, int num_targets, const std::string& where,
                  internal::GltfModelBuilder* builder) {
  const size_t keys = animation.times.size();
  const bool cubic = animation.interpolation == Interpolation::kCubicSpline;
  if (keys == 0) throw Error(where + ": the animation has no keys");
  for (size_t k = 1; k < keys; ++k) {
    if (!(animation.times[k] > animation.times[k - 1])) {
      throw Error(where + ": key times must increase (key " + std::to_string(k) + ")");
    }
  }
  auto check_shape = [&](const Eigen::MatrixXf& m, const char* what) {
    if (static_cast<size_t>(m.rows()) != keys || m.cols() != num_targets) {
      throw Error(where + ": " + what + " is " + std::to_string(m.rows()) + " by " +
                  std::to_string(m.cols()) + ", expected " + std::to_string(keys) + " keys by " +
                  std::to_string(num_targets) + " morph targets");
    }
  };
  check_shape(animation.weights, "weights");
  if (cubic) {
    check_shape(animation.in_tangents, "in_tangents");
    check_shape(animation.out_tangents, "out_tangents");
  }
  std::vector<float> output;
  output.reserve(keys * num_targets * (cubic ? 3 : 1));
  for (size_t k = 0; k < keys; ++k) {
    auto append = [&](const Eigen::MatrixXf& m) {
      for (int t = 0; t < num_targets; ++t) output.push_back(m(k, t));
    };
    if (cubic) append(animation.in_tangents);
    append(animation.weights);
    if (cubic) append(animation.out_tangents);
  }
  tinygltf::AnimationSampler sampler;
  sampler.input = builder->AddFloats(animation.times, 1, true, 0);
  sampler.output = builder->AddFloats(output, 1, false, 0);
  sampler.interpolation = ToString(animation.interpolation);
  tinygltf::Animation out;
  out.name = animation.name;
  out.samplers.push_back(sampler);
  tinygltf::AnimationChannel channel;
  channel.sampler = 0;
  channel.target_node = 0;
  channel.target_path = "weights";
  out.channels.push_back(channel);
  builder->model().animations.push_back(std::move(out));
}

std::string Serialize(tinygltf::Model* model, bool binary) {
  tinygltf::TinyGLTF writer;
  std::ostringstream stream;
  if (!writer.WriteGltfSceneToStream(model, stream, /*prettyPrint=*/!binary, binary)) {
    throw Error("tinygltf could not serialise the model");
  }
  return stream.str();
}

// ---------------------------------------------------------------------------------------------
// Reading

// Reads accessors after checking every index and byte range against the file.
class AccessorReader {
 public:
  AccessorReader(const tinygltf::Model& model, std::string_view source)
      : model_(model), source_(source) {}

  [[noreturn]] void Fail(const std::string& what) const {
    throw Error(std::string(source_) + ": " + what);
  }

  // count by `components` floats, with a sparse accessor's values substituted. Float
  // accessors only, unless `quantized`: then also BYTE and SHORT, normalised or not, as
  // KHR_mesh_quantization allows for morph-target displacements (values as stored, not
  // dequantized: the node's transform does that).
  std::vector<float> Floats(int index, int components, const std::string& what,
                            bool quantized = false) const {
    const tinygltf::Accessor& accessor = Get(index, what);
    const int type = accessor.componentType;
    const size_t size = type == TINYGLTF_COMPONENT_TYPE_FLOAT                ? 4
                        : type == TINYGLTF_COMPONENT_TYPE_SHORT && quantized ? 2
                        : type == TINYGLTF_COMPONENT_TYPE_BYTE && quantized  ? 1
                                                                             : 0;
    if (size == 0) {
      Fail(Name(index, what) + ": component type " + std::to_string(type) +
           " is not supported (expected 5126, float" +
           (quantized ? "; or 5120 or 5122, KHR_mesh_quantization's byte and short)" : ")"));
    }
    CheckType(index, accessor, components, what);
    const size_t element_size = size * components;
    CheckRange(index, accessor, element_size, what);
    // KHR_mesh_quantization's int-to-float: c, or max(c / 127, -1) and max(c / 32767, -1).
    const float normal = accessor.normalized ? (size == 1 ? 127.0f : 32767.0f) : 1.0f;
    auto decode = [&](const unsigned char* p, float* out) {
      for (int c = 0; c < components; ++c) {
        if (size == 4) {
          std::memcpy(&out[c], p + 4 * c, 4);
        } else {
          int16_t v = 0;
          if (size == 1) v = static_cast<int8_t>(p[c]);
          if (size == 2) std::memcpy(&v, p + 2 * c, 2);
          out[c] = accessor.normalized ? std::max(v / normal, -1.0f) : static_cast<float>(v);
        }
      }
    };
    std::vector<float> out(accessor.count * components, 0.0f);
    ForEachElement(index, accessor, element_size, what,
                   [&](size_t i, const unsigned char* p) { decode(p, &out[i * components]); });
    if (accessor.sparse.isSparse) {
      ForEachSparse(index, accessor, element_size, what,
                    [&](size_t i, const unsigned char* p) { decode(p, &out[i * components]); });
    }
    return out;
  }

  // A scalar accessor of unsigned integers (indices, vertex ids, face sizes).
  std::vector<uint32_t> Uints(int index, const std::string& what) const {
    const tinygltf::Accessor& accessor = Get(index, what);
    if (accessor.sparse.isSparse)
      Fail(Name(index, what) + ": a sparse accessor of integers is not supported");
    CheckType(index, accessor, 1, what);
    int size = 0;
    switch (accessor.componentType) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        size = 1;
        break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        size = 2;
        break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        size = 4;
        break;
      default:
        Fail(Name(index, what) + ": component type " + std::to_string(accessor.componentType) +
             " is not supported (expected an unsigned integer type)");
    }
    CheckRange(index, accessor, size, what);
    std::vector<uint32_t> out(accessor.count, 0);
    ForEachElement(index, accessor, size, what, [&](size_t i, const unsigned char* p) {
      uint32_t value = 0;
      if (size == 1) value = p[0];
      if (size == 2) {
        uint16_t v;
        std::memcpy(&v, p, 2);
        value = v;
      }
      if (size == 4) std::memcpy(&value, p, 4);
      out[i] = value;
    });
    return out;
  }

  // Vertex ids: FLOAT (what facies writes, exact below 2^24) or unsigned integers (files
  // written before that).
  std::vector<uint32_t> Ids(int index, const std::string& what) const {
    if (Get(index, what).componentType != TINYGLTF_COMPONENT_TYPE_FLOAT) return Uints(index, what);
    const std::vector<float> values = Floats(index, 1, what);
    std::vector<uint32_t> out(values.size());
    for (size_t i = 0; i < values.size(); ++i) {
      const float v = values[i];
      if (!(v >= 0 && v < static_cast<float>(limits::kMaxMeshVertices)) || v != std::floor(v)) {
        Fail(Name(index, what) + ": element " + std::to_string(i) + " is " + FormatNumber(v) +
             ", expected a whole number in 0..2^24");
      }
      out[i] = static_cast<uint32_t>(v);
    }
    return out;
  }

  size_t Count(int index, const std::string& what) const { return Get(index, what).count; }

 private:
  std::string Name(int index, const std::string& what) const {
    return "accessor " + std::to_string(index) + " (" + what + ")";
  }

  const tinygltf::Accessor& Get(int index, const std::string& what) const {
    if (index < 0 || static_cast<size_t>(index) >= model_.accessors.size()) {
      Fail(what + " names accessor " + std::to_string(index) + ", but the file has " +
           std::to_string(model_.accessors.size()));
    }
    return model_.accessors[index];
  }

  // Visits a sparse accessor's substitutions (glTF 2.0, 3.6.2.3): (its element index, the
  // value's bytes), after checking that there are 1 to count of them, that the indices
  // strictly increase below count and that both arrays lie inside their buffer views.
  template <typename Visit>
  void ForEachSparse(int index, const tinygltf::Accessor& accessor, size_t element_size,
                     const std::string& what, Visit&& visit) const {
    const auto& sparse = accessor.sparse;
    if (sparse.count < 1 || static_cast<size_t>(sparse.count) > accessor.count) {
      Fail(Name(index, what) + ": sparse.count is " + std::to_string(sparse.count) +
           ", expected 1 to " + std::to_string(accessor.count));
    }
    tinygltf::Accessor indices;
    indices.bufferView = sparse.indices.bufferView;
    indices.byteOffset = sparse.indices.byteOffset;
    indices.componentType = sparse.indices.componentType;
    indices.count = sparse.count;
    const size_t index_size = indices.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 1
                              : indices.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                              : indices.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT   ? 4
                                                                                                : 0;
    if (index_size == 0) {
      Fail(Name(index, what) + ": sparse indices of component type " +
           std::to_string(indices.componentType) + " (expected 5121, 5123 or 5125)");
    }
    tinygltf::Accessor values;
    values.bufferView = sparse.values.bufferView;
    values.byteOffset = sparse.values.byteOffset;
    values.count = sparse.count;
    if (indices.bufferView < 0 || values.bufferView < 0)
      Fail(Name(index, what) + ": sparse indices and values need buffer views");
    std::vector<uint32_t> at(sparse.count);
    ForEachElement(index, indices, index_size, what + " sparse indices",
                   [&](size_t i, const unsigned char* p) {
                     uint32_t v = 0;
                     if (index_size == 1) v = p[0];
                     if (index_size == 2) {
                       uint16_t v16;
                       std::memcpy(&v16, p, 2);
                       v = v16;
                     }
                     if (index_size == 4) std::memcpy(&v, p, 4);
                     if (v >= accessor.count || (i > 0 && v <= at[i - 1])) {
                       Fail(Name(index, what) + ": sparse index " + std::to_string(i) + " is " +
                            std::to_string(v) + ", expected increasing indices below " +
                            std::to_string(accessor.count));
                     }
                     at[i] = v;
                   });
    ForEachElement(index, values, element_size, what + " sparse values",
                   [&](size_t i, const unsigned char* p) { visit(at[i], p); });
  }

  void CheckType(int index, const tinygltf::Accessor& accessor, int components,
                 const std::string& what) const {
    const int expected = components == 1   ? TINYGLTF_TYPE_SCALAR
                         : components == 2 ? TINYGLTF_TYPE_VEC2
                                           : TINYGLTF_TYPE_VEC3;
    if (accessor.type != expected) {
      Fail(Name(index, what) + ": type " + std::to_string(accessor.type) + ", expected " +
           (components == 1   ? "SCALAR"
            : components == 2 ? "VEC2"
                              : "VEC3"));
    }
  }

  // Throws unless the accessor's elements lie inside its buffer view and buffer (or, without a
  // view, are few enough to be zeros in memory): checked before anything is reserved.
  void CheckRange(int index, const tinygltf::Accessor& accessor, size_t element_size,
                  const std::string& what) const {
    if (accessor.count == 0) return;
    if (accessor.bufferView < 0) {
      if (accessor.count > static_cast<size_t>(limits::kMaxMeshVertices)) {
        Fail(Name(index, what) + ": " + std::to_string(accessor.count) +
             " elements without a buffer view, more than the " +
             std::to_string(limits::kMaxMeshVertices) + " facies reads");
      }
      return;
    }
    ForEachElement(index, accessor, element_size, what, [](size_t, const unsigned char*) {});
  }

  template <typename Visit>
  void ForEachElement(int index, const tinygltf::Accessor& accessor, size_t element_size,
                      const std::string& what, Visit&& visit) const {
    if (accessor.count == 0 || accessor.bufferView < 0) return;  // no view: all zeros
    if (static_cast<size_t>(accessor.bufferView) >= model_.bufferViews.size()) {
      Fail(Name(index, what) + ": names buffer view " + std::to_string(accessor.bufferView) +
           ", but the file has " + std::to_string(model_.bufferViews.size()));
    }
    const tinygltf::BufferView& view = model_.bufferViews[accessor.bufferView];
    if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model_.buffers.size()) {
      Fail(Name(index, what) + ": its buffer view names a missing buffer");
    }
    const std::vector<unsigned char>& buffer = model_.buffers[view.buffer].data;
    const uint64_t stride = view.byteStride == 0 ? element_size : view.byteStride;
    if (stride < element_size) Fail(Name(index, what) + ": byteStride is smaller than an element");
    // Counts up to 2^64 and strides up to 2^8 cannot overflow once count is below the buffer.
    if (static_cast<uint64_t>(accessor.count) > buffer.size())
      Fail(Name(index, what) + ": " + std::to_string(accessor.count) +
           " elements run past the end of buffer view " + std::to_string(accessor.bufferView));
    const uint64_t last = static_cast<uint64_t>(accessor.byteOffset) +
                          stride * (static_cast<uint64_t>(accessor.count) - 1) + element_size;
    if (static_cast<uint64_t>(view.byteOffset) + view.byteLength > buffer.size()) {
      Fail(Name(index, what) + ": buffer view " + std::to_string(accessor.bufferView) +
           " runs past the end of its buffer (truncated file?)");
    }
    if (last > view.byteLength) {
      Fail(Name(index, what) + ": " + std::to_string(accessor.count) +
           " elements run past the end of buffer view " + std::to_string(accessor.bufferView));
    }
    const unsigned char* base = buffer.data() + view.byteOffset + accessor.byteOffset;
    for (size_t i = 0; i < accessor.count; ++i) visit(i, base + i * stride);
  }

  const tinygltf::Model& model_;
  std::string_view source_;
};

// glTF 2.0 (5.25): children name existing nodes, every node has one parent at most, and no
// node is its own ancestor.
void CheckNodeTree(const tinygltf::Model& model, const AccessorReader& reader) {
  const size_t n = model.nodes.size();
  std::vector<int> parent(n, -1);
  for (size_t i = 0; i < n; ++i) {
    for (const int child : model.nodes[i].children) {
      if (child < 0 || static_cast<size_t>(child) >= n) {
        reader.Fail("node " + std::to_string(i) + " names child " + std::to_string(child) +
                    ", but the file has " + std::to_string(n) + " nodes");
      }
      if (static_cast<size_t>(child) == i)
        reader.Fail("node " + std::to_string(i) + " is its own child");
      if (parent[child] >= 0) {
        reader.Fail("node " + std::to_string(child) + " has two parents (nodes " +
                    std::to_string(parent[child]) + " and " + std::to_string(i) + ")");
      }
      parent[child] = static_cast<int>(i);
    }
  }
  // With one parent each, a cycle is a walk up that meets itself. Each node is walked once:
  // 1 while on the current walk, 2 once known to reach a root.
  std::vector<uint8_t> state(n, 0);
  std::vector<int> walk;
  for (size_t i = 0; i < n; ++i) {
    walk.clear();
    int p = static_cast<int>(i);
    for (; p >= 0 && state[p] == 0; p = parent[p]) {
      state[p] = 1;
      walk.push_back(p);
    }
    if (p >= 0 && state[p] == 1) reader.Fail("node " + std::to_string(p) + " is its own ancestor");
    for (const int w : walk) state[w] = 2;
  }
}

json ParseExtras(const std::string& text, std::string_view source, const std::string& where) {
  if (text.empty()) return json::object();
  json extras = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (extras.is_discarded() || !extras.is_object()) {
    throw Error(std::string(source) + ": " + where + ".extras: expected a JSON object");
  }
  return extras;
}

Material FromGltf(const tinygltf::Material& m, std::string_view source) {
  Material out;
  out.name = m.name;
  const std::vector<double>& color = m.pbrMetallicRoughness.baseColorFactor;
  if (color.size() == 4) {
    out.diffuse = Vec3f(static_cast<float>(color[0]), static_cast<float>(color[1]),
                        static_cast<float>(color[2]));
    out.opacity = static_cast<float>(color[3]);
  }
  const double roughness = std::max(m.pbrMetallicRoughness.roughnessFactor, 1e-3);
  out.shininess = static_cast<float>(2.0 / (roughness * roughness) - 2.0);
  const json extras = ParseExtras(m.extras_json_string, source, "material '" + m.name + "'");
  if (const auto it = extras.find("facies"); it != extras.end() && it->is_object()) {
    const json& specular = it->value("specular", json());
    if (specular.is_array() && specular.size() == 3 && specular[0].is_number() &&
        specular[1].is_number() && specular[2].is_number()) {
      out.specular =
          Vec3f(specular[0].get<float>(), specular[1].get<float>(), specular[2].get<float>());
    }
    if (it->contains("shininess") && (*it)["shininess"].is_number()) {
      out.shininess = (*it)["shininess"].get<float>();
    }
  }
  return out;
}

// One distinct set of vertex attributes (a POSITION accessor and its companions).
struct VertexSet {
  int position_accessor = -1;
  size_t first = 0;  // index of its first vertex in the file's vertex list
  size_t count = 0;
  std::vector<std::vector<int>> target_accessors;  // per target: the accessors read into it
};

// Bit for bit on purpose: -0 and 0 (or two NaNs) are not the same stored value.
bool BitEqual3(const float* a, const float* b) {
  // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison)
  return std::memcmp(a, b, 3 * sizeof(float)) == 0;
}

}  // namespace

void WriteGltf(const GltfScene& scene, const fs::path& path, const GltfWriteOptions& options) {
  const Mesh& mesh = scene.mesh;
  const std::string where = path.string();
  mesh.Validate(where);
  const bool binary = path.extension() != ".gltf";
  const int num_vertices = mesh.NumVertices();
  const UvLayout layout = mesh.uv_layout();

  // glTF vertices: one per (mesh vertex, UV row) pair in use, ordered by mesh vertex, so that
  // files without our _VERTEX_ID still list the vertices in nearly the mesh's order. Vertices
  // no face uses are kept too.
  std::vector<std::pair<int32_t, int32_t>> keys;  // (vertex, uv row or -1)
  std::vector<int32_t> gltf_of_corner(mesh.NumCorners());
  if (layout == UvLayout::kPerCorner) {
    keys.reserve(mesh.NumCorners() + num_vertices);
    for (int c = 0; c < mesh.NumCorners(); ++c)
      keys.emplace_back(mesh.corner_vertices[c], mesh.corner_uvs[c]);
    std::vector<bool> used(num_vertices, false);
    for (int32_t v : mesh.corner_vertices) used[v] = true;
    for (int v = 0; v < num_vertices; ++v) {
      if (!used[v]) keys.emplace_back(v, -1);
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    for (int c = 0; c < mesh.NumCorners(); ++c) {
      const auto key = std::make_pair(mesh.corner_vertices[c], mesh.corner_uvs[c]);
      gltf_of_corner[c] =
          static_cast<int32_t>(std::lower_bound(keys.begin(), keys.end(), key) - keys.begin());
    }
  } else {
    for (int v = 0; v < num_vertices; ++v) keys.emplace_back(v, v);
    gltf_of_corner = mesh.corner_vertices;
  }
  const size_t count = keys.size();
  if (count > static_cast<size_t>(limits::kMaxMeshVertices)) {
    throw Error(path.string() + ": " + std::to_string(count) + " glTF vertices, more than the " +
                std::to_string(limits::kMaxMeshVertices) +
                " facies writes (vertex ids are exact floats below 2^24)");
  }

  const TriangulatedMesh triangulated = Triangulate(mesh);
  const Positions normals = ComputeVertexNormals(mesh.positions, triangulated.triangles);
  std::vector<float> positions(count * 3), normal_values(count * 3), uvs, exact_uvs;
  std::vector<float> vertex_ids(count);
  bool flip_is_exact = true;
  if (layout != UvLayout::kNone) uvs.resize(count * 2);
  for (size_t g = 0; g < count; ++g) {
    const auto [vertex, uv_row] = keys[g];
    vertex_ids[g] = static_cast<float>(vertex);
    for (int i = 0; i < 3; ++i) {
      positions[3 * g + i] = mesh.positions(vertex, i);
      normal_values[3 * g + i] = normals(vertex, i);
    }
    if (layout != UvLayout::kNone) {
      const float u = uv_row >= 0 ? mesh.uvs(uv_row, 0) : 0.0f;
      const float v = uv_row >= 0 ? mesh.uvs(uv_row, 1) : 0.0f;
      uvs[2 * g] = u;
      uvs[2 * g + 1] = FlipV(v);  // glTF's v runs down from the top of the texture
      flip_is_exact = flip_is_exact && FlipV(FlipV(v)) == v;
    }
  }

  // Quantized displacements count steps of a power of two; the base positions are stored in
  // the same units (divided exactly by the step) and the node scales them back (KHR_mesh_
  // quantization: "deltas are quantized using the same transform as the base positions").
  const double step = options.quantize_morph_targets ? internal::QuantizationStep(mesh) : 0.0;
  if (step > 0) {
    for (float& p : positions) p = static_cast<float>(p / step);
  }

  internal::GltfModelBuilder builder;
  tinygltf::Model& model = builder.model();
  model.asset.version = "2.0";
  model.asset.generator = "facies";
  if (step > 0) {
    model.extensionsUsed.push_back("KHR_mesh_quantization");
    model.extensionsRequired.push_back("KHR_mesh_quantization");
  }
  std::map<std::string, int> attributes;
  attributes["POSITION"] = builder.AddFloats(positions, 3, true, TINYGLTF_TARGET_ARRAY_BUFFER);
  attributes["NORMAL"] = builder.AddFloats(normal_values, 3, false, TINYGLTF_TARGET_ARRAY_BUFFER);
  if (layout != UvLayout::kNone) {
    attributes["TEXCOORD_0"] = builder.AddFloats(uvs, 2, false, TINYGLTF_TARGET_ARRAY_BUFFER);
    if (!flip_is_exact) {
      exact_uvs = uvs;
      for (size_t g = 0; g < count; ++g) {
        exact_uvs[2 * g + 1] = keys[g].second >= 0 ? mesh.uvs(keys[g].second, 1) : 0.0f;
      }
      attributes[kExactUvAttribute] =
          builder.AddFloats(exact_uvs, 2, false, TINYGLTF_TARGET_ARRAY_BUFFER);
    }
  }
  // A FLOAT attribute (the spec allows no UNSIGNED_INT vertex attribute), exact below 2^24.
  attributes[kVertexIdAttribute] =
      builder.AddFloats(vertex_ids, 1, false, TINYGLTF_TARGET_ARRAY_BUFFER);

  tinygltf::Value::Array target_names;
  for (const MorphTarget& target : mesh.morph_targets) target_names.emplace_back(target.name);

  for (const Material& m : mesh.materials) {
    tinygltf::Material material = ToGltf(m);
    if (!m.diffuse_map.empty()) {
      // The texture stays a file beside the glTF (its URI, relative to the glTF's folder).
      tinygltf::Image image;
      image.uri = m.diffuse_map;
      image.mimeType = "image/png";
      model.images.push_back(image);
      if (model.samplers.empty()) {
        tinygltf::Sampler sampler;
        sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
        sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
        model.samplers.push_back(sampler);
      }
      tinygltf::Texture texture;
      texture.source = static_cast<int>(model.images.size()) - 1;
      texture.sampler = 0;
      model.textures.push_back(texture);
      material.pbrMetallicRoughness.baseColorTexture.index =
          static_cast<int>(model.textures.size()) - 1;
    }
    model.materials.push_back(material);
  }

  // One primitive per run of faces with one material keeps the faces in order.
  const int num_faces = mesh.NumFaces();
  if (num_faces == 0) throw Error(where + ": glTF needs at least one face");
  std::vector<std::vector<uint32_t>> primitive_indices;
  std::vector<int> primitive_materials;
  std::vector<std::vector<bool>> uses;  // per primitive: which glTF vertices it draws
  for (int f = 0; f < num_faces;) {
    const int material = mesh.face_materials.empty() ? -1 : mesh.face_materials[f];
    std::vector<uint32_t>& indices = primitive_indices.emplace_back();
    std::vector<bool>& used = uses.emplace_back(count, false);
    for (; f < num_faces && (mesh.face_materials.empty() ? -1 : mesh.face_materials[f]) == material;
         ++f) {
      const int first = mesh.face_offsets[f];
      for (int i = 1; i + 1 < mesh.FaceSize(f); ++i) {
        indices.push_back(gltf_of_corner[first]);
        indices.push_back(gltf_of_corner[first + i]);
        indices.push_back(gltf_of_corner[first + i + 1]);
      }
    }
    for (const uint32_t g : indices) used[g] = true;
    primitive_materials.push_back(material);
  }
  std::vector<int32_t> vertex_of(count);
  for (size_t g = 0; g < count; ++g) vertex_of[g] = keys[g].first;
  const std::vector<std::vector<std::map<std::string, int>>> targets =
      internal::AddMorphTargets(mesh, vertex_of, uses, step, &builder);

  tinygltf::Mesh gltf_mesh;
  gltf_mesh.name = "facies_mesh";
  for (size_t p = 0; p < primitive_indices.size(); ++p) {
    tinygltf::Primitive primitive;
    primitive.attributes = attributes;
    // 16-bit indices when they fit (the built-in head's 28,911 vertices do): half the bytes.
    // glTF forbids the type's largest value, which APIs read as a primitive restart.
    if (count < 0xFFFF) {
      const std::vector<uint16_t> shorts(primitive_indices[p].begin(), primitive_indices[p].end());
      primitive.indices = builder.AddScalars(shorts, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                             TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    } else {
      primitive.indices =
          builder.AddScalars(primitive_indices[p], TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                             TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    }
    primitive.material = primitive_materials[p];
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    primitive.targets = targets[p];
    gltf_mesh.primitives.push_back(std::move(primitive));
  }

  json record = internal::MetadataToJson(mesh, false);
  if (step > 0) record["quantizationStep"] = step;  // mesh units per stored unit
  bool all_triangles = true;
  int max_face = 0;
  for (int f = 0; f < num_faces; ++f) {
    all_triangles = all_triangles && mesh.FaceSize(f) == 3;
    max_face = std::max(max_face, mesh.FaceSize(f));
  }
  if (!all_triangles) {
    // The polygons as authored: each face's corner count, in order; its triangles are the
    // fan that the primitives list (see Triangulate).
    if (max_face <= 255) {
      std::vector<uint8_t> sizes(num_faces);
      for (int f = 0; f < num_faces; ++f) sizes[f] = static_cast<uint8_t>(mesh.FaceSize(f));
      record["faceSizes"] = builder.AddScalars(sizes, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, 0);
    } else {
      std::vector<uint32_t> sizes(num_faces);
      for (int f = 0; f < num_faces; ++f) sizes[f] = static_cast<uint32_t>(mesh.FaceSize(f));
      record["faceSizes"] = builder.AddScalars(sizes, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, 0);
    }
  }
  tinygltf::Value::Object extras;
  if (!target_names.empty()) {
    extras["targetNames"] = tinygltf::Value(std::move(target_names));
    gltf_mesh.weights.assign(mesh.morph_targets.size(), 0.0);
  }
  extras["facies"] = ToValue(record);
  gltf_mesh.extras = tinygltf::Value(std::move(extras));
  model.meshes.push_back(std::move(gltf_mesh));

  tinygltf::Node node;
  node.name = "facies_mesh";
  node.mesh = 0;
  const double node_scale =
      (mesh.meters_per_unit > 0 ? mesh.meters_per_unit : 1.0) * (step > 0 ? step : 1.0);
  if (node_scale != 1.0) node.scale.assign(3, node_scale);
  model.nodes.push_back(node);
  tinygltf::Scene gltf_scene;
  gltf_scene.nodes.push_back(0);
  model.scenes.push_back(gltf_scene);
  model.defaultScene = 0;

  for (size_t a = 0; a < scene.animations.size(); ++a) {
    AddAnimation(scene.animations[a], static_cast<int>(mesh.morph_targets.size()),
                 where + ": animation " + std::to_string(a), &builder);
  }
  model.buffers[0].data.resize((model.buffers[0].data.size() + 3) / 4 * 4, 0);
  WriteFileAtomically(path, Serialize(&model, binary));
}

void WriteGltf(const Mesh& mesh, const fs::path& path, const GltfWriteOptions& options) {
  WriteGltf(GltfScene{mesh, {}}, path, options);
}

GltfScene ReadGltfFromMemory(std::string_view bytes, std::string_view source,
                             const fs::path& base_dir) {
  if (bytes.empty()) throw Error(std::string(source) + ": the file is empty");
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetStoreOriginalJSONForExtrasAndExtensions(true);
  // Textures are not needed to read a mesh; skipping them also keeps image decoders away
  // from untrusted bytes.
  loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int,
                           const unsigned char*, int, void*) { return true; },
                        nullptr);
  std::string err, warn;
  const bool is_binary = bytes.size() >= 4 && bytes.substr(0, 4) == "glTF";
  if (bytes.size() > UINT32_MAX) throw Error(std::string(source) + ": the file is too large");
  if (is_binary) {
    uint32_t version = 0;
    if (bytes.size() >= 8) std::memcpy(&version, bytes.data() + 4, 4);
    if (version != 2) {
      throw Error(std::string(source) + ": GLB version " + std::to_string(version) +
                  " in the header, expected 2 (glTF 2.0)");
    }
    // The JSON chunk (glTF 2.0, 4.4.3): its length, then "JSON", then the text.
    uint32_t length = 0;
    if (bytes.size() >= 20) std::memcpy(&length, bytes.data() + 12, 4);
    if (bytes.size() > 20) CheckJsonNesting(bytes.substr(20, length), source);
  } else {
    CheckJsonNesting(bytes, source);  // tinygltf converts extras to values recursively
  }
  const bool ok =
      is_binary
          ? loader.LoadBinaryFromMemory(&model, &err, &warn,
                                        reinterpret_cast<const unsigned char*>(bytes.data()),
                                        static_cast<unsigned int>(bytes.size()), base_dir.string())
          : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(),
                                       static_cast<unsigned int>(bytes.size()), base_dir.string());
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == '.')) err.pop_back();
    // tinygltf passes on the JSON parser's text, which can quote kilobytes of the file.
    throw Error(std::string(source) +
                ": not a valid glTF file: " + (err.empty() ? "unknown error" : Excerpt(err, 160)));
  }
  const AccessorReader reader(model, source);
  if (model.asset.version != "2.0") {
    reader.Fail("asset.version is '" + Excerpt(model.asset.version, 12) + "', expected '2.0'");
  }
  CheckNodeTree(model, reader);
  if (model.meshes.empty()) reader.Fail("the file has no mesh");
  if (model.meshes.size() > 1) {
    reader.Fail("the file has " + std::to_string(model.meshes.size()) +
                " meshes; facies reads files with one mesh (join them first)");
  }
  const tinygltf::Mesh& gltf_mesh = model.meshes[0];
  const json mesh_extras = ParseExtras(gltf_mesh.extras_json_string, source, "mesh 0");
  const json record = mesh_extras.contains("facies") ? mesh_extras["facies"] : json();

  // Gather the vertex sets and triangles of every primitive.
  std::vector<VertexSet> sets;
  std::vector<float> positions, uvs;
  std::vector<uint32_t> ids;
  std::vector<std::vector<float>> target_deltas;
  std::vector<uint32_t> triangles;  // file vertex indices, 3 per triangle
  std::vector<int32_t> triangle_materials;
  bool has_uvs = true, has_ids = true;
  size_t num_targets = gltf_mesh.primitives.empty() ? 0 : gltf_mesh.primitives[0].targets.size();
  target_deltas.resize(num_targets);
  for (size_t p = 0; p < gltf_mesh.primitives.size(); ++p) {
    const tinygltf::Primitive& primitive = gltf_mesh.primitives[p];
    const std::string where = "primitive " + std::to_string(p);
    if (primitive.mode != TINYGLTF_MODE_TRIANGLES && primitive.mode != -1) {
      reader.Fail(where + ": mode " + std::to_string(primitive.mode) +
                  " is not supported (expected 4, triangles)");
    }
    const auto position = primitive.attributes.find("POSITION");
    if (position == primitive.attributes.end()) reader.Fail(where + ": no POSITION attribute");
    if (primitive.targets.size() != num_targets) {
      reader.Fail(where + ": has " + std::to_string(primitive.targets.size()) +
                  " morph targets, primitive 0 has " + std::to_string(num_targets));
    }
    auto set = std::find_if(sets.begin(), sets.end(), [&](const VertexSet& s) {
      return s.position_accessor == position->second;
    });
    if (set == sets.end()) {
      VertexSet added;
      added.position_accessor = position->second;
      added.first = positions.size() / 3;
      const std::vector<float> p3 = reader.Floats(position->second, 3, where + " POSITION");
      added.count = p3.size() / 3;
      for (size_t i = 0; i < p3.size(); ++i) {
        if (!std::isfinite(p3[i])) {
          reader.Fail("accessor " + std::to_string(position->second) + " (" + where +
                      " POSITION): vertex " + std::to_string(i / 3) +
                      " has a non-finite coordinate");
        }
      }
      positions.insert(positions.end(), p3.begin(), p3.end());
      auto attribute = [&](const char* name) {
        const auto it = primitive.attributes.find(name);
        return it == primitive.attributes.end() ? -1 : it->second;
      };
      auto check_count = [&](int accessor, size_t n, const std::string& what) {
        if (n != added.count) {
          reader.Fail("accessor " + std::to_string(accessor) + " (" + what + ") has " +
                      std::to_string(n) + " elements, but the primitive has " +
                      std::to_string(added.count) + " vertices");
        }
      };
      const int exact_uv = attribute(kExactUvAttribute), uv = attribute("TEXCOORD_0");
      if (exact_uv >= 0 || uv >= 0) {
        std::vector<float> t2 =
            reader.Floats(exact_uv >= 0 ? exact_uv : uv, 2, where + " TEXCOORD_0");
        check_count(exact_uv >= 0 ? exact_uv : uv, t2.size() / 2, where + " TEXCOORD_0");
        if (exact_uv < 0) {
          for (size_t i = 1; i < t2.size(); i += 2) t2[i] = FlipV(t2[i]);
        }
        uvs.insert(uvs.end(), t2.begin(), t2.end());
      } else {
        has_uvs = false;
      }
      if (const int id = attribute(kVertexIdAttribute); id >= 0) {
        const std::vector<uint32_t> i1 = reader.Ids(id, where + " " + kVertexIdAttribute);
        check_count(id, i1.size(), where + " " + kVertexIdAttribute);
        ids.insert(ids.end(), i1.begin(), i1.end());
      } else {
        has_ids = false;
      }
      added.target_accessors.resize(num_targets);
      for (size_t t = 0; t < num_targets; ++t) {
        target_deltas[t].resize(target_deltas[t].size() + 3 * added.count, 0.0f);
      }
      sets.push_back(added);
      set = sets.end() - 1;
    }
    // Primitives that share vertices may each carry a target's displacements (facies gives the
    // ones a target does not move the all-zero accessor): a vertex takes the first non-zero.
    for (size_t t = 0; t < num_targets; ++t) {
      const auto it = primitive.targets[t].find("POSITION");
      if (it == primitive.targets[t].end()) continue;
      std::vector<int>& done = set->target_accessors[t];
      if (std::find(done.begin(), done.end(), it->second) != done.end()) continue;
      done.push_back(it->second);
      const std::string what = where + " morph target " + std::to_string(t) + " POSITION";
      const std::vector<float> d3 = reader.Floats(it->second, 3, what, /*quantized=*/true);
      if (d3.size() / 3 != set->count) {
        reader.Fail("accessor " + std::to_string(it->second) + " (" + what + ") has " +
                    std::to_string(d3.size() / 3) + " elements, but the primitive has " +
                    std::to_string(set->count) + " vertices");
      }
      float* into = &target_deltas[t][3 * set->first];
      for (size_t v = 0; v < set->count; ++v) {
        float* d = into + 3 * v;
        if (d[0] == 0.0f && d[1] == 0.0f && d[2] == 0.0f) std::copy_n(&d3[3 * v], 3, d);
      }
    }
    std::vector<uint32_t> indices;
    if (primitive.indices >= 0) {
      indices = reader.Uints(primitive.indices, where + " indices");
    } else {
      indices.resize(set->count);
      for (size_t i = 0; i < set->count; ++i) indices[i] = static_cast<uint32_t>(i);
    }
    if (indices.size() % 3 != 0) {
      reader.Fail(where + ": " + std::to_string(indices.size()) +
                  " indices is not a whole number of triangles");
    }
    for (uint32_t index : indices) {
      if (index >= set->count) {
        reader.Fail(where + ": index " + std::to_string(index) +
                    " is out of range (the primitive has " + std::to_string(set->count) +
                    " vertices)");
      }
      triangles.push_back(static_cast<uint32_t>(set->first + index));
    }
    if (primitive.material >= static_cast<int>(model.materials.size())) {
      reader.Fail(where + ": names material " + std::to_string(primitive.material) +
                  ", but the file has " + std::to_string(model.materials.size()));
    }
    triangle_materials.insert(triangle_materials.end(), indices.size() / 3, primitive.material);
  }
  if (sets.empty()) reader.Fail("mesh 0 has no primitives");
  const size_t num_file_vertices = positions.size() / 3;

  GltfScene scene;
  Mesh& mesh = scene.mesh;
  // Mesh vertex of each file vertex.
  std::vector<int32_t> vertex_of(num_file_vertices);
  if (has_ids) {
    uint32_t max_id = 0;
    for (uint32_t id : ids) max_id = std::max(max_id, id);
    if (max_id >= num_file_vertices) {
      reader.Fail(std::string(kVertexIdAttribute) + " " + std::to_string(max_id) +
                  " is out of range (the file has " + std::to_string(num_file_vertices) +
                  " vertices)");
    }
    mesh.positions.resize(max_id + 1, 3);
    std::vector<int64_t> first_of(max_id + 1, -1);
    for (size_t g = 0; g < num_file_vertices; ++g) {
      const uint32_t id = ids[g];
      vertex_of[g] = static_cast<int32_t>(id);
      if (first_of[id] < 0) {
        first_of[id] = static_cast<int64_t>(g);
        for (int i = 0; i < 3; ++i) mesh.positions(id, i) = positions[3 * g + i];
      } else if (!BitEqual3(&positions[3 * g], &positions[3 * first_of[id]])) {
        reader.Fail("glTF vertices " + std::to_string(first_of[id]) + " and " + std::to_string(g) +
                    " share " + kVertexIdAttribute + " " + std::to_string(id) +
                    " but not their position");
      }
    }
    for (uint32_t id = 0; id <= max_id; ++id) {
      if (first_of[id] < 0) {
        reader.Fail(std::string(kVertexIdAttribute) + " skips vertex " + std::to_string(id));
      }
    }
  } else {
    mesh.positions = Eigen::Map<const Positions>(positions.data(), num_file_vertices, 3);
    for (size_t g = 0; g < num_file_vertices; ++g) vertex_of[g] = static_cast<int32_t>(g);
  }
  if (has_uvs) mesh.uvs = Eigen::Map<const Uvs>(uvs.data(), num_file_vertices, 2);

  // Faces: triangles, or the authored polygons when the file records their sizes.
  const size_t num_triangles = triangles.size() / 3;
  std::vector<uint32_t> face_sizes;
  if (record.is_object() && record.contains("faceSizes")) {
    if (!record["faceSizes"].is_number_integer())
      reader.Fail("mesh.extras.facies.faceSizes: expected an accessor index");
    face_sizes = reader.Uints(record["faceSizes"].get<int>(), "face sizes");
  } else {
    face_sizes.assign(num_triangles, 3);
  }
  std::vector<uint32_t> face_corners;  // file vertices, per corner
  size_t t = 0;
  for (size_t f = 0; f < face_sizes.size(); ++f) {
    const uint32_t size = face_sizes[f];
    if (size < 3 || t + (size - 2) > num_triangles) {
      reader.Fail("face sizes do not match the triangles (face " + std::to_string(f) + ")");
    }
    const uint32_t* first = &triangles[3 * t];
    face_corners.insert(face_corners.end(), first, first + 3);
    for (uint32_t k = 1; k + 2 < size; ++k) {
      const uint32_t* next = &triangles[3 * (t + k)];
      if (next[0] != first[0] || next[1] != face_corners.back() ||
          triangle_materials[t + k] != triangle_materials[t]) {
        reader.Fail("face sizes do not match the triangles (face " + std::to_string(f) +
                    " is not a fan)");
      }
      face_corners.push_back(next[2]);
    }
    mesh.face_materials.push_back(triangle_materials[t]);
    t += size - 2;
    mesh.face_offsets.push_back(static_cast<int32_t>(face_corners.size()));
  }
  if (t != num_triangles) reader.Fail("face sizes do not cover all the triangles");
  mesh.corner_vertices.reserve(face_corners.size());
  for (uint32_t g : face_corners) mesh.corner_vertices.push_back(vertex_of[g]);
  bool identity_ids = has_ids && num_file_vertices == static_cast<size_t>(mesh.NumVertices());
  for (size_t g = 0; identity_ids && g < num_file_vertices; ++g) identity_ids = ids[g] == g;
  if (has_uvs && has_ids && !identity_ids) {
    mesh.corner_uvs.assign(face_corners.begin(), face_corners.end());
  } else if (!has_uvs) {
    mesh.uvs.resize(0, 2);
  }

  for (const tinygltf::Material& m : model.materials) {
    mesh.materials.push_back(FromGltf(m, source));
    const int texture = m.pbrMetallicRoughness.baseColorTexture.index;
    if (texture >= 0 && texture < static_cast<int>(model.textures.size())) {
      const int image = model.textures[texture].source;
      if (image >= 0 && image < static_cast<int>(model.images.size()))
        mesh.materials.back().diffuse_map = model.images[image].uri;
    }
  }
  if (std::all_of(mesh.face_materials.begin(), mesh.face_materials.end(),
                  [](int m) { return m < 0; })) {
    mesh.face_materials.clear();
  }

  std::vector<std::string> names;
  if (const auto it = mesh_extras.find("targetNames"); it != mesh_extras.end() && it->is_array()) {
    for (const json& name : *it) names.push_back(name.is_string() ? name.get<std::string>() : "");
  }
  for (size_t target = 0; target < num_targets; ++target) {
    MorphTarget out;
    out.name = target < names.size() && !names[target].empty() ? names[target]
                                                               : "target_" + std::to_string(target);
    out.deltas.resize(mesh.NumVertices(), 3);
    for (size_t g = 0; g < num_file_vertices; ++g) {
      for (int i = 0; i < 3; ++i) out.deltas(vertex_of[g], i) = target_deltas[target][3 * g + i];
    }
    mesh.morph_targets.push_back(std::move(out));
  }

  // The node that shows the mesh gives its units (glTF's unit is the metre).
  int mesh_node = -1;
  for (size_t n = 0; n < model.nodes.size(); ++n) {
    if (model.nodes[n].mesh == 0) {
      mesh_node = static_cast<int>(n);
      break;
    }
  }
  mesh.meters_per_unit = 1.0;
  if (mesh_node >= 0) {
    const std::vector<double>& scale = model.nodes[mesh_node].scale;
    if (scale.size() == 3 && scale[0] == scale[1] && scale[1] == scale[2] && scale[0] > 0) {
      mesh.meters_per_unit = scale[0];
    }
  }
  if (record.is_object() && record.contains("quantizationStep")) {
    // facies' quantized files store positions and displacements in steps (gltf_morph_targets.h):
    // back to the mesh's units (exact: the step is a power of two).
    const json& step = record["quantizationStep"];
    if (!step.is_number() || !(step.get<double>() > 0) || !std::isfinite(step.get<double>()))
      reader.Fail("mesh.extras.facies.quantizationStep: expected a positive number");
    const auto scale = static_cast<float>(step.get<double>());
    mesh.positions *= scale;
    for (MorphTarget& target : mesh.morph_targets) target.deltas *= scale;
  }
  if (record.is_object()) internal::ApplyMetadata(record, source, &mesh);

  for (size_t a = 0; a < model.animations.size(); ++a) {
    const tinygltf::Animation& animation = model.animations[a];
    for (const tinygltf::AnimationChannel& channel : animation.channels) {
      if (channel.target_path != "weights" || channel.target_node != mesh_node) continue;
      const std::string where = "animation " + std::to_string(a);
      if (channel.sampler < 0 ||
          static_cast<size_t>(channel.sampler) >= animation.samplers.size()) {
        reader.Fail(where + ": a channel names a missing sampler");
      }
      const tinygltf::AnimationSampler& sampler = animation.samplers[channel.sampler];
      MorphAnimation out;
      out.name = animation.name;
      try {
        out.interpolation = InterpolationFromString(
            sampler.interpolation.empty() ? "LINEAR" : sampler.interpolation);
      } catch (const Error& e) {
        reader.Fail(where + ": " + e.what());
      }
      out.times = reader.Floats(sampler.input, 1, where + " times");
      for (size_t k = 1; k < out.times.size(); ++k) {
        if (!(out.times[k] > out.times[k - 1]))
          reader.Fail(where + ": key times must increase (key " + std::to_string(k) + ")");
      }
      const std::vector<float> values = reader.Floats(sampler.output, 1, where + " weights");
      const bool cubic = out.interpolation == Interpolation::kCubicSpline;
      const size_t keys = out.times.size(), per_key = num_targets * (cubic ? 3 : 1);
      if (values.size() != keys * per_key) {
        reader.Fail("accessor " + std::to_string(sampler.output) + " (" + where + " weights) has " +
                    std::to_string(values.size()) + " values, expected " +
                    std::to_string(keys * per_key) + " (" + std::to_string(keys) + " keys by " +
                    std::to_string(num_targets) + " morph targets" + (cubic ? " by 3" : "") + ")");
      }
      out.weights.resize(keys, num_targets);
      if (cubic) {
        out.in_tangents.resize(keys, num_targets);
        out.out_tangents.resize(keys, num_targets);
      }
      for (size_t k = 0; k < keys; ++k) {
        for (size_t target = 0; target < num_targets; ++target) {
          const float* key = &values[k * per_key];
          if (cubic) {
            out.in_tangents(k, target) = key[target];
            out.weights(k, target) = key[num_targets + target];
            out.out_tangents(k, target) = key[2 * num_targets + target];
          } else {
            out.weights(k, target) = key[target];
          }
        }
      }
      scene.animations.push_back(std::move(out));
      break;
    }
  }
  mesh.Validate(source);
  return scene;
}

GltfScene ReadGltf(const fs::path& path) {
  const std::string bytes = ReadFileToString(path);
  return ReadGltfFromMemory(bytes, path.string(),
                            path.has_parent_path() ? path.parent_path() : fs::path("."));
}

}  // namespace facies
