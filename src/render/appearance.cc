#include "facies/render/appearance.h"

#include <algorithm>

namespace facies {

Appearance AppearanceOf(Look look) {
  switch (look) {
    case Look::kNone:
      return {Vec3f(0.75f, 0.72f, 0.70f), 1.0f, 0.2f, 30.0f};
    case Look::kSkin:
      return {Vec3f(0.80f, 0.61f, 0.51f), 1.0f, 0.10f, 18.0f, 0.45f};
    case Look::kLips:  // the skin tinted 85% toward the face paint's vermilion (0.70, 0.38, 0.37)
      return {Vec3f(0.715f, 0.4145f, 0.391f), 1.0f, 0.12f, 24.0f, 0.45f};
    case Look::kSclera:
      return {Vec3f(0.93f, 0.91f, 0.88f), 1.0f, 0.5f, 80.0f};
    case Look::kIris:
      return {Vec3f(0.30f, 0.42f, 0.52f), 1.0f, 0.6f, 90.0f};
    case Look::kCornea:
      return {Vec3f(0.92f, 0.94f, 0.96f), 0.08f, 1.0f, 150.0f};
    case Look::kTeeth:
      return {Vec3f(0.90f, 0.87f, 0.78f), 1.0f, 0.35f, 60.0f, 0.2f};
    case Look::kGums:
      return {Vec3f(0.66f, 0.30f, 0.32f), 1.0f, 0.35f, 40.0f, 0.35f};
    case Look::kLashes:
      return {Vec3f(0.10f, 0.07f, 0.05f), 0.6f, 0.05f, 10.0f};
    case Look::kEyeOcclusion:
      return {Vec3f(0.05f, 0.03f, 0.03f), 0.35f, 0.0f, 10.0f};
    case Look::kTearFilm:
      return {Vec3f(0.9f, 0.9f, 0.95f), 0.12f, 1.0f, 120.0f};
    case Look::kCut:
      return {Vec3f(0.62f, 0.30f, 0.30f), 1.0f, 0.05f, 8.0f};
    case Look::kHidden:
      return {Vec3f(0.8f, 0.6f, 0.5f), 0.0f, 0.0f, 10.0f};
  }
  return {};
}

Appearance AppearanceOf(const Material& m) {
  if (m.look != Look::kNone) return AppearanceOf(m.look);
  return {m.diffuse, m.opacity, std::max(m.specular.maxCoeff(), 0.05f),
          std::max(m.shininess, 4.0f)};
}

}  // namespace facies
