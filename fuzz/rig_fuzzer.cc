// libFuzzer entry point for the rig file reader (ParseRigSpec): any input must either read or throw
// facies::Error, under AddressSanitizer and UndefinedBehaviorSanitizer; what reads must write
// (FormatRigSpec) a file that reads back to the same text.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "facies/core/error.h"
#include "facies/rig/rig_spec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const std::string text = facies::FormatRigSpec(facies::ParseRigSpec(bytes, "fuzz.json"));
    if (facies::FormatRigSpec(facies::ParseRigSpec(text, "written.json")) != text)
      __builtin_trap();  // the writer lost or changed something
  } catch (const facies::Error&) {
  }
  return 0;
}
