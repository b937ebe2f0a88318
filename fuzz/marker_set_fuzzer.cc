// libFuzzer entry point for the marker set reader (MarkerSetFromJson), on a small mesh with a
// quad, a triangle and two landmarks: any input must either read or throw facies::Error, under
// AddressSanitizer and UndefinedBehaviorSanitizer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facies/core/error.h"
#include "facies/core/mesh.h"
#include "facies/mocap/marker_set.h"

namespace {

facies::Mesh SmallMesh() {
  facies::Mesh mesh;
  mesh.positions.resize(5, 3);
  for (int i = 0; i < 5; ++i) mesh.positions.row(i) << float(i & 1), float((i >> 1) & 1), 0.5f * i;
  mesh.AddFace({0, 1, 3, 2});
  mesh.AddFace({1, 4, 3});
  mesh.landmarks = {{"nose_tip", 4}, {"chin", 0}};
  return mesh;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const facies::Mesh mesh = SmallMesh();
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    facies::MarkerSetFromJson(bytes, "fuzz.json", mesh);
  } catch (const facies::Error&) {
  }
  return 0;
}
