// The colours the renderer paints an untextured head with, per vertex: each material's look,
// the eyes (pupil, iris and limbal ring by the angle from the eye's axis) and the face paint
// (brows, lips). For front ends that draw the head themselves (the studio's three.js view), so
// that it looks as `facies render` draws it.
#pragma once

#include <vector>

#include "facies/core/mesh.h"

namespace facies {

// 4 floats per vertex, #V * 4: sRGB in [0, 1] and coverage (below 0.5 the vertex is cut: the
// renderer does not draw there, as at the clear cornea in front of the iris).
std::vector<float> VertexPaint(const Mesh& mesh);

}  // namespace facies
