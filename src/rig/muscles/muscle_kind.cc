#include "facies/rig/muscles/muscle_kind.h"

#include <algorithm>

#include "facies/core/error.h"

namespace facies {

Vec3f MuscleFrame::Resolve(const RigPoint& point, const std::string& where) const {
  const Landmark* landmark = rest->FindLandmark(point.landmark);
  if (landmark == nullptr) {
    throw Error(where + ": unknown landmark '" + point.landmark + "'");
  }
  return Vec3f(rest->positions.row(landmark->vertex)) + face_scale * point.offset;
}

MuscleFitLayout::MuscleFitLayout(std::vector<double> seed, int points)
    : values(std::move(seed)), lower(values), upper(values), point_values(points) {}

void MuscleFitLayout::Around(int i, double half) {
  lower[i] = values[i] - half;
  upper[i] = values[i] + half;
}

void MuscleFitLayout::Range(int i, double lo, double hi) {
  lower[i] = std::min(lo, values[i]);
  upper[i] = std::max(hi, values[i]);
}

}  // namespace facies
