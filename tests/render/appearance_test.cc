#include "facies/render/appearance.h"

#include <gtest/gtest.h>

namespace facies {
namespace {

TEST(AppearanceTest, ALookGivesItsPaletteEntry) {
  Material material{"anything", Vec3f(0.1f, 0.9f, 0.1f), Vec3f::Zero(), 0.0f, 0.5f, ""};
  material.look = Look::kSkin;
  const Appearance skin = AppearanceOf(material);
  EXPECT_EQ(skin, AppearanceOf(Look::kSkin));  // the material's own colour is not used
  EXPECT_EQ(skin.color, Vec3f(0.80f, 0.61f, 0.51f));
  EXPECT_GT(skin.wrap, 0.0f);  // skin is wrap-lit
  EXPECT_EQ(AppearanceOf(Look::kHidden).alpha, 0.0f);
  EXPECT_LT(AppearanceOf(Look::kTearFilm).alpha, 0.5f);
  EXPECT_EQ(AppearanceOf(Look::kTeeth).alpha, 1.0f);
}

TEST(AppearanceTest, WithoutALookTheMaterialKeepsItsOwnValues) {
  const Material material{"x", Vec3f(0.1f, 0.9f, 0.1f), Vec3f(0.3f, 0.2f, 0.1f), 64.0f, 0.5f, ""};
  const Appearance own = AppearanceOf(material);
  EXPECT_EQ(own.color, material.diffuse);
  EXPECT_EQ(own.alpha, 0.5f);
  EXPECT_EQ(own.specular, 0.3f);
  EXPECT_EQ(own.shininess, 64.0f);
  EXPECT_EQ(own.wrap, 0.0f);
  // A matte material still gets a little highlight.
  const Appearance matte = AppearanceOf(Material{});
  EXPECT_EQ(matte.specular, 0.05f);
  EXPECT_EQ(matte.shininess, 4.0f);
}

}  // namespace
}  // namespace facies
