// Where the built-in assets (the ICT-FaceKit head, its identity modes) are found.
#pragma once

#include <filesystem>

namespace facies {

// The data folder: $FACIES_DATA_DIR when set, else the data installed beside the running
// program (<bin>/../share/facies, so an installed or moved prefix finds its own), else the
// source tree's data/ when it exists (a build that was not installed), else the configured
// install prefix's share/facies. Throws facies::Error when none of them holds the built-in
// head.
std::filesystem::path DataDir();

}  // namespace facies
