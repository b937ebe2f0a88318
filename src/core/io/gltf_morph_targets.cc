#include "io/gltf_morph_targets.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "facies/core/check.h"

namespace facies::internal {
namespace {

constexpr float kShortMax = 32767.0f;

// The smallest unsigned type that holds every index below `count` (sparse indices may be
// UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT).
int IndexComponentType(size_t count) {
  if (count <= 0x100) return TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  if (count <= 0x10000) return TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  return TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
}

size_t ComponentSize(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    default:
      return 4;
  }
}

size_t PaddedTo4(size_t bytes) { return (bytes + 3) / 4 * 4; }

// Appends the moved vertices' indices in the given component type as a buffer view.
int AddIndices(const std::vector<uint32_t>& moved, int component_type, GltfModelBuilder* builder) {
  const size_t size = ComponentSize(component_type);
  std::vector<unsigned char> bytes(moved.size() * size);
  for (size_t i = 0; i < moved.size(); ++i) {
    const uint32_t index = moved[i];
    if (size == 1) bytes[i] = static_cast<unsigned char>(index);
    if (size == 2) {
      const auto v = static_cast<uint16_t>(index);
      std::memcpy(&bytes[2 * i], &v, 2);
    }
    if (size == 4) std::memcpy(&bytes[4 * i], &index, 4);
  }
  return builder->AddView(bytes.data(), bytes.size(), 0);
}

// The displacements of the given glTF vertices (all, or the moved ones), 3 per vertex, as
// floats or SHORTs; `stride` is 12 or 6 (packed) or 8 (a quantized vertex attribute, which
// must be 4-byte aligned).
std::vector<unsigned char> Values(const std::vector<float>& deltas,
                                  const std::vector<uint32_t>* moved, bool quantized,
                                  size_t stride) {
  const size_t n = moved ? moved->size() : deltas.size() / 3;
  std::vector<unsigned char> bytes(n * stride, 0);
  for (size_t i = 0; i < n; ++i) {
    const size_t g = moved ? (*moved)[i] : i;
    for (int c = 0; c < 3; ++c) {
      const float v = deltas[3 * g + c];
      if (quantized) {
        const auto s = static_cast<int16_t>(v);
        std::memcpy(&bytes[i * stride + 2 * c], &s, 2);
      } else {
        std::memcpy(&bytes[i * stride + 4 * c], &v, 4);
      }
    }
  }
  return bytes;
}

}  // namespace

double QuantizationStep(const Mesh& mesh) {
  float max_abs = 0.0f;
  for (const MorphTarget& target : mesh.morph_targets) {
    if (target.deltas.size() > 0) max_abs = std::max(max_abs, target.deltas.cwiseAbs().maxCoeff());
  }
  if (!(max_abs > 0.0f) || !std::isfinite(max_abs)) return 0.0;
  int exponent = 0;
  std::frexp(static_cast<double>(max_abs) / kShortMax, &exponent);  // 2^(e-1) <= x < 2^e
  double step = std::ldexp(1.0, exponent);
  // The smallest such power: halve while the largest displacement still fits.
  while (max_abs <= kShortMax * (step / 2)) step /= 2;
  return step;
}

std::vector<std::vector<std::map<std::string, int>>> AddMorphTargets(
    const Mesh& mesh, const std::vector<int32_t>& vertex_of,
    const std::vector<std::vector<bool>>& uses, double step, GltfModelBuilder* builder) {
  const size_t count = vertex_of.size();
  const bool quantized = step > 0;
  const size_t num_targets = mesh.morph_targets.size();
  std::vector<std::vector<std::map<std::string, int>>> out(
      uses.size(), std::vector<std::map<std::string, int>>(num_targets));
  if (num_targets == 0) return out;
  FACIES_CHECK(!uses.empty());

  // One all-zero accessor (no buffer view: no bytes) serves every target on every primitive
  // it does not move.
  int zero = -1;
  auto zero_accessor = [&] {
    if (zero < 0) {
      tinygltf::Accessor accessor;
      accessor.bufferView = -1;
      accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
      accessor.type = TINYGLTF_TYPE_VEC3;
      accessor.count = count;
      accessor.minValues.assign(3, 0.0);
      accessor.maxValues.assign(3, 0.0);
      zero = builder->Add(std::move(accessor));
    }
    return zero;
  };

  std::vector<float> deltas(count * 3);
  std::vector<uint32_t> moved;
  for (size_t t = 0; t < num_targets; ++t) {
    const Positions& target = mesh.morph_targets[t].deltas;
    // The file's values: the displacement, or its whole number of quantization steps (a vertex
    // that moves less than half a step is still).
    moved.clear();
    tinygltf::Accessor accessor;
    accessor.type = TINYGLTF_TYPE_VEC3;
    accessor.count = count;
    accessor.componentType =
        quantized ? TINYGLTF_COMPONENT_TYPE_SHORT : TINYGLTF_COMPONENT_TYPE_FLOAT;
    accessor.minValues.assign(3, INFINITY);
    accessor.maxValues.assign(3, -INFINITY);
    for (size_t g = 0; g < count; ++g) {
      bool moves = false;
      for (int c = 0; c < 3; ++c) {
        float v = target(vertex_of[g], c);
        if (quantized) {
          v = std::clamp(std::round(static_cast<float>(v / step)), -kShortMax, kShortMax);
        }
        deltas[3 * g + c] = v;
        moves = moves || v != 0.0f;
      }
      if (!moves) continue;
      moved.push_back(static_cast<uint32_t>(g));
      for (int c = 0; c < 3; ++c) {
        accessor.minValues[c] = std::min<double>(accessor.minValues[c], deltas[3 * g + c]);
        accessor.maxValues[c] = std::max<double>(accessor.maxValues[c], deltas[3 * g + c]);
      }
    }

    int index = -1;
    if (moved.empty()) {
      index = zero_accessor();
    } else {
      if (moved.size() < count) {  // the still vertices' zeros are values too (min and max)
        for (int c = 0; c < 3; ++c) {
          accessor.minValues[c] = std::min(accessor.minValues[c], 0.0);
          accessor.maxValues[c] = std::max(accessor.maxValues[c], 0.0);
        }
      }
      const int index_type = IndexComponentType(count);
      const size_t packed = quantized ? 6 : 12, dense_stride = quantized ? 8 : 12;
      const size_t sparse_bytes =
          PaddedTo4(moved.size() * ComponentSize(index_type)) + moved.size() * packed;
      if (sparse_bytes < count * dense_stride) {
        accessor.bufferView = -1;  // zeros, with the moved vertices substituted
        accessor.sparse.isSparse = true;
        accessor.sparse.count = static_cast<int>(moved.size());
        accessor.sparse.indices.bufferView = AddIndices(moved, index_type, builder);
        accessor.sparse.indices.byteOffset = 0;
        accessor.sparse.indices.componentType = index_type;
        const std::vector<unsigned char> values = Values(deltas, &moved, quantized, packed);
        accessor.sparse.values.bufferView = builder->AddView(values.data(), values.size(), 0);
        accessor.sparse.values.byteOffset = 0;
      } else {
        const std::vector<unsigned char> values = Values(deltas, nullptr, quantized, dense_stride);
        accessor.bufferView =
            builder->AddView(values.data(), values.size(), TINYGLTF_TARGET_ARRAY_BUFFER,
                             quantized ? static_cast<int>(dense_stride) : 0);
      }
      index = builder->Add(std::move(accessor));
    }

    // Each primitive that draws a moved vertex gets the target; the rest the zeros. A target
    // that moves only vertices no face draws stays on the first primitive, so that it is kept.
    bool placed = false;
    for (size_t p = 0; p < uses.size(); ++p) {
      const bool moves_it =
          std::any_of(moved.begin(), moved.end(), [&](uint32_t g) { return uses[p][g]; });
      out[p][t]["POSITION"] = moves_it ? index : zero_accessor();
      placed = placed || moves_it;
    }
    if (!placed) out[0][t]["POSITION"] = index;
  }
  return out;
}

}  // namespace facies::internal
