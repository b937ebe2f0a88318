// The camera a face tracker's video was filmed with, for the monocular solve: intrinsics and
// distortion (the pose is the identity: the solve finds the head in the camera's frame).
#pragma once

#include <filesystem>
#include <string_view>

#include "facies/core/camera.h"

namespace facies {

struct TrackingCamera {
  Camera camera;              // rotation identity, translation zero
  int width = 0, height = 0;  // pixels; 0 when the file does not say
};

// {"facies_camera": 1, "width": 1280, "height": 720, "fx": .., "fy": .., "cx": .., "cy": ..,
//  optional "k1", "k2", "skew"}, or a capture project's calibrated cameras
// ({"facies_cameras": 1, ...}: its first camera's intrinsics and distortion). Throws
// facies::Error naming the file and the field.
TrackingCamera ReadTrackingCamera(const std::filesystem::path& path);
TrackingCamera TrackingCameraFromJson(std::string_view text, std::string_view source);
// A pinhole camera for a video of that size with the given horizontal field of view (degrees),
// principal point at the centre: what the solve assumes when no camera is given.
TrackingCamera DefaultTrackingCamera(int width, int height, double horizontal_fov_deg = 50.0);

}  // namespace facies
