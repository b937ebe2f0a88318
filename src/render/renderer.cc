#include "facies/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "backend.h"
#include "facies/core/error.h"
#include "facies/core/limits.h"

namespace facies {
namespace {

constexpr const char* kShadingNames[] = {"flat", "gouraud", "phong"};
constexpr const char* kCameraNames[] = {"front",
                                        "three-quarter-left",
                                        "three-quarter-right",
                                        "profile-left",
                                        "profile-right",
                                        "mouth",
                                        "face",
                                        "portrait"};
constexpr const char* kBackendNames[] = {"auto", "gl", "cpu"};

}  // namespace

const char* ToString(Shading shading) { return kShadingNames[static_cast<int>(shading)]; }

Shading ShadingFromString(const std::string& name) {
  for (int i = 0; i < 3; ++i) {
    if (name == kShadingNames[i]) return static_cast<Shading>(i);
  }
  throw Error("unknown shading '" + Excerpt(name) + "' (expected flat, gouraud or phong)");
}

const char* ToString(CameraPreset camera) { return kCameraNames[static_cast<int>(camera)]; }

CameraPreset CameraPresetFromString(const std::string& name) {
  if (name == "three-quarter") return CameraPreset::kThreeQuarterLeft;
  if (name == "profile") return CameraPreset::kProfileLeft;
  for (int i = 0; i < 8; ++i) {
    if (name == kCameraNames[i]) return static_cast<CameraPreset>(i);
  }
  throw Error(
      "unknown camera '" + Excerpt(name) +
      "' (expected portrait, front, three-quarter[-left|-right], profile[-left|-right], mouth or "
      "face)");
}

void RenderOptions::Check() const {
  if (width < 16 || width > 3840)
    throw Error("width " + std::to_string(width) + " is outside 16..3840");
  if (height < 16 || height > 2160)
    throw Error("height " + std::to_string(height) + " is outside 16..2160");
  if (samples < 1 || samples > 16)
    throw Error("samples " + std::to_string(samples) + " is outside 1..16");
  if (!std::isfinite(orbit_yaw) || !std::isfinite(orbit_pitch))
    throw Error("the orbit angles must be finite");
  if (pinhole) {
    const Intrinsics& k = pinhole->intrinsics;
    if (!(k.fx > 0) || !(k.fy > 0) || !std::isfinite(k.fx) || !std::isfinite(k.fy))
      throw Error("pinhole: the focal lengths must be positive (fx " + std::to_string(k.fx) +
                  ", fy " + std::to_string(k.fy) + ")");
    if (pinhole->distortion.k1 != 0.0 || pinhole->distortion.k2 != 0.0)
      throw Error("pinhole: the renderer draws without lens distortion (k1 and k2 must be 0)");
  }
}

const char* ToString(RenderBackend backend) { return kBackendNames[static_cast<int>(backend)]; }

RenderBackend RenderBackendFromString(const std::string& name) {
  for (int i = 0; i < 3; ++i) {
    if (name == kBackendNames[i]) return static_cast<RenderBackend>(i);
  }
  throw Error("unknown render backend '" + Excerpt(name) + "' (expected auto, gl or cpu)");
}

Renderer::Renderer(RenderBackend backend, int threads) {
  if (threads < 0 || threads > 256)
    throw Error("the renderer's threads " + std::to_string(threads) + " are outside 0..256");
  if (threads == 0)
    threads = static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 2u));
  if (backend != RenderBackend::kCpu) {
    try {
      backend_ = internal::MakeGlBackend(backend == RenderBackend::kAuto);
      if (backend_) backend_kind_ = RenderBackend::kGl;
    } catch (const Error&) {
      if (backend == RenderBackend::kGl) throw;  // asked for: say why there is none
    }
  }
  if (!backend_) backend_ = internal::MakeCpuBackend(threads);
}

Renderer::~Renderer() = default;

std::string Renderer::Description() const { return backend_->Description(); }

Image Renderer::Render(const Mesh& mesh, const RenderOptions& options) {
  options.Check();
  return backend_->Render(mesh, options);
}

}  // namespace facies
