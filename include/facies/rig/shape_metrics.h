// How close a rig-made expression shape is to a measured one: the whole-face direction and
// size, and the local shape (landmarks, motion along the skin normal) that a cosine misses (a
// single smooth bump moved the right way scores 0.95 on a smile).
#pragma once

#include <string>
#include <vector>

#include "facies/core/mesh.h"

namespace facies {

// Where and how to compare. Distances are in mesh units; mm_per_unit converts the thresholds
// (10 for the built-in head, in centimetres).
struct ShapeArea {
  std::vector<int32_t> vertices;   // the face area (sorted)
  std::vector<int32_t> landmarks;  // vertex of each landmark
  std::vector<std::string> landmark_names;
  Positions normals;  // rest normals, #V by 3
  float mm_per_unit = 10.0f;
};

// A head's area: the part with the central_face role (else the face, else every vertex;
// core/roles.h), the mesh's landmarks and its rest normals.
ShapeArea FaceShapeArea(const Mesh& rest, float mm_per_unit = 10.0f);

struct ShapeComparison {
  double cosine = 0.0;     // of the two displacement fields over the area
  double magnitude = 0.0;  // |made| / |target| over the area
  double rms_error_mm = 0.0;
  double max_target_mm = 0.0;  // the largest target displacement in the area
  // Landmarks the target moves by more than 2 mm, and those the made shape puts within
  // max(1.5 mm, 20% of the landmark's target displacement) of the target position.
  int landmarks_moved = 0;
  int landmarks_within = 0;
  std::string worst_landmark;  // the one furthest outside its tolerance (or the furthest)
  double worst_landmark_mm = 0.0;
  double worst_tolerance_mm = 0.0;
  // Vertices the target moves by more than 0.5 mm, and the fraction of them whose motion along
  // the rest normal has the target's sign (1 when none move).
  int normal_vertices = 0;
  double normal_agreement = 1.0;

  // The test's targets: cosine >= 0.9, magnitude 0.8-1.25x, every moved landmark within its
  // tolerance and >= 80% normal-sign agreement.
  bool Passes() const;
};

ShapeComparison CompareShapes(const ShapeArea& area, const Positions& made,
                              const Positions& target);

}  // namespace facies
