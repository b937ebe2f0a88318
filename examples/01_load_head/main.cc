// Loads the built-in head, draws a new identity from the morphable model and saves it.
#include <cstdio>

#include "facies/core/io/mesh_io.h"
#include "facies/model/ict_head.h"
#include "facies/model/morphable_head.h"

int main() {
  const facies::Mesh head = facies::LoadBuiltinHead();
  const auto& tip = head.positions.row(facies::IctLandmarkVertex(facies::kNoseTip));
  std::printf("%d vertices, %zu parts; nose tip at z = %.2f cm\n", head.NumVertices(),
              head.parts.size(), tip.z());
  const facies::MorphableHead model = facies::MorphableHead::Load();
  facies::WriteMesh(model.Sample(/*seed=*/42), "new_identity.obj");
  std::printf("wrote new_identity.obj\n");
}
