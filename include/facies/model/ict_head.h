// The built-in head: the ICT-FaceKit neutral face (USC ICT, MIT licence), 26,719 vertices in
// centimetres, +y up, +z forward (the face looks toward +z), +x toward the subject's left.
// Its parts, materials and 68 landmarks (Multi-PIE order) are named here, so that the rest of
// facies refers to them by name, never by raw index, and its parts and materials get their
// roles and looks (core/roles.h) here, so that generic code asks for roles, not these names.
#pragma once

#include <array>
#include <filesystem>
#include <string_view>

#include "facies/core/mesh.h"

namespace facies {

inline constexpr int kIctHeadVertexCount = 26719;
inline constexpr int kIctHeadFaceCount = 26384;

// A part of the kit: contiguous, inclusive vertex and face ranges (the kit's README). Parts
// the README gives no faces for (first_face = -1) get the faces whose corners all lie in
// their vertex range.
struct IctPartRange {
  std::string_view name;
  int first_vertex;
  int last_vertex;
  int first_face = -1;
  int last_face = -1;
};

// Part names, as stored in Mesh::parts.
namespace ict_part {
inline constexpr std::string_view kFace = "face";               // the skin of the face
inline constexpr std::string_view kNarrowFace = "narrow_face";  // what expressions move most
inline constexpr std::string_view kHeadAndNeck = "head_and_neck";
inline constexpr std::string_view kMouthSocket = "mouth_socket";
inline constexpr std::string_view kEyeSocketLeft = "eye_socket_left";
inline constexpr std::string_view kEyeSocketRight = "eye_socket_right";
inline constexpr std::string_view kGumsAndTongue = "gums_and_tongue";
inline constexpr std::string_view kTeeth = "teeth";
inline constexpr std::string_view kUpperTeeth = "upper_teeth";
inline constexpr std::string_view kLowerTeeth = "lower_teeth";
inline constexpr std::string_view kEyeballLeft = "eyeball_left";
inline constexpr std::string_view kScleraLeft = "sclera_left";
inline constexpr std::string_view kIrisLeft = "iris_left";
inline constexpr std::string_view kEyeballRight = "eyeball_right";
inline constexpr std::string_view kScleraRight = "sclera_right";
inline constexpr std::string_view kIrisRight = "iris_right";
inline constexpr std::string_view kLacrimalFluidLeft = "lacrimal_fluid_left";
inline constexpr std::string_view kLacrimalFluidRight = "lacrimal_fluid_right";
inline constexpr std::string_view kEyeBlendLeft = "eye_blend_left";
inline constexpr std::string_view kEyeBlendRight = "eye_blend_right";
inline constexpr std::string_view kEyeOcclusionLeft = "eye_occlusion_left";
inline constexpr std::string_view kEyeOcclusionRight = "eye_occlusion_right";
inline constexpr std::string_view kEyelashesLeft = "eyelashes_left";
inline constexpr std::string_view kEyelashesRight = "eyelashes_right";
// The kit's vertices that move only rigidly with the skull (vertex_indices.json,
// idx_to_rigid_verts): not a range, so it is not in kIctParts.
inline constexpr std::string_view kRigid = "rigid";
}  // namespace ict_part

// The role of each of the kit's parts and the look of each of its materials (core/roles.h): the
// one place where the kit's names meet the generic vocabulary.
struct IctPartRole {
  std::string_view part;
  PartRole role;
  Side side = Side::kNone;
};
inline constexpr std::array<IctPartRole, 25> kIctPartRoles = {{
    {ict_part::kFace, PartRole::kFace},
    {ict_part::kNarrowFace, PartRole::kCentralFace},
    {ict_part::kHeadAndNeck, PartRole::kHeadAndNeck},
    {ict_part::kMouthSocket, PartRole::kMouthSocket},
    {ict_part::kEyeSocketLeft, PartRole::kEyeSocket, Side::kLeft},
    {ict_part::kEyeSocketRight, PartRole::kEyeSocket, Side::kRight},
    {ict_part::kGumsAndTongue, PartRole::kGumsAndTongue},
    {ict_part::kTeeth, PartRole::kTeeth},
    {ict_part::kUpperTeeth, PartRole::kUpperTeeth},
    {ict_part::kLowerTeeth, PartRole::kLowerTeeth},
    {ict_part::kEyeballLeft, PartRole::kEyeball, Side::kLeft},
    {ict_part::kScleraLeft, PartRole::kSclera, Side::kLeft},
    {ict_part::kIrisLeft, PartRole::kIris, Side::kLeft},
    {ict_part::kEyeballRight, PartRole::kEyeball, Side::kRight},
    {ict_part::kScleraRight, PartRole::kSclera, Side::kRight},
    {ict_part::kIrisRight, PartRole::kIris, Side::kRight},
    {ict_part::kLacrimalFluidLeft, PartRole::kTearFilm, Side::kLeft},
    {ict_part::kLacrimalFluidRight, PartRole::kTearFilm, Side::kRight},
    {ict_part::kEyeBlendLeft, PartRole::kEyeBlend, Side::kLeft},
    {ict_part::kEyeBlendRight, PartRole::kEyeBlend, Side::kRight},
    {ict_part::kEyeOcclusionLeft, PartRole::kEyeOcclusion, Side::kLeft},
    {ict_part::kEyeOcclusionRight, PartRole::kEyeOcclusion, Side::kRight},
    {ict_part::kEyelashesLeft, PartRole::kLashes, Side::kLeft},
    {ict_part::kEyelashesRight, PartRole::kLashes, Side::kRight},
    {ict_part::kRigid, PartRole::kSkull},
}};
struct IctMaterialLook {
  std::string_view material;
  Look look;
};
inline constexpr std::array<IctMaterialLook, 12> kIctMaterialLooks = {{
    {"M_Face", Look::kSkin},
    {"M_BackHead", Look::kSkin},
    {"M_ScleraLeft", Look::kSclera},
    {"M_ScleraRight", Look::kSclera},
    {"M_IrisLeft", Look::kIris},
    {"M_IrisRight", Look::kIris},
    {"M_Teeth", Look::kTeeth},
    {"M_GumsTongue", Look::kGums},
    {"M_EyeLashes", Look::kLashes},
    {"M_EyeOcclusion", Look::kEyeOcclusion},
    {"M_EyeBlend", Look::kHidden},  // untextured, the blend cards would show as skin patches
    {"M_LacrimalFluid", Look::kTearFilm},
}};

// Gives every part and material that has none (PartRole::kNone, Look::kNone) and one of the
// kit's names its role, side and look from the tables above; others are left as they are.
// How a head read from the kit's files, or from a file that stores no roles, gets them.
void AssignIctRoles(Mesh* mesh);

// The kit's parts (its README's table), in vertex order; nested parts follow their parent.
inline constexpr std::array<IctPartRange, 24> kIctParts = {{
    {ict_part::kFace, 0, 9408, 0, 9229},
    {ict_part::kNarrowFace, 0, 6705},
    {ict_part::kHeadAndNeck, 9409, 11247, 9230, 11143},
    {ict_part::kMouthSocket, 11248, 13293, 11144, 13225},
    {ict_part::kEyeSocketLeft, 13294, 13677, 13226, 13629},
    {ict_part::kEyeSocketRight, 13678, 14061, 13630, 14033},
    {ict_part::kGumsAndTongue, 14062, 17038, 14034, 17005},
    {ict_part::kTeeth, 17039, 21450, 17006, 21495},
    {ict_part::kUpperTeeth, 17039, 19246},
    {ict_part::kLowerTeeth, 19247, 21450},
    {ict_part::kEyeballLeft, 21451, 23020, 21496, 23093},
    {ict_part::kScleraLeft, 21451, 22220},
    {ict_part::kIrisLeft, 22221, 23020},
    {ict_part::kEyeballRight, 23021, 24590, 23094, 24691},
    {ict_part::kScleraRight, 23021, 23790},
    {ict_part::kIrisRight, 23791, 24590},
    {ict_part::kLacrimalFluidLeft, 24591, 24794, 24692, 24854},
    {ict_part::kLacrimalFluidRight, 24795, 24998, 24855, 25017},
    {ict_part::kEyeBlendLeft, 24999, 25022, 25018, 25032},
    {ict_part::kEyeBlendRight, 25023, 25046, 25033, 25047},
    {ict_part::kEyeOcclusionLeft, 25047, 25198, 25048, 25175},
    {ict_part::kEyeOcclusionRight, 25199, 25350, 25176, 25303},
    {ict_part::kEyelashesLeft, 25351, 26034, 25304, 25843},
    {ict_part::kEyelashesRight, 26035, 26718, 25844, 26383},
}};

// The 68 landmarks in Multi-PIE order. "Left" and "right" are the subject's own: the subject's
// right side is on the viewer's left in a front view (landmark 0, 36, 48 ...).
enum IctLandmark : int {
  kJawRight0 = 0,  // jawline from the subject's right ear down to the chin
  kJawRight1,
  kJawRight2,
  kJawRight3,
  kJawRight4,
  kJawRight5,
  kJawRight6,
  kJawRight7,
  kChin = 8,  // menton, bottom of the chin
  kJawLeft7,
  kJawLeft6,
  kJawLeft5,
  kJawLeft4,
  kJawLeft3,
  kJawLeft2,
  kJawLeft1,
  kJawLeft0 = 16,  // at the subject's left ear
  kRightBrowOuter = 17,
  kRightBrow1,
  kRightBrowCenter,
  kRightBrow3,
  kRightBrowInner,
  kLeftBrowInner = 22,
  kLeftBrow3,
  kLeftBrowCenter,
  kLeftBrow1,
  kLeftBrowOuter,
  kNoseBridgeTop = 27,
  kNoseBridge1,
  kNoseBridge2,
  kNoseTip,
  kNoseRightAla = 31,
  kNoseRightBase,
  kNoseBase /* subnasale */,
  kNoseLeftBase,
  kNoseLeftAla,
  kRightEyeOuterCorner = 36,
  kRightEyeUpperOuter,
  kRightEyeUpperInner,
  kRightEyeInnerCorner,
  kRightEyeLowerInner,
  kRightEyeLowerOuter,
  kLeftEyeInnerCorner = 42,
  kLeftEyeUpperInner,
  kLeftEyeUpperOuter,
  kLeftEyeOuterCorner,
  kLeftEyeLowerOuter,
  kLeftEyeLowerInner,
  kRightMouthCorner = 48,
  kUpperLipRightOuter,
  kUpperLipRightPeak,
  kUpperLipOuterCenter,
  kUpperLipLeftPeak,
  kUpperLipLeftOuter,
  kLeftMouthCorner,
  kLowerLipLeftOuter,
  kLowerLipLeft,
  kLowerLipOuterCenter,
  kLowerLipRight,
  kLowerLipRightOuter,
  kRightMouthInnerCorner = 60,
  kUpperLipInnerRight,
  kUpperLipInnerCenter,
  kUpperLipInnerLeft,
  kLeftMouthInnerCorner,
  kLowerLipInnerLeft,
  kLowerLipInnerCenter,
  kLowerLipInnerRight,
  kIctLandmarkCount = 68,
};

// snake_case name of a landmark ("left_eye_outer_corner"), as stored in Mesh::landmarks.
std::string_view IctLandmarkName(IctLandmark landmark);
// The kit's vertex of each landmark (its vertex_indices.json, idx_to_landmark_verts).
int IctLandmarkVertex(IctLandmark landmark);

// Loads the built-in head from the stored GLB in the data folder (DataDir()/head.glb): 26,719
// vertices in the kit's order, per-corner UVs, 12 materials, the parts and landmarks above,
// the roles and looks of AssignIctRoles, meters_per_unit 0.01. Throws facies::Error naming the file
// when it is missing or not the kit.
Mesh LoadBuiltinHead();
Mesh LoadBuiltinHead(const std::filesystem::path& data_dir);

// Builds the same head from the kit's own files (generic_neutral_mesh.obj, its MTL and
// vertex_indices.json in `kit_dir`): how head.glb is made (tools/bake_builtin_head) and checked
// against the kit.
Mesh BuildHeadFromKit(const std::filesystem::path& kit_dir);

}  // namespace facies
