// The CPU rasterizer's frame data (private to render): what the driver (cpu_renderer.cc) sets up
// once per frame and what the per-tile kernels (cpu_kernels.inc, compiled once per instruction
// set) read. Screen coordinates run x right, y down, in pixels; vertices are snapped to 1/16
// pixel so that coverage is exact integer arithmetic (watertight, the same on every CPU).
#pragma once

#include <cstdint>
#include <vector>

namespace facies::internal::cpu {

constexpr int kTileSize = 64;  // pixels; a tile's buffers (4 samples) stay in the L2 cache
constexpr int kSubpixel = 16;  // 4 bits of subpixel precision
// Vertices this far outside the image are beyond the guard band: their triangles are dropped
// (the integer edge functions stay within 32 bits inside a tile).
constexpr int kGuardBand = 2048;
constexpr uint32_t kNoTriangle = 0xffffffffu;

// A vertex's shading inputs, in view space.
struct ShadeVertex {
  float p[3];      // position
  float n[3];      // normal
  float c[3];      // linear albedo (Phong, flat), or the lit colour (Gouraud)
  float inv_w;     // 1 / clip w, for perspective-correct interpolation
  float coverage;  // < 0.5 is cut (alpha test)
  float unused;
};

enum TriangleFlags : uint16_t {
  kAlphaTest = 1,  // cut where the interpolated coverage is under 0.5 (per pixel)
  kBlend = 2,      // see-through: blended over what is drawn, no depth writes
};

// A triangle set up for drawing: positive orientation (its vertices maybe reordered).
struct Triangle {
  uint32_t v[3];
  int32_t x[3], y[3];              // subpixels
  int32_t minx, miny, maxx, maxy;  // covered pixels, inclusive, inside the image
  float z[3];                      // window depth z[0] + z[1] * x + z[2] * y (pixels)
  float l1[3], l2[3];              // barycentric weights of v[1] and v[2], the same form
  float z_slope;                   // max |dz/dx|, |dz/dy| (the wireframe's polygon offset)
  uint16_t material, flags;
};

struct Material {
  float specular, shininess, wrap, alpha;
};

struct FrameData {
  int width = 0, height = 0, samples = 4;
  int shading = 2;  // facies::Shading
  bool wireframe = false;
  const ShadeVertex* vertices = nullptr;
  const Triangle* triangles = nullptr;
  const Material* materials = nullptr;
  float background_top[3] = {}, background_bottom[3] = {};
  // A pixel's view-space position is w * (eye_x, eye_y, -1) with w the clip w there and
  // eye_x = eye_x[0] + eye_x[1] * x + eye_x[2] * y (pixels), eye_y the same.
  float eye_x[3] = {}, eye_y[3] = {};
  int tiles_x = 0, tiles_y = 0;
  // The triangles of each tile in drawing order, the opaque ones in bins[set * tiles + tile],
  // the see-through ones in bins[(bin_sets + set) * tiles + tile]; the sets one per binning
  // thread, in triangle order.
  const std::vector<uint32_t>* bins = nullptr;
  int bin_sets = 0;
  // The sample pattern, subpixels from the pixel's top-left corner.
  const int32_t* sample_x = nullptr;
  const int32_t* sample_y = nullptr;
  uint8_t* image = nullptr;  // RGB rows, width * height * 3
};

// A thread's tile buffers, reused from tile to tile.
struct TileScratch {
  std::vector<float> depth;
  std::vector<uint32_t> id;
  std::vector<uint32_t> color;  // RGBA8 per sample
  uint8_t cleared[kTileSize];   // whether a row's depth and triangles are cleared
  struct Fragment {
    int x, y;  // in the tile
    uint32_t triangle;
    uint32_t mask;  // the samples it covers
  };
  std::vector<Fragment> fragments;
  std::vector<float> shaded;   // 3 per fragment
  std::vector<uint32_t> sums;  // 3 per pixel: the samples' colours summed
};

struct Kernels {
  const char* name;
  void (*render_tile)(const FrameData& frame, int tile, TileScratch* scratch);
  // Gouraud: each vertex's c lit with its material (the vertex shader's lighting).
  void (*light_vertices)(ShadeVertex* vertices, const uint16_t* material_of_vertex,
                         const Material* materials, int count);
  // sRGB palette values to linear light, in place.
  void (*to_linear)(float* values, int count);
};

// One build of the kernels per instruction set (the same source, the same results).
const Kernels& KernelsSse2();
const Kernels& KernelsSse41();
const Kernels& KernelsAvx2();

}  // namespace facies::internal::cpu
