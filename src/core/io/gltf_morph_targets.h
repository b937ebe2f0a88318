// Private to core's glTF writer: how morph targets are stored. Each target is written the
// smallest way glTF 2.0 allows: not at all (an accessor without a buffer view is all zeros,
// 3.6.2.2), sparse (only the vertices it moves, 3.6.2.3) or dense; and on each primitive
// only when it moves one of the primitive's vertices (the others get the all-zero accessor:
// glTF needs the same number of targets on every primitive of a mesh, 3.7.2.2). Optionally the
// displacements are 16-bit integers (KHR_mesh_quantization).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "facies/core/mesh.h"
#include "io/gltf_model_builder.h"

namespace facies::internal {

// The grid step of quantized displacements: the smallest power of two 2^k with
// max |delta| <= 32767 * 2^k, so that a SHORT holds every displacement of every target. A
// power of two keeps positions / step * step exact, so the base mesh survives the change of
// scale bit for bit. 0 when no target moves anything (nothing to quantize).
double QuantizationStep(const Mesh& mesh);

// Adds every morph target of `mesh` to the builder and returns, per primitive, its targets'
// {"POSITION": accessor} maps. `vertex_of`: the mesh vertex of each glTF vertex; `uses`: per
// primitive, whether its triangles draw each glTF vertex. `step` 0: float displacements;
// else SHORT counts of `step` (the base positions must be divided by the same step).
std::vector<std::vector<std::map<std::string, int>>> AddMorphTargets(
    const Mesh& mesh, const std::vector<int32_t>& vertex_of,
    const std::vector<std::vector<bool>>& uses, double step, GltfModelBuilder* builder);

}  // namespace facies::internal
