// libFuzzer entry point for the capture project reader (ParseCaptureProject): any input must either
// read or throw facies::Error, under AddressSanitizer and UndefinedBehaviorSanitizer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facies/capture/capture_project.h"
#include "facies/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    facies::ParseCaptureProject(bytes, "fuzz.json", "/nonexistent");
  } catch (const facies::Error&) {
  }
  return 0;
}
