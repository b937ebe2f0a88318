#include "framing.h"

#include <algorithm>
#include <cmath>

#include "facies/core/bounding_box.h"

namespace facies {
namespace internal {
namespace {

constexpr float kPi = static_cast<float>(M_PI);

// The preset (and orbit) framed around the mesh; its depth range from the distance to the target.
Framing FramePreset(const Mesh& mesh, const RenderOptions& options) {
  // Frame the face when the mesh has one, else everything.
  Box3f box;
  const Part* narrow = mesh.FindPart(PartRole::kCentralFace);
  const bool face_framed =
      options.camera == CameraPreset::kFace || options.camera == CameraPreset::kPortrait;
  if (face_framed && narrow != nullptr) {
    for (int32_t v : narrow->vertices) box.extend(mesh.positions.row(v).transpose());
  } else if (const Part* face = mesh.FindPart(PartRole::kFace)) {
    for (int32_t v : face->vertices) box.extend(mesh.positions.row(v).transpose());
  } else {
    box = BoundingBox(mesh.positions);
  }
  if (box.isEmpty()) box.extend(Vec3f::Zero());
  constexpr float kFovDeg = 25.0f;  // vertical field of view
  struct {
    Vec3f eye, target, up = Vec3f::UnitY();
  } camera;
  const Vec3f size = box.sizes();
  camera.target = box.center();
  float height = std::max(size.y(), 1e-6f);
  float yaw = 0.0f;
  switch (options.camera) {
    case CameraPreset::kFront:
      break;
    case CameraPreset::kThreeQuarterLeft:
      yaw = 35.0f;
      break;
    case CameraPreset::kThreeQuarterRight:
      yaw = -35.0f;
      break;
    case CameraPreset::kProfileLeft:
      yaw = 90.0f;
      break;
    case CameraPreset::kProfileRight:
      yaw = -90.0f;
      break;
    case CameraPreset::kMouth: {
      // Nose to chin, placed by points that hardly move (the nose's base, the outer eye
      // corners) so that the framing does not follow the lips from pose to pose.
      const Landmark* nose = mesh.FindLandmark("nose_base");
      const Landmark* left = mesh.FindLandmark("left_eye_outer_corner");
      const Landmark* right = mesh.FindLandmark("right_eye_outer_corner");
      if (nose != nullptr && left != nullptr && right != nullptr) {
        const float scale =
            (mesh.positions.row(left->vertex) - mesh.positions.row(right->vertex)).norm();
        camera.target = Vec3f(mesh.positions.row(nose->vertex)) - Vec3f(0.0f, 0.33f * scale, 0.0f);
        height = 0.85f * scale;
      } else {
        camera.target = box.center() - Vec3f(0.0f, 0.22f * size.y(), 0.0f);
        height = 0.3f * size.y();
      }
      break;
    }
    case CameraPreset::kFace:
      height *= 0.92f;  // the box is the face itself
      break;
    case CameraPreset::kPortrait:
      // The face half the frame's height, a little above the middle, the shoulders below.
      camera.target.y() -= 0.2f * size.y();
      height *= 1.7f / 1.12f;
      break;
  }
  if (options.camera != CameraPreset::kMouth && !face_framed) {
    camera.target.y() += 0.08f * size.y();  // the face, not the neck, at the centre
    height *= 0.75f;
  }
  yaw += options.orbit_yaw;
  const float pitch = options.orbit_pitch * kPi / 180.0f, y = yaw * kPi / 180.0f;
  const Vec3f direction(std::sin(y) * std::cos(pitch), std::sin(pitch),
                        std::cos(y) * std::cos(pitch));
  const float aspect = static_cast<float>(options.width) / static_cast<float>(options.height);
  // The mouth's framing is its own; the others also fit the face's width.
  const float width = options.camera == CameraPreset::kMouth ? 0.0f : std::max(size.x(), size.z());
  const float fit = std::max(0.5f * height, 0.5f * width * 0.8f / aspect);
  const float distance = fit * 1.12f / std::tan(kFovDeg * kPi / 360.0f) + 0.5f * size.z();
  camera.eye = camera.target + distance * direction;
  Intrinsics k;
  k.fy = k.fx = 0.5 * options.height / std::tan(kFovDeg * kPi / 360.0);
  k.cx = 0.5 * options.width;
  k.cy = 0.5 * options.height;
  return {Camera::LookAt(k, camera.eye.cast<double>(), camera.target.cast<double>(),
                         camera.up.cast<double>()),
          0.05f * distance, 5.0f * distance};
}

// The pinhole; its depth range from the mesh's bounding sphere.
Framing FramePinhole(const Mesh& mesh, const Camera& camera) {
  const Box3f box = BoundingBox(mesh.positions);
  const float depth = static_cast<float>(camera.ToCamera(box.center().cast<double>()).z());
  const float radius = 0.5f * box.diagonal().norm();
  const float far = std::max(1e-3f, depth + 2.0f * radius);
  const float near = std::max(1e-3f * far, depth - 2.0f * radius);
  return {camera, near, far};
}

}  // namespace

Framing Frame(const Mesh& mesh, const RenderOptions& options) {
  return options.pinhole ? FramePinhole(mesh, *options.pinhole) : FramePreset(mesh, options);
}

Eigen::Matrix4f GlView(const Camera& camera) {
  Eigen::Matrix4f camera_from_world = Eigen::Matrix4f::Identity();
  camera_from_world.topLeftCorner<3, 3>() = camera.rotation.cast<float>();
  camera_from_world.topRightCorner<3, 1>() = camera.translation.cast<float>();
  return Eigen::Vector4f(1, -1, -1, 1).asDiagonal() * camera_from_world;
}

Eigen::Matrix4f GlProjection(const Framing& framing, int width, int height) {
  const Intrinsics& k = framing.camera.intrinsics;
  const float w = static_cast<float>(width), h = static_cast<float>(height);
  const float near = framing.near, far = framing.far;
  Eigen::Matrix4f projection = Eigen::Matrix4f::Zero();
  projection(0, 0) = 2.0f * static_cast<float>(k.fx) / w;
  projection(0, 1) = -2.0f * static_cast<float>(k.skew) / w;
  projection(0, 2) = 1.0f - 2.0f * static_cast<float>(k.cx) / w;
  projection(1, 1) = 2.0f * static_cast<float>(k.fy) / h;
  projection(1, 2) = 2.0f * static_cast<float>(k.cy) / h - 1.0f;
  projection(2, 2) = -(far + near) / (far - near);
  projection(2, 3) = -2.0f * far * near / (far - near);
  projection(3, 2) = -1.0f;
  return projection;
}

}  // namespace internal

Camera FrameCamera(const Mesh& mesh, const RenderOptions& options) {
  return internal::Frame(mesh, options).camera;
}

}  // namespace facies
