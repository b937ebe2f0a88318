// The offscreen renderer, with two backends that draw the same picture: OpenGL 3.3 core through
// EGL (libepoxy as the loader) for GPUs, and facies' own tiled CPU rasterizer (SIMD, 4x
// multisampling, bit-identical frames on every CPU for a given build) where there is no GPU.
// It draws meshes; it knows nothing of rigs or timelines.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "facies/core/camera.h"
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
  // When set, this calibrated camera (intrinsics in pixels of this width and height) instead of
  // the preset and orbit (the lights stay in its frame). Drawn without lens distortion.
  std::optional<Camera> pinhole;

  // Throws facies::Error naming the bad field (sizes 16..3840 x 16..2160, samples 1..16, a
  // pinhole with focal lengths that are not positive or with distortion).
  void Check() const;
};

enum class RenderBackend {
  kAuto,  // a hardware GPU through EGL when there is one, else the CPU rasterizer
  kGl,    // OpenGL through EGL, whatever the driver (Mesa's llvmpipe without a GPU)
  kCpu,   // the CPU rasterizer
};
const char* ToString(RenderBackend backend);  // "auto", "gl", "cpu"
// Throws facies::Error listing the names.
RenderBackend RenderBackendFromString(const std::string& name);

namespace internal {
class Backend;
}

class Renderer {
 public:
  // `threads`: the CPU rasterizer's threads (the caller's included); 0 takes min(2, cores).
  // kGl creates the EGL context (surfaceless) and throws facies::Error when there is no EGL
  // display or no OpenGL 3.3 core context; kAuto then falls back to the CPU.
  explicit Renderer(RenderBackend backend = RenderBackend::kAuto, int threads = 0);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // kGl or kCpu: the backend kAuto chose.
  RenderBackend backend() const { return backend_kind_; }
  // "OpenGL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (...)", "facies CPU rasterizer (AVX2,
  // 2 threads)".
  std::string Description() const;
  // Renders the mesh framed by the camera preset. The GPU buffers of the last topology are
  // kept, so rendering frames of one animated mesh only uploads positions and normals.
  Image Render(const Mesh& mesh, const RenderOptions& options);

 private:
  std::unique_ptr<internal::Backend> backend_;
  RenderBackend backend_kind_ = RenderBackend::kCpu;
};

// The camera a Render call draws through: the pinhole when set, else the preset (and orbit)
// framed around the mesh, with square pixels and the principal point at the image's centre.
// Its Project() gives the pixel (x right, y down, pixel i spanning [i, i + 1)) where the
// renderer draws a point.
Camera FrameCamera(const Mesh& mesh, const RenderOptions& options);

}  // namespace facies
