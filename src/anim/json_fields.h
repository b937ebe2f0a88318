// Reading fields of the anim module's JSON files (timelines, scenes) with errors that name the
// file and field (private to anim).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "facies/core/error.h"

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
  return it->get<double>();
}

}  // namespace facies::internal
