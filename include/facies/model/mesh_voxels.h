// Meshes into voxel grids: the distance to the surface in a band around it (exact point-to-
// triangle distances), signed by scan conversion (the parity of crossings along rays) for
// closed meshes; Polygonise (implicit.h) turns a grid back into a mesh.
#pragma once

#include "facies/core/mesh.h"
#include "facies/model/implicit.h"

namespace facies {

struct MeshVoxelOptions {
  double spacing = 0.5;  // mesh units between samples
  int padding = 3;       // samples beyond the mesh's bounds on every side
  int band = 3;          // distances are exact within this many samples of the surface
  // Signed (negative inside, by ray parity: needs a closed mesh) or unsigned distance.
  bool signed_distance = true;
  void Check() const;  // throws facies::Error naming the field
};

// Samples beyond the band hold +-band * spacing. Throws facies::Error for an empty mesh or a
// grid over 512^3 samples.
VoxelGrid VoxelizeMesh(const Mesh& mesh, const MeshVoxelOptions& options = {});

}  // namespace facies
