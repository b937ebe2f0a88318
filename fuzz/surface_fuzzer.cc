// libFuzzer entry point for the surface reader (SurfaceFromJson: NURBS and implicit scenes), with a
// small sample budget so that each input runs in milliseconds: any input must either read or throw
// facies::Error, under AddressSanitizer and UndefinedBehaviorSanitizer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facies/core/error.h"
#include "facies/model/surface_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    facies::SurfaceReadOptions options;
    options.max_samples = 32 * 32 * 32;
    facies::SurfaceFromJson(bytes, "fuzz.json", options);
  } catch (const facies::Error&) {
  }
  return 0;
}
