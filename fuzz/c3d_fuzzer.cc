// libFuzzer entry point for the C3D marker take reader (MarkerTakeFromC3d): any input must either
// read or throw facies::Error, under AddressSanitizer and UndefinedBehaviorSanitizer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facies/core/error.h"
#include "facies/mocap/marker_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    facies::MarkerTakeFromC3d(bytes, "fuzz.c3d");
  } catch (const facies::Error&) {
  }
  return 0;
}
