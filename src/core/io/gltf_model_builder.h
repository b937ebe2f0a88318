// Private to core's glTF writer: a tinygltf model with one buffer that accessors are appended
// to, each in its own buffer view.
#pragma once

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace facies::internal {

class GltfModelBuilder {
 public:
  GltfModelBuilder() { model_.buffers.resize(1); }

  // Appends `bytes` as a new buffer view (4-byte aligned, as every accessor here needs) and
  // returns its index. `stride` 0: tightly packed.
  int AddView(const void* data, size_t bytes, int target, int stride = 0) {
    std::vector<unsigned char>& buffer = model_.buffers[0].data;
    while (buffer.size() % 4 != 0) buffer.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buffer.size();
    view.byteLength = bytes;
    view.byteStride = stride;
    view.target = target;
    const auto* begin = static_cast<const unsigned char*>(data);
    buffer.insert(buffer.end(), begin, begin + bytes);
    model_.bufferViews.push_back(view);
    return static_cast<int>(model_.bufferViews.size()) - 1;
  }

  // A float accessor of `components` per element (1, 2 or 3), with min/max when asked.
  int AddFloats(const std::vector<float>& values, int components, bool bounds, int target) {
    tinygltf::Accessor accessor;
    accessor.bufferView = AddView(values.data(), values.size() * sizeof(float), target);
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    accessor.count = values.size() / components;
    accessor.type = components == 1   ? TINYGLTF_TYPE_SCALAR
                    : components == 2 ? TINYGLTF_TYPE_VEC2
                                      : TINYGLTF_TYPE_VEC3;
    if (bounds && accessor.count > 0) {
      accessor.minValues.assign(components, INFINITY);
      accessor.maxValues.assign(components, -INFINITY);
      for (size_t i = 0; i < values.size(); ++i) {
        double& lo = accessor.minValues[i % components];
        double& hi = accessor.maxValues[i % components];
        lo = std::min<double>(lo, values[i]);
        hi = std::max<double>(hi, values[i]);
      }
    }
    return Add(std::move(accessor));
  }

  template <typename T>
  int AddScalars(const std::vector<T>& values, int component_type, int target) {
    tinygltf::Accessor accessor;
    accessor.bufferView = AddView(values.data(), values.size() * sizeof(T), target);
    accessor.componentType = component_type;
    accessor.count = values.size();
    accessor.type = TINYGLTF_TYPE_SCALAR;
    return Add(std::move(accessor));
  }

  int Add(tinygltf::Accessor accessor) {
    model_.accessors.push_back(std::move(accessor));
    return static_cast<int>(model_.accessors.size()) - 1;
  }

  tinygltf::Model& model() { return model_; }

 private:
  tinygltf::Model model_;
};

}  // namespace facies::internal
