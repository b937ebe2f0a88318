#include "facies/core/roles.h"

#include <gtest/gtest.h>

#include "facies/core/mesh.h"

namespace facies {
namespace {

TEST(RolesTest, NamesRoundTrip) {
  for (int i = 0; i <= static_cast<int>(PartRole::kSkull); ++i) {
    const auto role = static_cast<PartRole>(i);
    EXPECT_EQ(PartRoleFromString(ToString(role)), role);
  }
  for (int i = 0; i <= static_cast<int>(Look::kHidden); ++i) {
    const auto look = static_cast<Look>(i);
    EXPECT_EQ(LookFromString(ToString(look)), look);
  }
  for (Side side : {Side::kNone, Side::kLeft, Side::kRight}) {
    EXPECT_EQ(SideFromString(ToString(side)), side);
  }
  EXPECT_EQ(ToString(PartRole::kEyeball), "eyeball");
  EXPECT_EQ(ToString(Look::kTearFilm), "tear_film");
  EXPECT_EQ(PartRoleFromString("Eyeball"), std::nullopt);  // names are exact
  EXPECT_EQ(LookFromString(""), std::nullopt);
  EXPECT_EQ(SideFromString("up"), std::nullopt);
  EXPECT_EQ(SideNames(), "none, left, right");
  EXPECT_EQ(LookNames().substr(0, 22), "none, skin, lips, scle");
}

TEST(RolesTest, PartsAreFoundByRoleAndSide) {
  Mesh mesh;
  mesh.parts = {{"skin", {}, {}, PartRole::kFace},
                {"eye R", {}, {}, PartRole::kEyeball, Side::kRight},
                {"eye L", {}, {}, PartRole::kEyeball, Side::kLeft},
                {"unnamed", {}, {}}};
  EXPECT_EQ(mesh.FindPart(PartRole::kFace)->name, "skin");
  EXPECT_EQ(mesh.FindPart(PartRole::kEyeball, Side::kLeft)->name, "eye L");
  EXPECT_EQ(mesh.FindPart(PartRole::kEyeball, Side::kRight)->name, "eye R");
  EXPECT_EQ(mesh.FindPart(PartRole::kEyeball)->name, "eye R");  // any side: the first
  EXPECT_EQ(mesh.FindPart(PartRole::kFace, Side::kLeft), nullptr);
  EXPECT_EQ(mesh.FindPart(PartRole::kIris), nullptr);
  EXPECT_EQ(mesh.FindPart(PartRole::kNone), nullptr);  // a part without a role is not found
  EXPECT_EQ(mesh.FindPart("unnamed")->role, PartRole::kNone);
}

}  // namespace
}  // namespace facies
