// The two ways a Renderer draws (private to render): OpenGL through EGL, and facies' own tiled
// CPU rasterizer. Both draw the same Scene through the same Framing with the same lighting.
#pragma once

#include <memory>
#include <string>

#include "facies/core/image.h"
#include "facies/core/mesh.h"
#include "facies/render/renderer.h"

namespace facies::internal {

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string Description() const = 0;
  virtual Image Render(const Mesh& mesh, const RenderOptions& options) = 0;
};

// Throws facies::Error when there is no EGL display or no OpenGL 3.3 core context. With
// `hardware_only`, returns nullptr when the context is a software one (llvmpipe, softpipe).
std::unique_ptr<Backend> MakeGlBackend(bool hardware_only);
// `threads` >= 1 (the calling thread is one of them).
std::unique_ptr<Backend> MakeCpuBackend(int threads);

}  // namespace facies::internal
