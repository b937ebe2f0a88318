// What every muscle kind (muscles/<kind>.h) is written against. A kind is a spec struct (what
// the rig file says, in face-scale units) and a placed struct (resolved on one head, in mesh
// units); muscle_models.h lists the kinds. Each kind provides, as overloads found by
// std::visit:
//   spec:   kType, Mirror(spec), Place(spec, frame, where), FitLayout(spec, travel),
//           FromFitValues(spec, x)
//   placed: Displacement(placed, p, n, k), Outline(placed)
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "facies/core/mesh.h"
#include "facies/rig/rig_point.h"

namespace facies {

// Which model the rig's linear muscles use (the rig file's `linear_model`): Waters 1987 or the
// simplified Lee et al. 1995.
enum class LinearModel { kWaters, kLee };

// Where muscles are placed: the rest mesh whose landmarks their points name, the face scale
// their lengths are given in, and the rig's linear model. The mesh must outlive the frame.
struct MuscleFrame {
  const Mesh* rest = nullptr;
  float face_scale = 1.0f;
  LinearModel linear_model = LinearModel::kWaters;
  // The landmark's rest position plus face_scale * offset (mesh units). Throws facies::Error
  // "<where>: unknown landmark '<name>'".
  Vec3f Resolve(const RigPoint& point, const std::string& where) const;
};

// Line segments in mesh units that draw a muscle in rigging views (Rig::MuscleOutline).
using MuscleSegments = std::vector<std::pair<Vec3f, Vec3f>>;

// The numbers the rig calibration fits for one muscle (rig_calibration.cc), as its kind lays
// them out: first the offsets of its points (x, y, z each), then its shape and strength; with
// the physiological bounds of each around the seed's value (lower == upper: held fixed).
struct MuscleFitLayout {
  MuscleFitLayout(std::vector<double> seed, int points);
  // Bounds the value at `i` to the seed's value +- `half`.
  void Around(int i, double half);
  // Bounds the value at `i` to [lo, hi], widened to hold the seed's value.
  void Range(int i, double lo, double hi);

  std::vector<double> values, lower, upper;
  int point_values = 0;  // how many leading values are point offsets (3 per point)
};

}  // namespace facies
