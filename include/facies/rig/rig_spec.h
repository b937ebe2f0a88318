// The rig file: what moves a face, written against named landmarks and the face scale so that
// one rig fits any head whose landmarks are known (docs/formats.md, "Rig files").
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "facies/core/types.h"

namespace facies {

inline constexpr int kRigSpecVersion = 1;

// A point of the rig: a landmark's position plus an offset in face-scale units, in the head's
// frame (+x the subject's left, +y up, +z forward).
struct RigPoint {
  std::string landmark;
  Vec3f offset = Vec3f::Zero();
  bool operator==(const RigPoint&) const = default;
};

enum class MuscleType { kLinear, kSphincter, kSheet, kRoll };
// Which linear-muscle model the rig uses (muscle_models.h).
enum class LinearModel { kWaters, kLee };
// How contractions combine: each from the rest pose and summed (order does not matter), or
// each applied to the mesh the previous one left, in file order (Waters' original).
enum class CombineMode { kIndependent, kSequential };
// The skin a muscle may move, on top of its parts (face_regions.h).
enum class MuscleRegion { kFace, kUpperLip, kLowerLip };

const char* ToString(MuscleType value);
const char* ToString(LinearModel value);
const char* ToString(CombineMode value);
const char* ToString(MuscleRegion value);

struct MuscleSpec {
  std::string name;
  MuscleType type = MuscleType::kLinear;
  MuscleRegion region = MuscleRegion::kFace;
  std::vector<std::string> parts = {"face"};  // mesh parts it may move (all, if the mesh has none)
  float min = 0.0f, max = 1.0f;               // contraction range

  // Linear muscles (Waters 1987 / Lee et al. 1995).
  RigPoint bone, skin;
  float zone_angle_deg = 30.0f;  // Omega, in (0, 90]
  float rs = 1.0f;               // fall-off start, in muscle lengths (|skin - bone|) from bone
  float rf = 1.4f;               // fall-off finish, in muscle lengths, > rs
  float max_pull = 0.05f;        // displacement at full contraction, face-scale units
  float lee_spring = 1.0f;       // k of Lee's f(x, k)
  // Fall-off exponents (muscle_models.h): 1 and 1 is Waters' 1987 formula, the default 2 and 2
  // is C1 at the cone edge and at rf. In [1, 8].
  float angular_power = 2.0f, radial_power = 2.0f;
  float slide = 0.0f;  // fraction of the pull's normal part the skin slides off, in [0, 1]
  float bulge = 0.0f;  // motion along the skin normal at full contraction, face-scale units

  // Sheet muscles (and sphincters, for their size): `skin` is the insertion zone's centre,
  // `bone` gives the fibres' direction (from skin toward bone), semi_a across the fibres and in
  // depth, semi_b along them (face-scale units); max_pull, slide and bulge as for a linear one.

  // Sphincter muscles.
  RigPoint centre;
  Vec3f axis_u = Vec3f::UnitX();       // direction of semi-axis a (head frame, need not be unit)
  Vec3f axis_v = Vec3f::UnitY();       // direction of semi-axis b (made orthogonal to axis_u)
  float semi_a = 0.3f, semi_b = 0.2f;  // face-scale units
  float squeeze = 0.3f;     // fraction of the way to the centre at f = 1; negative pushes out
  float protrusion = 0.0f;  // face-scale units along axis_u x axis_v

  // Roll muscles: `centre` on the roll axis (the lip's root), `axis_u` its direction, semi_a
  // along it and semi_b around it (face-scale units), and the turn at full contraction.
  float roll_deg = 0.0f;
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

// The mirror image of a name or landmark: "left" and "right" swapped ("" when it has neither).
std::string MirrorName(std::string_view name);
// A point's mirror image: the mirrored landmark (the same one on the midline), x flipped.
RigPoint MirrorPoint(const RigPoint& point);
// A muscle's mirror image: name and points mirrored, sphincter axes flipped so that u x v still
// points out of the face.
MuscleSpec Mirror(const MuscleSpec& m);
// A direct parameter's mirror image: name, centre and pivot mirrored, translation x flipped.
DirectSpec Mirror(const DirectSpec& d);

}  // namespace facies
