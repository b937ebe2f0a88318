// Meshes into voxel grids: the distance to the surface in a band around it (exact point-to-
// triangle distances), signed by scan conversion (the parity of crossings along rays) for
// closed meshes; Polygonise (marching_cubes.h) turns a grid back into a mesh.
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

struct VoxelsToMeshOptions {
  bool signed_distance = true;  // as the grid was made
  // An unsigned grid has no inside: its surface is the shell this many samples around the
  // mesh (both sides of it). Under sqrt(3) / 2 a thin part can fall between the samples.
  double shell = 0.9;
  // The mesh that was voxelised: each vertex is then put at the exact distance from it (its
  // surface, or the shell's), which the grid's linear interpolation only approximates. Not
  // owned; used only during the call.
  const Mesh* refine_to = nullptr;
};

// The way back: the grid polygonised (a signed grid's zero set, an unsigned one's shell).
Mesh MeshFromVoxels(const VoxelGrid& grid, const VoxelsToMeshOptions& options = {});

}  // namespace facies
