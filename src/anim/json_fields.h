// Reading fields of the anim module's JSON files (timelines, scenes) with errors that name the
// file and field (private to anim).
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "facies/core/error.h"
#include "facies/core/limits.h"

namespace facies::internal {

[[noreturn]] inline void Fail(const std::string& where, const std::string& what) {
  throw Error(where + ": " + what);
}

// A number field; `fallback` when it is absent, else "<where>: <field>: missing".
inline double Number(const nlohmann::json& object, const char* field, const std::string& where,
                     std::optional<double> fallback = {}) {
  const auto it = object.find(field);
  if (it == object.end()) {
    if (fallback) return *fallback;
    Fail(where, std::string(field) + ": missing");
  }
  if (!it->is_number()) Fail(where, std::string(field) + ": expected a number");
  const double value = it->get<double>();
  if (!std::isfinite(value)) Fail(where, std::string(field) + ": expected a finite number");
  return value;
}

// A number field within [min, max]; the message shows the value as the file writes it (a
// double would print 2^63 - 1 as 9223372036854775808).
inline double NumberIn(const nlohmann::json& object, const char* field, const std::string& where,
                       double min, double max, std::optional<double> fallback = {}) {
  const double value = Number(object, field, where, fallback);
  if (!(value >= min && value <= max)) {
    Fail(where, std::string(field) + ": " + Excerpt(object[field].dump()) + " is outside " +
                    FormatNumber(min) + ".." + FormatNumber(max));
  }
  return value;
}

}  // namespace facies::internal
