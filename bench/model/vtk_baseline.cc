#include "vtk_baseline.h"

#include <vtkFloatArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkMarchingCubes.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkSmartPointer.h>

#include <algorithm>

namespace facies::bench {

struct VtkGrid {
  vtkSmartPointer<vtkImageData> image;
};

void VtkGridDeleter::operator()(VtkGrid* grid) const { delete grid; }

VtkGridPtr MakeVtkGrid(const float* values, int nx, int ny, int nz, double spacing,
                       const double origin[3]) {
  vtkSMPTools::SetBackend("Sequential");
  VtkGridPtr grid(new VtkGrid{vtkSmartPointer<vtkImageData>::New()});
  grid->image->SetDimensions(nx, ny, nz);
  grid->image->SetSpacing(spacing, spacing, spacing);
  grid->image->SetOrigin(origin[0], origin[1], origin[2]);
  auto scalars = vtkSmartPointer<vtkFloatArray>::New();
  const vtkIdType count = static_cast<vtkIdType>(nx) * ny * nz;
  scalars->SetNumberOfTuples(count);
  std::copy(values, values + count, scalars->GetPointer(0));
  grid->image->GetPointData()->SetScalars(scalars);
  return grid;
}

namespace {

template <typename Filter>
size_t Contour(vtkImageData* image) {
  auto filter = vtkSmartPointer<Filter>::New();
  filter->SetInputData(image);
  filter->SetValue(0, 0.0);
  filter->ComputeNormalsOff();
  filter->ComputeGradientsOff();
  filter->ComputeScalarsOff();
  filter->Update();
  return static_cast<size_t>(filter->GetOutput()->GetNumberOfCells());
}

}  // namespace

size_t VtkContour(const VtkGrid& grid, bool flying_edges) {
  return flying_edges ? Contour<vtkFlyingEdges3D>(grid.image)
                      : Contour<vtkMarchingCubes>(grid.image);
}

}  // namespace facies::bench
