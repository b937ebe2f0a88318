// The JSON documents a capture's results are written as (docs/formats.md, "Capture
// projects"): the calibrated cameras (`facies calibrate -o`) and the triangulated points
// (`facies triangulate -o`), as text for the caller to write or send.
#pragma once

#include <string>
#include <vector>

#include "facies/capture/capture_project.h"
#include "facies/capture/two_photo.h"

namespace facies {

// {"facies_cameras": 1, "cameras": [{"photo", "K", "R", "t", "distortion", "P", "rms_px"}]},
// one camera per photo of the project (R, t: camera_from_world; matrices as arrays of rows).
std::string CamerasDocument(const CaptureProject& project, const CaptureSolution& solution);

// {"facies_points": 1, "points": {name: {"x", "rms_px", "angle_deg", "flags"}}}: the
// solution's triangulated points (flags: "behind", "small_angle").
std::string PointsDocument(const CaptureSolution& solution);

// {"facies_points": 1, "units": "front-photo pixels", "points": {name: {"x"}}}: the two-photo
// method's points (`points` and `result` as TwoPhotoReconstruct took and gave them).
std::string PointsDocument(const std::vector<TwoPhotoPoint>& points, const TwoPhotoResult& result);

}  // namespace facies
