// libFuzzer entry point for the ARKit / Live Link Face CSV reader (ArkitCsvFromString): any input
// must either read or throw facies::Error, under AddressSanitizer and UndefinedBehaviorSanitizer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facies/anim/timeline_io.h"
#include "facies/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    facies::ArkitCsvFromString(bytes, "fuzz.csv");
  } catch (const facies::Error&) {
  }
  return 0;
}
