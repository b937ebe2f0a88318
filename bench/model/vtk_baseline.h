// VTK's contouring as the marching-cubes benchmark's outside baseline. Built as C++17 in a file
// of its own (VTK 9.1's vtkSMPTools.h is not valid C++20), so this header uses no facies type.
#pragma once

#include <cstddef>
#include <memory>

namespace facies::bench {

struct VtkGrid;
struct VtkGridDeleter {
  void operator()(VtkGrid* grid) const;
};
using VtkGridPtr = std::unique_ptr<VtkGrid, VtkGridDeleter>;

// A copy of the samples (x fastest) as a vtkImageData; VTK set to one thread (its sequential
// backend).
VtkGridPtr MakeVtkGrid(const float* values, int nx, int ny, int nz, double spacing,
                       const double origin[3]);
// The triangles of the iso-surface at 0 by vtkFlyingEdges3D (or vtkMarchingCubes), without
// normals, gradients or scalars, as Polygonise makes it.
size_t VtkContour(const VtkGrid& grid, bool flying_edges);

}  // namespace facies::bench
