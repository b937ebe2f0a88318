// The offscreen renderer: OpenGL 3.3 core through EGL (libepoxy as the loader), on a GPU where
// there is one and Mesa's llvmpipe where there is not. It draws meshes; it knows nothing of
// rigs or timelines.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "facies/core/image.h"
#include "facies/core/mesh.h"

namespace facies {

enum class Shading {
  kFlat,     // one normal per triangle
  kGouraud,  // lighting per vertex, interpolated (Parke's first faces)
  kPhong,    // lighting per pixel
};
const char* ToString(Shading shading);
// Throws facies::Error listing the names.
Shading ShadingFromString(const std::string& name);

enum class CameraPreset {
  kFront,
  kThreeQuarterLeft,
  kThreeQuarterRight,
  kProfileLeft,
  kProfileRight,
  kMouth,
  kFace,     // brows to chin filling the frame (the "narrow_face" part), to read expressions
  kPortrait  // head and shoulders, the face about half the frame's height (a talking head)
};
const char* ToString(CameraPreset camera);  // "front", "three-quarter-left", ...
// Also accepts "three-quarter" (left) and "profile" (left). Throws facies::Error.
CameraPreset CameraPresetFromString(const std::string& name);

// A line drawn over the shaded mesh, unoccluded (muscle vectors and zones when rigging).
struct OverlayLine {
  Vec3f from, to;
  Vec3f color = Vec3f(1.0f, 0.3f, 0.2f);
};

// A calibrated pinhole camera (photogrammetry's convention: camera x right, y down, z
// forward; intrinsics in pixels, y measured down from the top row).
struct PinholeCamera {
  Eigen::Matrix4f camera_from_world = Eigen::Matrix4f::Identity();
  float fx = 1000.0f, fy = 1000.0f, cx = 256.0f, cy = 256.0f;
};

struct RenderOptions {
  int width = 512;
  int height = 512;
  Shading shading = Shading::kPhong;
  CameraPreset camera = CameraPreset::kPortrait;
  // Orbit around the framed target, degrees (yaw toward the subject's left, pitch up).
  float orbit_yaw = 0.0f;
  float orbit_pitch = 0.0f;
  Vec3f background_top = Vec3f(0.32f, 0.34f, 0.40f);
  Vec3f background_bottom = Vec3f(0.10f, 0.11f, 0.14f);
  bool wireframe = false;
  std::vector<OverlayLine> overlay;
  int samples = 4;  // multisampling
  // When set, this camera instead of the preset and orbit (the lights stay in its frame).
  std::optional<PinholeCamera> pinhole;

  // Throws facies::Error naming the bad field (sizes 16..3840 x 16..2160, samples 1..16).
  void Check() const;
};

class Renderer {
 public:
  // Creates the EGL context (surfaceless). Throws facies::Error when there is no EGL display
  // or no OpenGL 3.3 core context.
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // "OpenGL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (...)".
  std::string Description() const;
  // Renders the mesh framed by the camera preset. The GPU buffers of the last topology are
  // kept, so rendering frames of one animated mesh only uploads positions and normals.
  Image Render(const Mesh& mesh, const RenderOptions& options);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// Where the preset camera looks from, for tests that project points: eye and target in mesh
// units, vertical field of view in degrees.
struct CameraPose {
  Vec3f eye, target, up;
  float fov_deg = 25.0f;
};
CameraPose FrameCamera(const Mesh& mesh, const RenderOptions& options);
// The pixel (x right, y down) where a point lands.
Vec2f ProjectToPixel(const CameraPose& camera, const RenderOptions& options, const Vec3f& point);

}  // namespace facies
