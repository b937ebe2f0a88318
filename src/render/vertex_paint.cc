#include "facies/render/vertex_paint.h"

#include "scene.h"

namespace facies {

std::vector<float> VertexPaint(const Mesh& mesh) {
  internal::Scene scene;
  scene.Update(mesh);
  return std::move(scene.colors);
}

}  // namespace facies
