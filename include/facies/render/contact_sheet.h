// A labelled grid of images: the picture a rigger wants to check a rig at a glance.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "facies/core/image.h"
#include "facies/core/mesh.h"
#include "facies/render/renderer.h"
#include "facies/rig/pose_catalog.h"
#include "facies/rig/rig.h"

namespace facies {

// Tiles (all of one size) in rows of `columns`, each with its label written in the top-left
// corner (stb_easy_font, scaled 2x, white on a dark band).
Image ContactSheet(const std::vector<Image>& tiles, const std::vector<std::string>& labels,
                   int columns);

struct SheetOptions {
  RenderOptions render;  // each tile's size, camera and shading
  int columns = 6;
  std::function<void(int, int)> progress;  // (0, all) first, then (done, all) after each tile
};

// Each pose of the rig rendered and laid out with its label (CatalogPoses() gives the poses).
Image RenderPoseSheet(const Rig& rig, const std::vector<NamedPose>& poses,
                      const SheetOptions& options, Renderer* renderer);
// The same for meshes posed elsewhere (measured shapes beside the rig's).
Image RenderMeshSheet(const std::vector<Mesh>& meshes, const std::vector<std::string>& labels,
                      const SheetOptions& options, Renderer* renderer);

}  // namespace facies
