// A labelled grid of images: the picture a rigger wants to check a rig at a glance.
#pragma once

#include <string>
#include <vector>

#include "facies/core/image.h"

namespace facies {

// Tiles (all of one size) in rows of `columns`, each with its label written in the top-left
// corner (stb_easy_font, scaled 2x, white on a dark band).
Image ContactSheet(const std::vector<Image>& tiles, const std::vector<std::string>& labels,
                   int columns);

}  // namespace facies
