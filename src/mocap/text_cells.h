// Reading the text takes (TRC, marker CSV, landmark CSV): lines, cells and numbers, with the
// one error form "<where>: <what>" (private to mocap).
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace facies::mocap_text {

[[noreturn]] void Fail(const std::string& where, const std::string& what);

// Lines one at a time (without "\n" or "\r\n"), numbered from 1, so that nothing is stored
// per line.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool Next(std::string_view* line);
  int number() const { return number_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int number_ = 0;
};

std::string_view Trim(std::string_view s);  // of spaces and tabs
std::string Lower(std::string_view s);
// The cells between `separator`s, trimmed, without the empty cells that trailing separators
// make beyond the first `keep`.
std::vector<std::string_view> SplitCells(std::string_view line, char separator,
                                         size_t keep = std::numeric_limits<size_t>::max());
// An empty cell, or NaN in any case and with either sign: a missing value.
bool IsMissing(std::string_view cell);
// A finite number, the whole cell (a leading '+' allowed); nullopt otherwise.
std::optional<double> ParseNumber(std::string_view cell);
// The same, or Fail(where, "<what>: expected a number, got '<cell>'").
double Number(std::string_view cell, const std::string& where, const std::string& what);

// The shortest text that reads back as `value`, appended (the writers' numbers).
void AppendNumber(std::string* out, double value);
void AppendNumber(std::string* out, float value);

}  // namespace facies::mocap_text
