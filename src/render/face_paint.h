// Skin details an untextured head lacks, painted into the renderer's per-vertex colours so that
// expressions read: the lips' vermilion, the eyebrows, the mouth's dark interior. They are
// placed by the 68 landmarks in texture space, so they stay on the same skin in every pose.
#pragma once

#include <vector>

#include "facies/core/mesh.h"

namespace facies::internal {

// `rgba` holds 4 floats per vertex (sRGB, alpha); vertices are tinted in place. Finds the
// parts by role (the face, mouth socket, teeth, gums and tongue); needs texture coordinates
// and the landmarks by name for the lips and brows, and does without what is missing.
void PaintFaceDetails(const Mesh& mesh, std::vector<float>* rgba);

}  // namespace facies::internal
