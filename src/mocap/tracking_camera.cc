#include "facies/mocap/tracking_camera.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/json_text.h"
#include "facies/core/limits.h"
#include "facies_internal/json_fields.h"

namespace facies {

namespace {

constexpr int kCameraVersion = 1;
constexpr int kCamerasVersion = 1;  // capture's calibrate output

using internal::Field;
using internal::Range;

const Range kFocal = Range::Above(0.0);
const Range kPixel = Range::Within(limits::kMaxCoordinate);
// Radial coefficients beyond this fold the image over itself within the frame.
const Range kRadial = Range::Within(1e3);

TrackingCamera SingleCamera(const Field& root) {
  root.Get("facies_camera").AsVersion(kCameraVersion);
  TrackingCamera out;
  out.width = static_cast<int>(root.Integer("width", 1, limits::kMaxImageSide, 0));
  out.height = static_cast<int>(root.Integer("height", 1, limits::kMaxImageSide, 0));
  Intrinsics& k = out.camera.intrinsics;
  k.fx = root.Number("fx", kFocal, std::nullopt, "a focal length in pixels");
  k.fy = root.Number("fy", kFocal, std::nullopt, "a focal length in pixels");
  // The principal point defaults to the image's centre when the size is given.
  k.cx =
      root.Number("cx", kPixel,
                  out.width > 0 ? std::optional<double>(out.width / 2.0) : std::nullopt, "pixels");
  k.cy = root.Number("cy", kPixel,
                     out.height > 0 ? std::optional<double>(out.height / 2.0) : std::nullopt,
                     "pixels");
  k.skew = root.Number("skew", kPixel, 0.0, "pixels");
  out.camera.distortion.k1 = root.Number("k1", kRadial, 0.0);
  out.camera.distortion.k2 = root.Number("k2", kRadial, 0.0);
  return out;
}

TrackingCamera FirstCalibratedCamera(const Field& root) {
  root.Get("facies_cameras").AsVersion(kCamerasVersion);
  const Field cameras = root.Get("cameras", "an array of cameras");
  if (!cameras.IsArray() || cameras.Size() == 0)
    cameras.Expected("an array of at least one camera");
  const Field camera = cameras.At(0);
  camera.Object("an object with \"K\"");
  const Field k_field = camera.Get("K", "[[fx, skew, cx], [0, fy, cy], [0, 0, 1]]");
  constexpr const char* kWhat = "[[fx, skew, cx], [0, fy, cy], [0, 0, 1]]";
  if (!k_field.IsArray() || k_field.Size() != 3) k_field.Expected(kWhat);
  Eigen::Matrix3d K;
  for (int r = 0; r < 3; ++r) K.row(r) = k_field.At(r).AsVector<3>(kWhat, kPixel, "pixels");
  // K as Intrinsics::K() writes it: upper triangular with K(2, 2) = 1.
  if (K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0) k_field.Expected(kWhat);
  TrackingCamera out;
  Intrinsics& k = out.camera.intrinsics;
  k.fx = K(0, 0);
  k.fy = K(1, 1);
  k.skew = K(0, 1);
  k.cx = K(0, 2);
  k.cy = K(1, 2);
  if (!kFocal.Contains(k.fx) || !kFocal.Contains(k.fy))
    k_field.Fail("focal lengths must be > 0 (K[0][0] and K[1][1])");
  if (const auto distortion = camera.Find("distortion")) {
    const Eigen::Vector2d d = distortion->AsVector<2>("[k1, k2]", kRadial, "coefficients");
    out.camera.distortion.k1 = d.x();
    out.camera.distortion.k2 = d.y();
  }
  return out;
}

}  // namespace

TrackingCamera TrackingCameraFromJson(std::string_view text, std::string_view source_view) {
  const std::string source(source_view);
  CheckJsonNesting(text, source);
  const nlohmann::json document = internal::ParseJson(text, source);
  const Field root(document, source);
  // The pose is not read: the solve finds the head in the camera's frame.
  if (root.Has("facies_camera")) return SingleCamera(root);
  if (root.Has("facies_cameras")) return FirstCalibratedCamera(root);
  throw Error(source +
              ": expected a camera ({\"facies_camera\": 1, \"fx\": ..} or the {\"facies_cameras\": "
              "1, \"cameras\": [..]} that facies calibrate writes)");
}

TrackingCamera ReadTrackingCamera(const std::filesystem::path& path) {
  return TrackingCameraFromJson(ReadFileToString(path), path.string());
}

TrackingCamera DefaultTrackingCamera(int width, int height, double horizontal_fov_deg) {
  if (width < 1 || width > limits::kMaxImageSide || height < 1 || height > limits::kMaxImageSide) {
    throw Error("tracking camera: a " + std::to_string(width) + " x " + std::to_string(height) +
                " image, expected sides from 1 to " + std::to_string(limits::kMaxImageSide) +
                " pixels");
  }
  if (!(horizontal_fov_deg >= 1.0 && horizontal_fov_deg <= 170.0)) {
    throw Error("tracking camera: a field of view of " + FormatNumber(horizontal_fov_deg) +
                " degrees, expected one in [1, 170]");
  }
  TrackingCamera out;
  out.width = width;
  out.height = height;
  Intrinsics& k = out.camera.intrinsics;
  // Square pixels; pixel centres at +0.5, so the image's centre is at (width / 2, height / 2).
  k.fx = k.fy = 0.5 * width / std::tan(0.5 * horizontal_fov_deg * std::numbers::pi / 180.0);
  k.cx = 0.5 * width;
  k.cy = 0.5 * height;
  return out;
}

}  // namespace facies
