// libFuzzer entry point for the dialogue table reader (ParseDialogueTable, say --batch): any input
// must either read or throw facies::Error, under AddressSanitizer and UndefinedBehaviorSanitizer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "facies/core/error.h"
#include "facies/speech/dialogue_table.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    facies::ParseDialogueTable(bytes, "fuzz.tsv");
  } catch (const facies::Error&) {
  }
  return 0;
}
