// Example expression shapes: a label (an ARKit name, an action unit) and where each vertex of
// a head goes, the measured targets a rig is calibrated and tested against.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "facies/core/mesh.h"

namespace facies {

struct ExampleShape {
  std::string label;  // as the source names it ("mouthSmile_L", "jawOpen", "AU12")
  Positions offsets;  // #V by 3, from the rest mesh
};

// Reads examples for `rest`: a shape index (JSON {"shape": [N, V, 3], "shapes": [N names]}
// with the float32 little-endian offsets in the .f32 file of the same stem, the ICT-FaceKit
// layout), or a folder of meshes named <label>.obj|.ply|.gltf|.glb, each the rest head posed
// (same vertex count), read as offsets. Throws facies::Error naming the file and field: a
// vertex count that is not the rest mesh's, a data file of the wrong size, a non-finite value.
std::vector<ExampleShape> ReadExampleShapes(const std::filesystem::path& path, const Mesh& rest);

// The shape index part of it, from its text and the data file's bytes (for the fuzzer).
std::vector<ExampleShape> ParseExampleShapes(std::string_view index_json, std::string_view data,
                                             std::string_view source, int num_vertices);

// The label in ARKit's spelling where it is one: "mouthSmile_L" -> "mouthSmileLeft",
// "browInnerUp_L" stays (ARKit's browInnerUp has no sides), "jawOpen" stays.
std::string ArkitLabel(std::string_view label);

}  // namespace facies
