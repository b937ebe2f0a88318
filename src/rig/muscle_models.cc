#include "facies/rig/muscle_models.h"

#include <utility>

namespace facies {
namespace {

// The kinds' spec types, in order, for what iterates over them.
template <size_t... I>
std::optional<MuscleKind> KindOfType(std::string_view type, std::index_sequence<I...>) {
  std::optional<MuscleKind> out;
  ((!out && type == std::variant_alternative_t<I, MuscleKind>::kType
        ? void(out.emplace(std::in_place_index<I>))
        : void()),
   ...);
  return out;
}

template <size_t... I>
std::string TypeNames(std::index_sequence<I...>) {
  std::string out;
  ((out += (I == 0 ? "" : ", ") + std::string(std::variant_alternative_t<I, MuscleKind>::kType)),
   ...);
  return out;
}

constexpr auto kKinds = std::make_index_sequence<std::variant_size_v<MuscleKind>>();

}  // namespace

Vec3f MuscleDisplacement(const PlacedMuscle& muscle, const Vec3f& p, const Vec3f& n, float k) {
  return std::visit([&](const auto& m) { return Displacement(m, p, n, k); }, muscle.kind);
}

MuscleSegments MuscleOutline(const PlacedMuscle& muscle) {
  return std::visit([](const auto& m) { return Outline(m); }, muscle.kind);
}

PlacedMuscle PlaceMuscle(const MuscleKind& kind, const MuscleFrame& frame,
                         const std::string& where) {
  return std::visit([&](const auto& spec) { return Place(spec, frame, where); }, kind);
}

MuscleKind Mirror(const MuscleKind& kind) {
  return std::visit([](const auto& spec) { return MuscleKind(Mirror(spec)); }, kind);
}

MuscleFitLayout FitLayout(const MuscleKind& seed, float travel) {
  return std::visit([&](const auto& spec) { return FitLayout(spec, travel); }, seed);
}

MuscleKind FromFitValues(const MuscleKind& seed, const double* x) {
  return std::visit([&](const auto& spec) { return MuscleKind(FromFitValues(spec, x)); }, seed);
}

const char* MuscleTypeName(const MuscleKind& kind) {
  return std::visit([](const auto& spec) { return std::decay_t<decltype(spec)>::kType; }, kind);
}

std::optional<MuscleKind> MuscleKindOfType(std::string_view type) {
  return KindOfType(type, kKinds);
}

std::string MuscleTypeNames() { return TypeNames(kKinds); }

}  // namespace facies
