// Line-by-line scanning of text files, for the checks and records that the readers of text
// formats add on top of their parsers.
#pragma once

#include <string_view>

namespace facies::internal {

// Calls visit(line, line_number) for each line (without its "\n" or "\r\n"), numbered from 1;
// stops early when visit returns false.
template <typename Visit>
void ForEachLine(std::string_view text, Visit&& visit) {
  int line_number = 0;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (!visit(line, ++line_number)) return;
    start = end + 1;
  }
}

inline std::string_view TrimLeft(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  return s;
}

}  // namespace facies::internal
