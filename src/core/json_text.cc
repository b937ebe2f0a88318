#include "facies/core/json_text.h"

#include <string>

#include "facies/core/error.h"

namespace facies {

void CheckJsonNesting(std::string_view text, std::string_view source, int max_depth) {
  int depth = 0, line = 1;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (in_string) {
      if (c == '\\') {
        ++i;  // the escaped character, whatever it is
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) {
        throw Error(std::string(source) + ":" + std::to_string(line) + ": JSON nested more than " +
                    std::to_string(max_depth) + " deep");
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

}  // namespace facies
