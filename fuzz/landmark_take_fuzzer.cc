// libFuzzer entry point for the 2D landmark take reader (CSV and JSON) (LandmarkTakeFromCsv): any
// input must either read or throw facies::Error, under AddressSanitizer and
// UndefinedBehaviorSanitizer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facies/core/error.h"
#include "facies/mocap/landmark_take.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    facies::LandmarkTakeFromCsv(bytes, "fuzz.csv");
  } catch (const facies::Error&) {
  }
  try {
    facies::LandmarkTakeFromJson(bytes, "fuzz.json");
  } catch (const facies::Error&) {
  }
  return 0;
}
