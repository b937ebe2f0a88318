// libFuzzer entry point for the physics configuration reader (PhysicsConfigFromJson): any input
// must either read or throw facies::Error, under AddressSanitizer and UndefinedBehaviorSanitizer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facies/core/error.h"
#include "facies/physics/physics_config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    facies::PhysicsConfigFromJson(bytes, "fuzz.json");
  } catch (const facies::Error&) {
  }
  return 0;
}
