// The Capture panel's calls: a capture project in the studio's project (docs/formats.md,
// "Capture projects") calibrated (SolveCapture, each reference point's residual per photo) and
// reconstructed (ReconstructHead: the personal head and its texture written in the project).
#pragma once

#include <nlohmann/json.hpp>

#include "studio/project_dir.h"

namespace facies::studio {

// {"path": capture project} -> {"photos": [{name, rms_px, residuals: {point: px}}], "points":
// {name: {rms_px, angle_deg, behind, small_angle}}, "warnings"}. Throws facies::Error with the
// reader's or the solver's message (fewer than six reference points in a photo, ...).
nlohmann::json SolveCaptureProject(const ProjectDir& project, const nlohmann::json& request);
// {"path", "output" (.glb, .gltf, .obj, .ply), "overwrite"} -> {"files", "landmarks", "fit",
// "warnings"}: the head (and its texture, a .png beside it, when photos have images).
nlohmann::json ReconstructCaptureProject(const ProjectDir& project, const nlohmann::json& request);

}  // namespace facies::studio
