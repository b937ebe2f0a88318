#include "facies_internal/json_fields.h"

#include <cmath>

#include "facies/core/error.h"
#include "facies/core/json_text.h"
#include "facies/core/limits.h"

namespace facies::internal {
namespace {

// "a number" + "in [0, 1]"; with no range, "a finite number".
std::string Describe(std::string_view noun, const Range& range) {
  const std::string bounds = range.ToString();
  if (!bounds.empty()) return std::string(noun) + " " + bounds;
  if (noun.starts_with("a ")) return "a finite " + std::string(noun.substr(2));
  return "finite " + std::string(noun);
}

}  // namespace

bool Range::Contains(double value) const {
  if (!std::isfinite(value)) return false;
  if (min_open ? !(value > min) : !(value >= min)) return false;
  if (max_open ? !(value < max) : !(value <= max)) return false;
  return true;
}

std::string Range::ToString() const {
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (symmetric) return "within +-" + FormatNumber(max);
  if (has_min && has_max) {
    return std::string("in ") + (min_open ? "(" : "[") + FormatNumber(min) + ", " +
           FormatNumber(max) + (max_open ? ")" : "]");
  }
  if (has_min) return (min_open ? "> " : ">= ") + FormatNumber(min);
  if (has_max) return (max_open ? "< " : "<= ") + FormatNumber(max);
  return "";
}

nlohmann::json ParseJson(std::string_view text, std::string_view source) {
  CheckJsonNesting(text, source);
  nlohmann::json root =
      nlohmann::json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded()) throw Error(std::string(source) + ": not valid JSON");
  return root;
}

Field::Field(const nlohmann::json& value, std::string source)
    : value_(&value), source_(std::make_shared<const std::string>(std::move(source))) {}

std::string Field::Where() const { return path_.empty() ? *source_ : *source_ + ": " + path_; }

void Field::Fail(std::string_view what) const { throw Error(Where() + ": " + std::string(what)); }

void Field::Expected(std::string_view what) const {
  Fail("expected " + std::string(what) + ", got " + Excerpt());
}

void Field::FailAt(std::string_view key, std::string_view what) const {
  throw Error(*source_ + ": " + ChildPath(key) + ": " + std::string(what));
}

std::string Field::Excerpt() const {
  // A number beyond a double's range is kept as infinity, which nlohmann would print as null.
  if (value_->is_number_float() && !std::isfinite(value_->get<double>())) {
    return "a number beyond the range of a double";
  }
  return facies::Excerpt(value_->dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

Field Field::Noted(std::string_view note) const {
  return Field(value_, source_, path_ + " (" + std::string(note) + ")");
}

std::string Field::ChildPath(std::string_view key) const {
  const std::string name = facies::Excerpt(key, 40);
  return path_.empty() ? name : path_ + "." + name;
}

void Field::Missing(std::string_view key, std::string_view what) const {
  throw Error(*source_ + ": " + ChildPath(key) + ": missing (expected " + std::string(what) + ")");
}

const Field& Field::Object(std::string_view what) const {
  if (!value_->is_object()) Expected(what);
  return *this;
}

bool Field::Has(std::string_view key) const {
  return value_->is_object() && value_->find(key) != value_->end();
}

std::optional<Field> Field::Find(std::string_view key) const {
  if (!value_->is_object()) return std::nullopt;
  const auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return Field(&*it, source_, ChildPath(key));
}

std::optional<Field> Field::Member(std::string_view key) const {
  if (!value_->is_object()) Expected("an object with " + facies::Excerpt(key, 40));
  return Find(key);
}

Field Field::Get(std::string_view key, std::string_view what) const {
  std::optional<Field> member = Member(key);
  if (!member) Missing(key, what);
  return *member;
}

std::vector<std::pair<std::string, Field>> Field::Members(std::string_view what) const {
  if (!value_->is_object()) Expected(what);
  std::vector<std::pair<std::string, Field>> out;
  out.reserve(value_->size());
  for (const auto& [key, value] : value_->items()) {
    out.emplace_back(key, Field(&value, source_, ChildPath(key)));
  }
  return out;
}

std::vector<Field> Field::Elements(std::string_view what, std::optional<size_t> size) const {
  if (!value_->is_array() || (size && value_->size() != *size)) Expected(what);
  std::vector<Field> out;
  out.reserve(value_->size());
  for (size_t i = 0; i < value_->size(); ++i) out.push_back(At(i));
  return out;
}

Field Field::At(size_t index) const {
  return Field(&(*value_)[index], source_, path_ + "[" + std::to_string(index) + "]");
}

double Field::AsNumber(const Range& range, std::string_view noun) const {
  if (!value_->is_number() || !range.Contains(value_->get<double>())) {
    Expected(Describe(noun, range));
  }
  return value_->get<double>();
}

float Field::AsFloat(const Range& range, std::string_view noun) const {
  // The range holds for the float the value becomes, as the readers have always checked it.
  if (!value_->is_number() || !std::isfinite(value_->get<double>()) ||
      !range.Contains(value_->get<float>())) {
    Expected(Describe(noun, range));
  }
  return value_->get<float>();
}

int64_t Field::AsInteger(int64_t min, int64_t max) const {
  const std::string what =
      "a whole number in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  // As written: an unsigned above 2^63 - 1 would wrap as a signed read.
  if (value_->is_number_unsigned()) {
    const uint64_t value = value_->get<uint64_t>();
    if (max < 0 || value > static_cast<uint64_t>(max) || static_cast<int64_t>(value) < min) {
      Expected(what);
    }
    return static_cast<int64_t>(value);
  }
  if (!value_->is_number_integer()) Expected(what);
  const int64_t value = value_->get<int64_t>();
  if (value < min || value > max) Expected(what);
  return value;
}

uint64_t Field::AsUnsigned() const {
  if (!value_->is_number_unsigned()) Expected("a whole number >= 0");
  return value_->get<uint64_t>();
}

bool Field::AsBool() const {
  if (!value_->is_boolean()) Expected("true or false");
  return value_->get<bool>();
}

std::string Field::AsString(std::string_view what) const {
  if (!value_->is_string()) Expected(what);
  return value_->get<std::string>();
}

size_t Field::AsChoice(std::initializer_list<std::string_view> names) const {
  std::string list;
  size_t i = 0;
  for (std::string_view name : names) {
    if (value_->is_string() && value_->get_ref<const std::string&>() == name) return i;
    list += (list.empty() ? "" : ", ") + std::string(name);
    ++i;
  }
  Expected("one of " + list);
}

Eigen::Vector3f Field::AsVec3f(std::string_view what) const {
  if (!value_->is_array() || value_->size() != 3) Expected(what);
  Eigen::Vector3f out;
  for (int i = 0; i < 3; ++i) {
    const nlohmann::json& x = (*value_)[static_cast<size_t>(i)];
    if (!x.is_number()) Expected(what);
    out(i) = x.get<float>();
    if (!std::isfinite(x.get<double>()) || !std::isfinite(out(i))) {
      Expected(std::string(what) + " of finite numbers");
    }
  }
  return out;
}

std::vector<double> Field::AsNumbers(const Range& range, std::string_view noun) const {
  if (!value_->is_array()) Expected("an array of " + Describe(noun, range));
  std::vector<double> out;
  out.reserve(value_->size());
  for (size_t i = 0; i < value_->size(); ++i) {
    const nlohmann::json& x = (*value_)[i];
    if (!x.is_number() || !range.Contains(x.get<double>())) {
      At(i).Expected(Describe(noun == "numbers" ? "a number" : noun, range));
    }
    out.push_back(x.get<double>());
  }
  return out;
}

std::vector<std::string> Field::AsStrings(std::string_view what) const {
  if (!value_->is_array()) Expected(what);
  std::vector<std::string> out;
  out.reserve(value_->size());
  for (const nlohmann::json& x : *value_) {
    if (!x.is_string()) Expected(what);
    out.push_back(x.get<std::string>());
  }
  return out;
}

int Field::AsVersion(int current) const {
  const std::string what = "a version number from 1 to " + std::to_string(current);
  if (value_->is_number_unsigned()) {
    const uint64_t version = value_->get<uint64_t>();
    if (version > static_cast<uint64_t>(current)) {
      Fail("written by a newer facies (version " + std::to_string(version) +
           "; this one reads up to " + std::to_string(current) + "): upgrade facies");
    }
    if (version >= 1) return static_cast<int>(version);
  }
  Expected(what);
}

double Field::Number(std::string_view key, const Range& range, std::optional<double> fallback,
                     std::string_view noun) const {
  const std::optional<Field> member = Member(key);
  if (!member) {
    if (fallback) return *fallback;
    Missing(key, Describe(noun, range));
  }
  return member->AsNumber(range, noun);
}

float Field::Float(std::string_view key, const Range& range, std::optional<float> fallback,
                   std::string_view noun) const {
  const std::optional<Field> member = Member(key);
  if (!member) {
    if (fallback) return *fallback;
    Missing(key, Describe(noun, range));
  }
  return member->AsFloat(range, noun);
}

int64_t Field::Integer(std::string_view key, int64_t min, int64_t max,
                       std::optional<int64_t> fallback) const {
  const std::optional<Field> member = Member(key);
  if (!member) {
    if (fallback) return *fallback;
    Missing(key, "a whole number");
  }
  return member->AsInteger(min, max);
}

bool Field::Bool(std::string_view key, std::optional<bool> fallback) const {
  const std::optional<Field> member = Member(key);
  if (!member) {
    if (fallback) return *fallback;
    Missing(key, "true or false");
  }
  return member->AsBool();
}

std::string Field::String(std::string_view key, std::optional<std::string> fallback,
                          std::string_view what) const {
  const std::optional<Field> member = Member(key);
  if (!member) {
    if (fallback) return *fallback;
    Missing(key, what);
  }
  return member->AsString(what);
}

}  // namespace facies::internal
