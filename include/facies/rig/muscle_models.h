// The muscle kinds of facies: a closed list, one header and source each (muscles/<kind>.h),
// dispatched by std::visit. Adding a kind is its file (muscle_kind.h says what it provides),
// an alternative below and its fields in the rig file's reader and writer (rig_spec.cc); the
// compiler names every place that lacks it.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "facies/rig/muscles/lee.h"
#include "facies/rig/muscles/linear.h"
#include "facies/rig/muscles/muscle_kind.h"
#include "facies/rig/muscles/roll.h"
#include "facies/rig/muscles/sheet.h"
#include "facies/rig/muscles/sphincter.h"

namespace facies {

// A muscle's kind as the rig file gives it, in the order of the file's type names (kType).
using MuscleKind =
    std::variant<LinearMuscleSpec, SphincterMuscleSpec, SheetMuscleSpec, RollMuscleSpec>;

// A muscle placed on a head: its points resolved on the rest mesh and its strengths in mesh
// units, all its displacement needs besides the skin point (Rig::Place). A linear spec is
// placed as a LinearMuscle (Waters) or a LeeMuscle, by the rig's linear model.
struct PlacedMuscle {
  std::variant<LinearMuscle, LeeMuscle, SphincterMuscle, SheetMuscle, RollMuscle> kind;
};

// The displacement of a skin point p with rest normal n at contraction k (mesh units).
Vec3f MuscleDisplacement(const PlacedMuscle& muscle, const Vec3f& p, const Vec3f& n, float k);
// The muscle's drawing for rigging views.
MuscleSegments MuscleOutline(const PlacedMuscle& muscle);
// Places a kind on the frame's head; throws facies::Error naming `where` and the field.
PlacedMuscle PlaceMuscle(const MuscleKind& kind, const MuscleFrame& frame,
                         const std::string& where);
// The kind's mirror image (its points mirrored, directions flipped through x).
MuscleKind Mirror(const MuscleKind& kind);
// The calibration's numbers of a kind and their bounds, and a kind with them set.
MuscleFitLayout FitLayout(const MuscleKind& seed, float travel);
MuscleKind FromFitValues(const MuscleKind& seed, const double* x);

// The rig file's type name of a kind ("linear", ...).
const char* MuscleTypeName(const MuscleKind& kind);
// The kind of a type name, default-valued; nullopt for an unknown name.
std::optional<MuscleKind> MuscleKindOfType(std::string_view type);
// Every type name, in order, comma-separated ("linear, sphincter, sheet, roll").
std::string MuscleTypeNames();

}  // namespace facies
