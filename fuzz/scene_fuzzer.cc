// libFuzzer entry point for the scene reader (SceneFromJson) and its spoken lines
// (ParseSceneLines): any input must either read or throw facies::Error, under AddressSanitizer and
// UndefinedBehaviorSanitizer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facies/anim/scene.h"
#include "facies/core/error.h"
#include "facies/speech/spoken_scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    facies::SceneFromJson(bytes, "fuzz.json");
  } catch (const facies::Error&) {
  }
  try {
    facies::ParseSceneLines(bytes, "fuzz.json");
  } catch (const facies::Error&) {
  }
  return 0;
}
