// Where a Render call looks from (private to render): the camera, its depth range and the
// OpenGL-style matrices both backends draw through, so that they put every vertex on the
// same pixel.
#pragma once

#include <Eigen/Core>

#include "facies/core/camera.h"
#include "facies/core/mesh.h"
#include "facies/render/renderer.h"

namespace facies::internal {

// A camera and the depth range the renderer clips it to (mesh units).
struct Framing {
  Camera camera;
  float near = 0.0f, far = 0.0f;
};

// The pinhole when set, else the preset (and orbit) framed around the mesh.
Framing Frame(const Mesh& mesh, const RenderOptions& options);

// The vision camera (x right, y down, z forward) as OpenGL's view (eye space: y up, z backward)
// and projection: the intrinsics in pixels of a width x height window, whose y counts up from
// the bottom row, so that NDC lands where Camera::Project puts the pixel.
Eigen::Matrix4f GlView(const Camera& camera);
Eigen::Matrix4f GlProjection(const Framing& framing, int width, int height);

}  // namespace facies::internal
