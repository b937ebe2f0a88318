#include "facies/core/names.h"

#include <algorithm>
#include <cctype>

#include "facies/core/limits.h"

namespace facies {
namespace {

std::string Lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return out;
}

}  // namespace

int EditDistance(std::string_view a_in, std::string_view b_in) {
  const std::string a = Lower(a_in), b = Lower(b_in);
  std::vector<int> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::vector<std::string> CloseMatches(std::string_view name,
                                      const std::vector<std::string>& candidates, int count) {
  const std::string lower = Lower(name);
  std::vector<std::pair<int, std::string>> scored;
  for (const std::string& candidate : candidates) {
    const int distance = EditDistance(name, candidate);
    const bool contains = !lower.empty() && Lower(candidate).find(lower) != std::string::npos;
    const int limit = std::max<int>(2, static_cast<int>(name.size()) / 3);
    if (distance <= limit || contains)
      scored.emplace_back(contains ? std::min(distance, limit) : distance, candidate);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (const auto& [distance, candidate] : scored) {
    if (static_cast<int>(out.size()) == count) break;
    out.push_back(candidate);
  }
  return out;
}

std::string UnknownNameMessage(std::string_view what, std::string_view name,
                               const std::vector<std::string>& candidates) {
  std::string message = "unknown " + std::string(what) + " '" + Excerpt(name) + "'";
  const std::vector<std::string> close = CloseMatches(name, candidates);
  for (size_t i = 0; i < close.size(); ++i) {
    message += (i == 0 ? "; did you mean '" : ", '") + close[i] + "'";
  }
  return message + (close.empty() ? "" : "?");
}

}  // namespace facies
