// libFuzzer entry point for the landmark file reader (ApplyLandmarkJson), on a small mesh: any
// input must either read or throw facies::Error, under AddressSanitizer and
// UndefinedBehaviorSanitizer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facies/core/error.h"
#include "facies/core/mesh.h"
#include "facies/rig/landmark_fit.h"

namespace {

// Eight vertices: enough for indices in and out of range and nearest-vertex look-ups.
facies::Mesh Cube() {
  facies::Mesh mesh;
  mesh.positions.resize(8, 3);
  for (int i = 0; i < 8; ++i) {
    mesh.positions.row(i) << float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1);
  }
  return mesh;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    facies::Mesh mesh = Cube();
    facies::ApplyLandmarkJson(bytes, "fuzz.json", &mesh);
  } catch (const facies::Error&) {
  }
  return 0;
}
