// A head's colour texture from calibrated photos: every texel of the skin's UV layout is
// located on the surface, seen from each photo that sees it (a depth buffer per photo rules
// out what is hidden), and the photos are blended by how squarely they see it; what no photo
// saw is filled from its neighbourhood (push-pull: averages over ever coarser grids).
#pragma once

#include <vector>

#include "facies/core/camera.h"
#include "facies/core/image.h"
#include "facies/core/mesh.h"

namespace facies {

struct TexturePhoto {
  const Image* image = nullptr;  // not owned: must stay alive through the BakeTexture call
  Camera camera;                 // in the mesh's frame and units
};

struct TextureOptions {
  int size = 1024;          // the texture is size x size
  double min_cos = 0.3;     // ignore views more grazing than this (cosine to the normal)
  double weight_power = 2;  // blend weight cos^power
  void Check() const;       // throws facies::Error naming the field
};

struct TextureSummary {
  double seen = 0.0;    // fraction of the layout's texels that a photo saw
  double filled = 0.0;  // fraction filled from the neighbourhood
};

// Bakes the texture of the faces in `faces` (all when empty). Throws facies::Error when the
// mesh has no UVs, or a photo has no image.
Image BakeTexture(const Mesh& mesh, const std::vector<TexturePhoto>& photos,
                  const std::vector<int32_t>& faces = {}, const TextureOptions& options = {},
                  TextureSummary* summary = nullptr);

}  // namespace facies
