// libFuzzer entry point for the ply reader: any input must either read as a valid mesh or
// throw facies::Error, under AddressSanitizer and UndefinedBehaviorSanitizer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facies/core/error.h"
#include "facies/core/io/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    facies::ReadPlyFromString(bytes, "fuzz.ply");
  } catch (const facies::Error&) {
  }
  return 0;
}
