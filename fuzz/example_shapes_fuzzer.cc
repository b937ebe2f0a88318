// libFuzzer entry point for the example-shape reader (ParseExampleShapes): the input is the
// shape index's JSON, a NUL, then the data file's bytes, for a head of 2 vertices. Any input
// must either read or throw facies::Error, under AddressSanitizer and UndefinedBehaviorSanitizer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facies/core/error.h"
#include "facies/rig/example_shapes.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const size_t split = bytes.find('\0');
  const std::string_view index = bytes.substr(0, split);
  const std::string_view floats =
      split == std::string_view::npos ? std::string_view() : bytes.substr(split + 1);
  try {
    facies::ParseExampleShapes(index, floats, "fuzz.json", 2);
  } catch (const facies::Error&) {
  }
  return 0;
}
