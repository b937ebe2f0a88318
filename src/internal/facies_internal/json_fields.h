// The one reader of JSON fields behind every file format facies defines (rig, scene, timeline,
// capture project, surface, the facies record in meshes, example shapes). Private to the
// library: it is never installed, and no public header names nlohmann. A `Field` is one value
// with the file it came from and the path that leads to it ("muscles[3].zone_angle_deg"), so
// that every error reads
//   "<file>: <path>: expected <what>, got <the value as written>"
// and every number is checked to be finite. docs/formats.md ("Reading rules") documents the
// message form and the version rule.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace facies::internal {

// An interval of accepted numbers, open or closed at each end, as messages print it: "in
// (0, 90]", "> 0", "within +-1e+06".
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false, max_open = false;
  bool symmetric = false;  // printed "within +-max"

  static Range Any() { return {}; }
  static Range Closed(double min, double max) { return {min, max, false, false}; }     // [a, b]
  static Range OpenClosed(double min, double max) { return {min, max, true, false}; }  // (a, b]
  static Range ClosedOpen(double min, double max) { return {min, max, false, true}; }  // [a, b)
  static Range Open(double min, double max) { return {min, max, true, true}; }         // (a, b)
  static Range Above(double min) { return {min, Any().max, true, false}; }             // > a
  static Range AtLeast(double min) { return {min, Any().max, false, false}; }          // >= a
  static Range Within(double bound) { return {-bound, bound, false, false, true}; }    // |x| <= b

  bool Contains(double value) const;
  // "in [0, 3600]", "> 0", "within +-1e+06"; empty for Any().
  std::string ToString() const;
};

// Parses JSON text after CheckJsonNesting; throws facies::Error "<source>: not valid JSON".
nlohmann::json ParseJson(std::string_view text, std::string_view source);

// One JSON value, where it came from and the path to it. Fields are cheap to copy (the source is
// shared) and refer to the json value, which must outlive them.
class Field {
 public:
  // The root of a file: errors read "<source>: <path>: ..." (a source may carry a context
  // after the file name, "head.obj: facies record").
  Field(const nlohmann::json& value, std::string source);

  const nlohmann::json& json() const { return *value_; }
  const std::string& source() const { return *source_; }
  const std::string& path() const { return path_; }
  // "<source>: <path>", or the source alone at the root.
  std::string Where() const;

  // Throws facies::Error "<where>: <what>".
  [[noreturn]] void Fail(std::string_view what) const;
  // Throws facies::Error "<where>: expected <what>, got <the value, cut short>".
  [[noreturn]] void Expected(std::string_view what) const;
  // Throws facies::Error "<where>.<key>: <what>": a member's error that holds whether or not the
  // member is written (a default that breaks a rule with another field).
  [[noreturn]] void FailAt(std::string_view key, std::string_view what) const;
  // The value as the file writes it, cut to limits::kMaxEchoedChars.
  std::string Excerpt() const;

  bool IsNull() const { return value_->is_null(); }
  bool IsObject() const { return value_->is_object(); }
  bool IsArray() const { return value_->is_array(); }
  bool IsString() const { return value_->is_string(); }
  bool IsBool() const { return value_->is_boolean(); }
  bool IsNumber() const { return value_->is_number(); }

  // The same value with a note after its path, for the fields under it: "muscles[3] (muscle
  // 'zyg_left').rs".
  Field Noted(std::string_view note) const;

  // --- objects ---
  // Fails with "expected <what>" unless this is an object; returns it.
  const Field& Object(std::string_view what = "an object") const;
  // Whether this is an object with `key`.
  bool Has(std::string_view key) const;
  // The member `key`; absent (or this not an object): nullopt.
  std::optional<Field> Find(std::string_view key) const;
  // The member `key`; absent: "<where>.<key>: missing (expected <what>)".
  Field Get(std::string_view key, std::string_view what = "a value") const;
  // The members in key order, as nlohmann::json keeps them (an object is required: "expected
  // <what>").
  std::vector<std::pair<std::string, Field>> Members(std::string_view what = "an object") const;

  // --- arrays ---
  // The elements (an array is required: "expected <what>"), optionally of an exact size.
  std::vector<Field> Elements(std::string_view what = "an array",
                              std::optional<size_t> size = std::nullopt) const;
  size_t Size() const { return value_->size(); }
  Field At(size_t index) const;

  // --- this value as a type ---
  // A finite number in `range`; "expected <noun> <range>" otherwise.
  double AsNumber(const Range& range = Range::Any(), std::string_view noun = "a number") const;
  // A number read as float (as nlohmann converts it), finite as a float too.
  float AsFloat(const Range& range = Range::Any(), std::string_view noun = "a number") const;
  // A whole number written without a fraction or exponent, min..max.
  int64_t AsInteger(int64_t min, int64_t max) const;
  // A whole number >= 0 up to 2^64 - 1, written without a fraction.
  uint64_t AsUnsigned() const;
  bool AsBool() const;
  std::string AsString(std::string_view what = "a string") const;
  // One of `names` (its index); "expected one of a, b, c, got "x"".
  size_t AsChoice(std::initializer_list<std::string_view> names) const;
  template <typename Enum>
  Enum AsEnum(std::initializer_list<std::pair<std::string_view, Enum>> choices) const;
  // An array of N finite numbers in `range`; "expected <what>" (e.g. "[x, y, z]").
  template <int N>
  Eigen::Matrix<double, N, 1> AsVector(std::string_view what, const Range& range = Range::Any(),
                                       std::string_view noun = "numbers") const;
  // [x, y, z] read as floats (as AsFloat).
  Eigen::Vector3f AsVec3f(std::string_view what = "[x, y, z]") const;
  // An array of finite numbers in `range`.
  std::vector<double> AsNumbers(const Range& range = Range::Any(),
                                std::string_view noun = "numbers") const;
  // An array of strings.
  std::vector<std::string> AsStrings(std::string_view what = "an array of strings") const;
  // A format's version: a whole number from 1 to `current`. Newer: "written by a newer facies
  // (version N; this one reads up to M): upgrade facies"; anything else: "expected a version
  // number from 1 to M".
  int AsVersion(int current) const;

  // --- members of this object by key (not an object: "expected an object with <key>"), with an
  // optional fallback when absent ---
  double Number(std::string_view key, const Range& range = Range::Any(),
                std::optional<double> fallback = std::nullopt,
                std::string_view noun = "a number") const;
  float Float(std::string_view key, const Range& range = Range::Any(),
              std::optional<float> fallback = std::nullopt,
              std::string_view noun = "a number") const;
  int64_t Integer(std::string_view key, int64_t min, int64_t max,
                  std::optional<int64_t> fallback = std::nullopt) const;
  bool Bool(std::string_view key, std::optional<bool> fallback = std::nullopt) const;
  std::string String(std::string_view key, std::optional<std::string> fallback = std::nullopt,
                     std::string_view what = "a string") const;

 private:
  Field(const nlohmann::json* value, std::shared_ptr<const std::string> source, std::string path)
      : value_(value), source_(std::move(source)), path_(std::move(path)) {}
  std::string ChildPath(std::string_view key) const;
  // Find(key) of an object; not an object: "expected an object with <key>".
  std::optional<Field> Member(std::string_view key) const;
  [[noreturn]] void Missing(std::string_view key, std::string_view what) const;

  const nlohmann::json* value_;
  std::shared_ptr<const std::string> source_;
  std::string path_;
};

template <typename Enum>
Enum Field::AsEnum(std::initializer_list<std::pair<std::string_view, Enum>> choices) const {
  std::string names;
  for (const auto& [name, value] : choices)
    names += (names.empty() ? "" : ", ") + std::string(name);
  if (value_->is_string()) {
    const std::string& text = value_->get_ref<const std::string&>();
    for (const auto& [name, value] : choices) {
      if (text == name) return value;
    }
  }
  Expected("one of " + names);
}

template <int N>
Eigen::Matrix<double, N, 1> Field::AsVector(std::string_view what, const Range& range,
                                            std::string_view noun) const {
  if (!value_->is_array() || value_->size() != static_cast<size_t>(N)) Expected(what);
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) {
    const nlohmann::json& x = (*value_)[static_cast<size_t>(i)];
    if (!x.is_number()) Expected(what);
    out(i) = x.get<double>();
    if (!range.Contains(out(i))) Expected(std::string(noun) + " " + range.ToString());
  }
  return out;
}

}  // namespace facies::internal
