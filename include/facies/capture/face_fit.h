// A personal head from measured 3D landmarks: the morphable model's identity fitted to them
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

}  // namespace facies
