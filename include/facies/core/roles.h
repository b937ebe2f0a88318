// The roles of a head's parts and the looks of its materials: what generic code (the rig's
// eyes and regions, the renderer's palette and face paint) asks a mesh for, instead of one
// head's names. A mesh declares them in Part::role / Part::side and Material::look (stored in
// the facies record, docs/formats.md); the built-in head's come from the kit's names
// (model/ict_head.h, AssignIctRoles).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace facies {

// What a part of a head is. One part per role and side; the first one found is used.
enum class PartRole : uint8_t {
  kNone,           // none declared (AssignIctRoles infers it from the kit's part names)
  kFace,           // the facial skin the muscles move (lids, lips, brows)
  kCentralFace,    // the middle of the face, which expressions move most (shape comparisons)
  kHeadAndNeck,    // the rest of the outer skin: scalp, back of the head, neck; never moves
  kMouthSocket,    // the lining of the mouth
  kEyeSocket,      // the skin around an eyeball, inside the lids
  kGumsAndTongue,  // follow the nearer row of teeth; the tongue slides out
  kTeeth,          // all the teeth (may hold the upper and lower teeth parts)
  kUpperTeeth,     // fixed to the skull
  kLowerTeeth,     // move with the jaw
  kEyeball,        // everything that turns with the gaze
  kSclera,         // the eye's white, whose sphere gives the eye's centre; its front cap is clear
  kIris,           // inside the sclera, seen through its clear cap
  kTearFilm,       // the thin wet layer along the lid margin
  kEyeBlend,       // the cards that blend the eye's corners
  kEyeOcclusion,   // the soft shadow over the eye's corners
  kLashes,         // the lash cards, which follow the lids
  kSkull,          // vertices that move only rigidly with the skull
};

// The subject's own side of a paired part (eyes, lashes): left is +x on the built-in head.
enum class Side : uint8_t { kNone, kLeft, kRight };

// How a material looks where there is no texture: the renderer's palette (render/
// appearance.h). kNone draws the material's own colour, opacity, specular and shininess.
enum class Look : uint8_t {
  kNone,
  kSkin,    // wrap-lit (light scattered under the skin)
  kLips,    // the vermilion, as the face paint tints the lips of a skin material
  kSclera,  // the eye's white
  kIris,    // darkened toward a pupil by the renderer's eye paint
  kCornea,  // clear, with a sharp highlight
  kTeeth,
  kGums,          // gums and tongue
  kLashes,        // dark, partly see-through cards
  kEyeOcclusion,  // a soft see-through shadow
  kTearFilm,      // almost clear, glossy
  kCut,           // the face of a cut through the head (a section view): matte tissue
  kHidden,        // not drawn
};

std::string_view ToString(PartRole role);
std::string_view ToString(Side side);
std::string_view ToString(Look look);
// The value of a name ToString gives, or nullopt.
std::optional<PartRole> PartRoleFromString(std::string_view name);
std::optional<Side> SideFromString(std::string_view name);
std::optional<Look> LookFromString(std::string_view name);
// Every name, comma separated, for error messages: "none, face, central_face, ...".
std::string PartRoleNames();
std::string SideNames();
std::string LookNames();

}  // namespace facies
