// A personal head from measured 3D landmarks (or any measured skin points: a motion-capture
// actor's markers): the morphable model's identity fitted to them
// (regularised least squares, alternating with a similarity transform: Blanz and Vetter
// 1999's idea on landmarks), then a smooth non-rigid correction (a polyharmonic radial basis
// function, r, with an affine part) so that the head passes through every measured point.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "facies/core/mesh.h"
#include "facies/model/morphable_head.h"

namespace facies {

struct MeasuredLandmark {
  std::string name;  // one of the 68 (facies info --landmarks)
  Eigen::Vector3d x;
};

// A measured point of the skin: where it lies on the head (vertices and weights summing to 1)
// and where it was measured.
struct MeasuredSurfacePoint {
  std::vector<int32_t> vertices;
  std::vector<float> weights;
  Eigen::Vector3d x;
};

struct FaceFitOptions {
  // The prior on the identity weights: lambda * |w|^2 is added to the squared landmark
  // distances (cm^2 in the model's frame). Larger keeps the face nearer the average.
  double regularization = 0.003;
  int iterations = 8;   // alternations of similarity and identity
  bool correct = true;  // the radial basis correction through the measured points
  void Check() const;   // throws facies::Error naming the field
};

struct FaceFitSummary {
  double rms_similarity = 0.0;  // landmark RMS after the similarity alone (measured units)
  double rms_model = 0.0;       // after the identity fit
  double rms_final = 0.0;       // after the correction (0 up to rounding when on)
  double scale = 1.0;           // measured units per model unit (cm)
  Eigen::VectorXf weights;      // the identity
  double seconds = 0.0;
  std::string BriefReport() const;
};

// The fitted head, in the measured points' frame and units, with the neutral head's
// topology, parts, UVs and landmarks (so `rig fit` and the default rig apply). Throws
// facies::Error for an unknown or repeated landmark name, or fewer than 4 landmarks.
Mesh FitPersonalHead(const MorphableHead& model, const std::vector<MeasuredLandmark>& landmarks,
                     const FaceFitOptions& options = {}, FaceFitSummary* summary = nullptr);
// The same fit to any skin points of the model's topology. Throws facies::Error for fewer than
// 4 points, a vertex out of range, weights that do not sum to 1 or a point not finite.
Mesh FitPersonalHead(const MorphableHead& model, const std::vector<MeasuredSurfacePoint>& points,
                     const FaceFitOptions& options = {}, FaceFitSummary* summary = nullptr);

// Moves every vertex of `mesh` by the smooth correction (the 3D biharmonic spline, r, with an
// affine part) that takes each skin point of `points` exactly to its measured x: a fit for
// heads of any topology. Throws facies::Error as above.
void WarpThroughPoints(const std::vector<MeasuredSurfacePoint>& points, Mesh* mesh);

}  // namespace facies
