#include "facies/core/roles.h"

#include <array>

namespace facies {
namespace {

// In the order of each enum's values.
constexpr std::array<std::string_view, 18> kPartRoleNames = {
    "none",         "face",        "central_face",    "head_and_neck",
    "mouth_socket", "eye_socket",  "gums_and_tongue", "teeth",
    "upper_teeth",  "lower_teeth", "eyeball",         "sclera",
    "iris",         "tear_film",   "eye_blend",       "eye_occlusion",
    "lashes",       "skull"};
constexpr std::array<std::string_view, 3> kSideNames = {"none", "left", "right"};
constexpr std::array<std::string_view, 13> kLookNames = {
    "none", "skin",   "lips",          "sclera",    "iris", "cornea", "teeth",
    "gums", "lashes", "eye_occlusion", "tear_film", "cut",  "hidden"};

static_assert(static_cast<size_t>(PartRole::kSkull) + 1 == kPartRoleNames.size());
static_assert(static_cast<size_t>(Side::kRight) + 1 == kSideNames.size());
static_assert(static_cast<size_t>(Look::kHidden) + 1 == kLookNames.size());

template <typename Enum, size_t N>
std::optional<Enum> Find(const std::array<std::string_view, N>& names, std::string_view name) {
  for (size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<Enum>(i);
  }
  return std::nullopt;
}

template <size_t N>
std::string Join(const std::array<std::string_view, N>& names) {
  std::string out;
  for (std::string_view name : names) (out += out.empty() ? "" : ", ") += name;
  return out;
}

}  // namespace

std::string_view ToString(PartRole role) { return kPartRoleNames.at(static_cast<size_t>(role)); }
std::string_view ToString(Side side) { return kSideNames.at(static_cast<size_t>(side)); }
std::string_view ToString(Look look) { return kLookNames.at(static_cast<size_t>(look)); }

std::optional<PartRole> PartRoleFromString(std::string_view name) {
  return Find<PartRole>(kPartRoleNames, name);
}
std::optional<Side> SideFromString(std::string_view name) { return Find<Side>(kSideNames, name); }
std::optional<Look> LookFromString(std::string_view name) { return Find<Look>(kLookNames, name); }

std::string PartRoleNames() { return Join(kPartRoleNames); }
std::string SideNames() { return Join(kSideNames); }
std::string LookNames() { return Join(kLookNames); }

}  // namespace facies
