// The rig file: what moves a face, written against named landmarks and the face scale so that
// one rig fits any head whose landmarks are known (docs/formats.md, "Rig files").
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "facies/core/types.h"
#include "facies/rig/muscle_models.h"
#include "facies/rig/rig_point.h"

namespace facies {

inline constexpr int kRigSpecVersion = 1;

// How contractions combine: each from the rest pose and summed (order does not matter), or
// each applied to the mesh the previous one left, in file order (Waters' original).
enum class CombineMode { kIndependent, kSequential };
// The skin a muscle may move, on top of its parts (face_regions.h).
enum class MuscleRegion { kFace, kUpperLip, kLowerLip };

const char* ToString(LinearModel value);
const char* ToString(CombineMode value);
const char* ToString(MuscleRegion value);

// A muscle of the rig file: what every kind has, and its kind (muscle_models.h, one file each
// in muscles/).
struct MuscleSpec {
  std::string name;
  MuscleRegion region = MuscleRegion::kFace;
  std::vector<std::string> parts = {"face"};  // mesh parts it may move (all, if the mesh has none)
  float min = 0.0f, max = 1.0f;               // contraction range
  MuscleKind kind;                            // a linear muscle unless the file says otherwise
  // Passive tissue that other muscles push (the cheek's fat over the zygoma as the zygomaticus
  // major contracts): its contraction is its own parameter plus weight x each driver's,
  // clamped to its range. A driven muscle is not a control of its own: recipes leave it out,
  // and a motion-capture solve does not solve it. Drivers are muscles that are not driven.
  std::vector<std::pair<std::string, float>> driven_by;

  const char* type() const { return MuscleTypeName(kind); }
  template <typename Kind>
  bool Is() const {
    return std::holds_alternative<Kind>(kind);
  }
  bool operator==(const MuscleSpec&) const = default;
};

// A direct expression parameter (Parke's direct parametrization, the alternative to muscles):
// it moves one region of the face straight away, by a translation and a scaling about a pivot
// in proportion to its value. The region weighs 1 inside the ellipsoid of `radii` around
// `centre` and fades by a smootherstep to 0 at `falloff` times the radii, within its parts and
// skin region like a muscle's.
struct DirectSpec {
  std::string name;
  float min = -1.0f, max = 1.0f;
  MuscleRegion region = MuscleRegion::kFace;
  std::vector<std::string> parts = {"face"};
  RigPoint centre;
  Vec3f radii = Vec3f::Constant(0.2f);  // face-scale units
  float falloff = 2.0f;                 // > 1
  Vec3f translate = Vec3f::Zero();      // face-scale units at value 1
  RigPoint pivot;                       // of the scaling (the centre when not given)
  Vec3f scale = Vec3f::Zero();          // relative change along x, y, z at value 1
  bool symmetric = false;  // also moves the mirror image of the region (mirrored), as one parameter
  bool operator==(const DirectSpec&) const = default;
};

// The jaw: a rotation about the temporomandibular axis through the two pivots, plus forward
// and sideways slides; per-vertex weights come from the face regions.
struct JawSpec {
  RigPoint pivot_left, pivot_right;
  float max_open_deg = 20.0f;
  float max_forward = 0.08f;  // face-scale units
  float max_side = 0.06f;     // face-scale units, each way
  bool operator==(const JawSpec&) const = default;
};

// How far the other stages reach at their parameters' ends (rig.h lists the parameters). The
// rig file may set each (docs/formats.md); these defaults are the built-in head's.
// The tongue: tongue_out = 1 slides it this far along the mouth's forward direction.
struct TongueSpec {
  float max_out = 0.3f;  // face-scale units, in (0, 1]
  bool operator==(const TongueSpec&) const = default;
};
// The eyes: the gaze's turn at eye_yaw / eye_pitch = +-1 and the upper lid's lift at
// eyelid_wide = 1 (degrees, each in (0, 90]); how the lids follow the gaze and how they close.
// The calibration fits the lids' fields to the eye shapes; these defaults are the hand-set seed.
struct EyesSpec {
  float max_yaw_deg = 30.0f;
  float max_pitch_deg = 25.0f;
  float max_wide_deg = 12.0f;  // as the kit's measured eyeWide: the lid up 3 mm
  // The share of the gaze's pitch the upper lid turns with looking up and looking down (a
  // lid follows a downward gaze further: it covers the cornea), the lower lid's share, and both
  // lids' share of the yaw, each in [0, 1.5].
  float upper_follow_up = 0.35f;
  float upper_follow_down = 0.35f;
  float lower_follow = 0.35f;
  float yaw_follow = 0.3f;
  // A blink: the share of the lid opening the upper lid closes (the lower one closes the rest),
  // and how far both lids slide toward the inner corner (face-scale units: the orbicularis
  // oculi's palpebral part pulls toward its medial attachment).
  float blink_upper_share = 0.8f;
  float blink_medial = 0.0f;
  // A squint (the lid tightener): the shares of the opening the upper and lower lids close, and
  // their slide toward the inner corner (face-scale units).
  float squint_upper = 0.15f;
  float squint_lower = 0.35f;
  float squint_medial = 0.0f;
  bool operator==(const EyesSpec&) const = default;
};
// The head's rigid turn about the neck at head_yaw / head_pitch / head_roll = +-1 (degrees, each
// in (0, 90]).
struct HeadSpec {
  float max_yaw_deg = 30.0f;
  float max_pitch_deg = 20.0f;
  float max_roll_deg = 15.0f;
  bool operator==(const HeadSpec&) const = default;
};

// A named configuration of rig parameters (an action unit, an ARKit shape): parameter name
// and value at full intensity.
using ParamConfig = std::vector<std::pair<std::string, float>>;

struct RigSpec {
  std::string name;
  // The face scale is the distance between these two landmarks (the inter-ocular distance).
  std::string scale_from = "right_eye_outer_corner";
  std::string scale_to = "left_eye_outer_corner";
  LinearModel linear_model = LinearModel::kWaters;
  CombineMode combine = CombineMode::kIndependent;
  std::vector<MuscleSpec> muscles;
  JawSpec jaw;
  TongueSpec tongue;
  EyesSpec eyes;
  HeadSpec head;
  // Direct expression parameters (brow arch, mouth width, ...), after the head's in the
  // rig's parameter list.
  std::vector<DirectSpec> direct;
  // FACS action units by number ("12") and ARKit blendshapes by name ("jawOpen"), each as
  // rig parameters at full intensity (expressions.h uses them).
  std::vector<std::pair<std::string, ParamConfig>> action_units;
  std::vector<std::pair<std::string, ParamConfig>> arkit;
  // Visemes by name ("PP", "aa": the 15 of VisemeNames() in expressions.h), each the mouth's
  // configuration at the centre of such a sound, as rig parameters.
  std::vector<std::pair<std::string, ParamConfig>> visemes;
  // Named groups of rig parameters ("mouth", "brows", ...), which timeline layers can be
  // limited to.
  std::vector<std::pair<std::string, std::vector<std::string>>> groups;
};

// Parses a rig file. Muscles and direct parameters marked "mirror": true also give their right
// twin (x flipped, "left" and "right" swapped in names and landmarks). Throws facies::Error naming
// the file, the muscle and the field: a missing field, Rf <= Rs, a zero-length muscle, a zone angle
// outside (0, 90] degrees, an unknown type or region.
RigSpec ParseRigSpec(std::string_view json_text, std::string_view source);
RigSpec ReadRigSpec(const std::filesystem::path& path);
// The rig file's text for a spec (what ParseRigSpec reads back to the same spec): a muscle or
// direct parameter whose right twin is its exact mirror image is written once, with
// "mirror": true; numbers as the shortest text that reads back to the same float.
std::string FormatRigSpec(const RigSpec& spec);
// The default rig of the built-in head (DataDir()/rigs/ict_default.json).
RigSpec DefaultRigSpec();

// A muscle's mirror image: name and points mirrored (its kind's Mirror: sphincter axes flipped
// so that u x v still points out of the face).
MuscleSpec Mirror(const MuscleSpec& m);
// A direct parameter's mirror image: name, centre and pivot mirrored, translation x flipped.
DirectSpec Mirror(const DirectSpec& d);

}  // namespace facies
