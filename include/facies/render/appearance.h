// How the renderer draws a material of an untextured head: the palette of its looks
// (core/roles.h). A material with a look gets the look's appearance; one without keeps its own
// colour, opacity, specular and shininess. The renderer asks for looks, never material names.
#pragma once

#include "facies/core/mesh.h"

namespace facies {

struct Appearance {
  Vec3f color = Vec3f(0.75f, 0.72f, 0.70f);  // sRGB in [0, 1]
  float alpha = 1.0f;                        // 1 opaque, 0 not drawn
  float specular = 0.1f;                     // Blinn-Phong specular strength
  float shininess = 20.0f;                   // Blinn-Phong exponent
  // Wrap lighting: light reaches this far past the terminator (0 is Lambert), as light
  // scattered under the skin does; plastic has none.
  float wrap = 0.0f;

  bool operator==(const Appearance&) const = default;
};

// The palette entry of a look; Look::kNone gives the neutral grey of a mesh without materials.
Appearance AppearanceOf(Look look);
// A material's look's appearance, or (Look::kNone) its own values, with the specular and
// shininess raised to a small minimum so that no surface looks like felt.
Appearance AppearanceOf(const Material& material);

}  // namespace facies
