// Rig calibration: fitting a muscle rig's own parameters (attachments, zones, fall-offs,
// strengths, sliding and bulging; sphincter centres, sizes, squeeze and protrusion) and each
// label's recipe (its bounded muscle activations) so that the muscles reproduce measured
// example shapes, by nonlinear least squares (Ceres) with anatomical priors. The deformation
// stays muscle-made: no example offset enters the rig.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "facies/core/mesh.h"
#include "facies/rig/example_shapes.h"
#include "facies/rig/rig.h"
#include "facies/rig/rig_spec.h"
#include "facies/rig/shape_metrics.h"

namespace facies {

struct RigCalibrationOptions {
  int max_iterations = 100;
  int threads = 1;  // the result does not depend on it
  // How far each attachment (bone, skin end, sphincter centre) may move from the seed rig's,
  // face-scale units each way (0.12 of the inter-ocular distance is about 1 cm): the seed
  // places the bony ends on the skull, and the fit keeps them there.
  float attachment_travel = 0.12f;
  bool fit_geometry = true;  // false: the recipes only
  // Called after each iteration with its number and the cost (for a progress line).
  std::function<void(int iteration, double cost)> progress;
};

// A label's recipe in a rig: the ARKit shape of that name (ARKit's or the kit's spelling,
// "mouthSmile_L" is mouthSmileLeft), one side of an unsided one ("browInnerUp_L": its left
// muscles), an action unit ("AU6", "cheekRaiser_L" is AU6's left side). nullopt when the rig has
// none (the label is not modelled).
std::optional<ParamConfig> LabelRecipe(const RigSpec& spec, std::string_view label);

// The rig's shape (posed minus rest) for a label, as an example of that label is measured
// (mouthClose over jawOpen); nullopt when the rig has no recipe for it.
std::optional<Positions> RigShapeForLabel(const Rig& rig, std::string_view label);

struct ShapeReport {
  std::string label;
  bool modelled = false;  // the rig has a recipe for it
  bool fitted = false;    // its recipe moves muscles, so the calibration fitted it
  ShapeComparison before, after;
};

// Each example compared with the rig's shape for its label (the `before` fields).
std::vector<ShapeReport> CompareWithExamples(const Rig& rig,
                                             const std::vector<ExampleShape>& examples,
                                             const ShapeArea& area);

struct RigCalibrationSummary {
  std::vector<ShapeReport> shapes;
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  int num_parameters = 0, num_residuals = 0;
  double seconds = 0.0;
  std::string termination;  // Ceres' termination type ("CONVERGENCE") and its message
  std::string message;
  // Ceres-like one-paragraph report, and the per-shape table (error before and after, cosine,
  // magnitude, worst landmark, normal-sign agreement).
  std::string BriefReport() const;
  std::string Table() const;
};

struct CalibratedRig {
  RigSpec spec;
  RigCalibrationSummary summary;
};

// Fits `seed` on `head` to the examples. Left/right twins stay mirror images (the left one is
// fitted), midline muscles stay on the midline, masks stay, every parameter stays in its
// physiological range; each fitted ARKit shape's recipe is refitted (activations that the seed
// gives 1 stay 1, setting each muscle's strength; others in the muscle's range, small ones
// dropped), and the action units that are an ARKit shape's (AU1 browInnerUp, AU4 browDown, AU6
// cheekRaiser, AU10 mouthUpperUp, AU12 mouthSmile, AU15 mouthFrown, AU16 mouthLowerDown, AU17
// mouthShrugLower, AU20 mouthStretch, AU24 mouthPress) take its recipe. Deterministic.
CalibratedRig CalibrateRig(const RigSpec& seed, const Mesh& head,
                           const std::vector<ExampleShape>& examples,
                           const RigCalibrationOptions& options = {});

}  // namespace facies
