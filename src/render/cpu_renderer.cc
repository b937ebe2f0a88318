// The CPU backend's driver: per frame, the vertices (view space, window, subpixels), the
// triangles set up and binned into 64-pixel tiles, the tiles drawn by the kernels of the best
// instruction set, the overlay lines last. Each phase is split over the worker threads; the
// tiles are independent, so the picture does not depend on the number of threads.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <string>

#include "backend.h"
#include "cpu_raster.h"
#include "facies/core/error.h"
#include "facies/core/normals.h"
#include "framing.h"
#include "scene.h"
#include "worker_pool.h"

namespace facies::internal {
namespace {

using cpu::kSubpixel;
using cpu::kTileSize;

// Sample positions in 1/16 pixel from the pixel's top-left corner (y down): Direct3D's standard
// patterns, which GPUs use too.
constexpr int32_t kPattern1[][2] = {{8, 8}};
constexpr int32_t kPattern2[][2] = {{12, 12}, {4, 4}};
constexpr int32_t kPattern4[][2] = {{6, 2}, {14, 6}, {2, 10}, {10, 14}};
constexpr int32_t kPattern8[][2] = {{9, 5},  {7, 11}, {13, 9},  {5, 3},
                                    {3, 13}, {1, 7},  {11, 15}, {15, 1}};
constexpr int32_t kPattern16[][2] = {{9, 9},   {7, 5},  {5, 10},  {12, 7}, {3, 6}, {10, 13},
                                     {13, 11}, {11, 3}, {6, 14},  {8, 1},  {4, 2}, {2, 12},
                                     {0, 8},   {15, 4}, {14, 15}, {1, 0}};

const cpu::Kernels& SelectKernels() {
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2"), sse41 = __builtin_cpu_supports("sse4.1");
  if (const char* forced = std::getenv("FACIES_CPU_ISA"); forced != nullptr && *forced != 0) {
    const std::string name = forced;
    if (name == "avx2" && avx2) return cpu::KernelsAvx2();
    if (name == "sse4.1" && sse41) return cpu::KernelsSse41();
    if (name == "sse2") return cpu::KernelsSse2();
    throw Error("FACIES_CPU_ISA=" + name + ": expected avx2, sse4.1 or sse2, one this CPU has");
  }
  if (avx2) return cpu::KernelsAvx2();
  if (sse41) return cpu::KernelsSse41();
  return cpu::KernelsSse2();
}

struct ScreenVertex {
  int32_t x, y;  // subpixels
  float z;       // window depth, 0 (near) .. 1 (far)
  bool valid;    // in front of the near plane, inside the guard band
};

class CpuBackend final : public Backend {
 public:
  explicit CpuBackend(int threads) : kernels_(SelectKernels()), pool_(threads) {}

  std::string Description() const override {
    const int n = pool_.size();
    return std::string("facies CPU rasterizer (") + kernels_.name + ", " + std::to_string(n) +
           (n == 1 ? " thread)" : " threads)");
  }

  Image Render(const Mesh& mesh, const RenderOptions& options) override;

 private:
  void Prepare(const Mesh& mesh);
  void TransformVertices(const Mesh& mesh, const RenderOptions& options);
  void BinTriangles(int set, size_t begin, size_t end, int width, int height);
  static void DrawOverlay(const RenderOptions& options, const Eigen::Matrix4f& clip, Image* image);

  const cpu::Kernels& kernels_;
  WorkerPool pool_;
  Scene scene_;
  // Per scene triangle row: its material (range) and flags; per range: culled or not.
  std::vector<uint16_t> triangle_material_, triangle_flags_;
  std::vector<uint8_t> culled_;
  std::vector<cpu::Material> materials_;
  std::vector<float> linear_;              // 3 per vertex
  std::vector<uint16_t> vertex_material_;  // Gouraud's lighting per vertex
  Positions normals_;
  std::vector<cpu::ShadeVertex> vertices_;
  std::vector<ScreenVertex> screen_;
  std::vector<cpu::Triangle> triangles_;
  std::vector<std::vector<uint32_t>> bins_;  // cpu::FrameData::bins
  std::vector<cpu::TileScratch> scratch_;    // one per thread
  int tiles_x_ = 0, tiles_y_ = 0;
  Eigen::Matrix4f view_, clip_;
};

void CpuBackend::Prepare(const Mesh& mesh) {
  if (!scene_.Update(mesh)) return;
  const size_t rows = static_cast<size_t>(scene_.triangles.rows());
  triangle_material_.assign(rows, 0);
  triangle_flags_.assign(rows, 0);
  materials_.clear();
  culled_.clear();
  vertex_material_.assign(static_cast<size_t>(mesh.NumVertices()), 0);
  for (size_t r = 0; r < scene_.ranges.size(); ++r) {
    const SceneRange& range = scene_.ranges[r];
    const bool blend = range.look.alpha < 1.0f;
    materials_.push_back(
        {range.look.specular, range.look.shininess, range.look.wrap, range.look.alpha});
    uint16_t flags = 0;
    if (range.alpha_test) flags |= cpu::kAlphaTest;
    if (blend) flags |= cpu::kBlend;
    // Closed opaque surfaces hide their back faces; cards and cut surfaces show both sides.
    culled_.push_back(!blend && !range.alpha_test);
    for (int i = range.first / 3; i < (range.first + range.count) / 3; ++i) {
      triangle_material_[i] = static_cast<uint16_t>(r);
      triangle_flags_[i] = flags;
      for (int k = 0; k < 3; ++k)
        vertex_material_[scene_.triangles(i, k)] = static_cast<uint16_t>(r);
    }
  }
  linear_.resize(3 * static_cast<size_t>(mesh.NumVertices()));
  for (Eigen::Index v = 0; v < mesh.NumVertices(); ++v) {
    for (int k = 0; k < 3; ++k) linear_[3 * v + k] = scene_.colors[4 * v + k];
  }
  kernels_.to_linear(linear_.data(), static_cast<int>(linear_.size()));
}

void CpuBackend::TransformVertices(const Mesh& mesh, const RenderOptions& options) {
  const int n = static_cast<int>(mesh.NumVertices());
  vertices_.resize(n);
  screen_.resize(n);
  const float w = static_cast<float>(options.width), h = static_cast<float>(options.height);
  const Eigen::Matrix3f rotation = view_.topLeftCorner<3, 3>();
  const int threads = pool_.size();
  const bool gouraud = options.shading == Shading::kGouraud;
  pool_.Run([&](int worker) {
    const int begin = n * worker / threads, end = n * (worker + 1) / threads;
    for (int i = begin; i < end; ++i) {
      const Eigen::Vector4f world(mesh.positions(i, 0), mesh.positions(i, 1), mesh.positions(i, 2),
                                  1.0f);
      const Eigen::Vector4f eye = view_ * world;
      const Eigen::Vector4f clip = clip_ * world;
      const Eigen::Vector3f normal = rotation * normals_.row(i).transpose();
      cpu::ShadeVertex& v = vertices_[i];
      for (int k = 0; k < 3; ++k) {
        v.p[k] = eye[k];
        v.n[k] = normal[k];
        v.c[k] = linear_[3 * i + k];
      }
      v.coverage = scene_.colors[4 * static_cast<size_t>(i) + 3];
      v.unused = 0.0f;
      ScreenVertex& s = screen_[i];
      s.valid = clip.w() > 0.0f && clip.z() >= -clip.w();
      if (!s.valid) continue;
      v.inv_w = 1.0f / clip.w();
      const float x = (clip.x() * v.inv_w * 0.5f + 0.5f) * w;
      const float y = (0.5f - clip.y() * v.inv_w * 0.5f) * h;
      constexpr float kGuard = static_cast<float>(cpu::kGuardBand);
      s.valid = x > -kGuard && x < w + kGuard && y > -kGuard && y < h + kGuard;
      s.x = static_cast<int32_t>(std::nearbyint(x * kSubpixel));
      s.y = static_cast<int32_t>(std::nearbyint(y * kSubpixel));
      s.z = clip.z() * v.inv_w * 0.5f + 0.5f;
    }
    if (gouraud && end > begin) {
      kernels_.light_vertices(&vertices_[begin], &vertex_material_[begin], materials_.data(),
                              end - begin);
    }
  });
}

// Sets up the scene's triangles [begin, end) and appends them to bin set `set`.
void CpuBackend::BinTriangles(int set, size_t begin, size_t end, int width, int height) {
  const size_t tiles = static_cast<size_t>(tiles_x_) * tiles_y_;
  std::vector<uint32_t>* opaque = &bins_[set * tiles];
  std::vector<uint32_t>* blended = &bins_[(bins_.size() / tiles / 2 + set) * tiles];
  for (size_t t = 0; t < tiles; ++t) {
    opaque[t].clear();
    blended[t].clear();
  }
  for (size_t row = begin; row < end; ++row) {
    uint32_t v[3] = {static_cast<uint32_t>(scene_.triangles(row, 0)),
                     static_cast<uint32_t>(scene_.triangles(row, 1)),
                     static_cast<uint32_t>(scene_.triangles(row, 2))};
    const ScreenVertex *a = &screen_[v[0]], *b = &screen_[v[1]], *c = &screen_[v[2]];
    if (!a->valid || !b->valid || !c->valid) continue;  // crosses the near plane or guard band
    int64_t area = static_cast<int64_t>(b->x - a->x) * (c->y - a->y) -
                   static_cast<int64_t>(b->y - a->y) * (c->x - a->x);
    if (area == 0) continue;
    // Negative in these y-down coordinates is counter-clockwise on GL's y-up window: the front.
    // The kernels take the positive orientation.
    if (area > 0 && culled_[triangle_material_[row]]) continue;
    if (area < 0) {
      std::swap(v[1], v[2]);
      std::swap(b, c);
      area = -area;
    }
    const ScreenVertex* p[3] = {a, b, c};
    cpu::Triangle& t = triangles_[row];
    int32_t minx = INT32_MAX, miny = INT32_MAX, maxx = INT32_MIN, maxy = INT32_MIN;
    for (int k = 0; k < 3; ++k) {
      t.v[k] = v[k];
      t.x[k] = p[k]->x;
      t.y[k] = p[k]->y;
      minx = std::min(minx, t.x[k]);
      maxx = std::max(maxx, t.x[k]);
      miny = std::min(miny, t.y[k]);
      maxy = std::max(maxy, t.y[k]);
    }
    // Pixels whose samples may be inside (subpixel offsets 0..15 within a pixel).
    t.minx = std::max(minx >> 4, 0);
    t.miny = std::max(miny >> 4, 0);
    t.maxx = std::min(maxx >> 4, width - 1);
    t.maxy = std::min(maxy >> 4, height - 1);
    if (t.minx > t.maxx || t.miny > t.maxy) continue;
    // Barycentric and depth planes over pixel coordinates, from the snapped corners.
    double x[3], y[3];
    for (int k = 0; k < 3; ++k) {
      x[k] = t.x[k] / static_cast<double>(kSubpixel);
      y[k] = t.y[k] / static_cast<double>(kSubpixel);
    }
    const double inv_area = static_cast<double>(kSubpixel * kSubpixel) / static_cast<double>(area);
    // lambda_1 = orient(v2, v0, p) / area, lambda_2 = orient(v0, v1, p) / area.
    const double l1[3] = {((y[0] - y[2]) * x[2] - (x[0] - x[2]) * y[2]) * inv_area,
                          (y[2] - y[0]) * inv_area, (x[0] - x[2]) * inv_area};
    const double l2[3] = {((y[1] - y[0]) * x[0] - (x[1] - x[0]) * y[0]) * inv_area,
                          (y[0] - y[1]) * inv_area, (x[1] - x[0]) * inv_area};
    const double z0 = a->z, dz1 = static_cast<double>(p[1]->z) - z0,
                 dz2 = static_cast<double>(p[2]->z) - z0;
    double z[3];
    for (int k = 0; k < 3; ++k) {
      t.l1[k] = static_cast<float>(l1[k]);
      t.l2[k] = static_cast<float>(l2[k]);
      z[k] = dz1 * l1[k] + dz2 * l2[k];
    }
    z[0] += z0;
    for (int k = 0; k < 3; ++k) t.z[k] = static_cast<float>(z[k]);
    t.z_slope = static_cast<float>(std::max(std::abs(z[1]), std::abs(z[2])));
    t.material = triangle_material_[row];
    t.flags = triangle_flags_[row];
    std::vector<uint32_t>* bins = t.flags & cpu::kBlend ? blended : opaque;
    for (int ty = t.miny / kTileSize; ty <= t.maxy / kTileSize; ++ty) {
      for (int tx = t.minx / kTileSize; tx <= t.maxx / kTileSize; ++tx) {
        bins[static_cast<size_t>(ty) * tiles_x_ + tx].push_back(static_cast<uint32_t>(row));
      }
    }
  }
}

// The overlay's lines, unoccluded, one pixel wide, over the finished picture.
void CpuBackend::DrawOverlay(const RenderOptions& options, const Eigen::Matrix4f& clip,
                             Image* image) {
  const float w = static_cast<float>(options.width), h = static_cast<float>(options.height);
  for (const OverlayLine& line : options.overlay) {
    Eigen::Vector2f end[2];
    bool visible = true;
    for (int k = 0; k < 2; ++k) {
      const Vec3f& q = k == 0 ? line.from : line.to;
      const Eigen::Vector4f c = clip * Eigen::Vector4f(q.x(), q.y(), q.z(), 1.0f);
      if (!(c.w() > 0.0f)) visible = false;
      end[k] =
          Eigen::Vector2f((c.x() / c.w() * 0.5f + 0.5f) * w, (0.5f - c.y() / c.w() * 0.5f) * h);
    }
    if (!visible || !end[0].allFinite() || !end[1].allFinite()) continue;
    uint8_t rgb[3];
    for (int k = 0; k < 3; ++k) {
      rgb[k] = static_cast<uint8_t>(std::clamp(line.color[k], 0.0f, 1.0f) * 255.0f + 0.5f);
    }
    const Eigen::Vector2f d = end[1] - end[0];
    const int steps =
        static_cast<int>(std::min(std::ceil(std::max(std::abs(d.x()), std::abs(d.y()))), 8192.0f));
    for (int i = 0; i <= steps; ++i) {
      const Eigen::Vector2f q = end[0] + d * (steps == 0 ? 0.0f : static_cast<float>(i) / steps);
      const int x = static_cast<int>(std::floor(q.x())), y = static_cast<int>(std::floor(q.y()));
      if (x < 0 || y < 0 || x >= options.width || y >= options.height) continue;
      std::copy(rgb, rgb + 3, &image->rgb[3 * (static_cast<size_t>(y) * options.width + x)]);
    }
  }
}

Image CpuBackend::Render(const Mesh& mesh, const RenderOptions& options) {
  // The supported sample counts: the next power of two (as a GL driver rounds up).
  int samples = 1;
  while (samples < options.samples) samples *= 2;
  const int32_t(*pattern)[2] = samples == 1   ? kPattern1
                               : samples == 2 ? kPattern2
                               : samples == 4 ? kPattern4
                               : samples == 8 ? kPattern8
                                              : kPattern16;
  int32_t sample_x[16], sample_y[16];
  for (int k = 0; k < samples; ++k) {
    sample_x[k] = pattern[k][0];
    sample_y[k] = pattern[k][1];
  }
  Prepare(mesh);
  ComputeVertexNormals(mesh.positions, scene_.triangles, &normals_);
  const Framing framing = Frame(mesh, options);
  view_ = GlView(framing.camera);
  const Eigen::Matrix4f projection = GlProjection(framing, options.width, options.height);
  clip_ = projection * view_;
  TransformVertices(mesh, options);

  const int threads = pool_.size();
  tiles_x_ = (options.width + kTileSize - 1) / kTileSize;
  tiles_y_ = (options.height + kTileSize - 1) / kTileSize;
  const size_t tiles = static_cast<size_t>(tiles_x_) * tiles_y_;
  bins_.resize(2 * threads * tiles);
  triangles_.resize(static_cast<size_t>(scene_.triangles.rows()));
  const size_t rows = triangles_.size();
  pool_.Run([&](int worker) {
    BinTriangles(worker, rows * worker / threads, rows * (worker + 1) / threads, options.width,
                 options.height);
  });

  Image image{options.width, options.height,
              std::vector<uint8_t>(static_cast<size_t>(options.width) * options.height * 3)};
  cpu::FrameData frame;
  frame.width = options.width;
  frame.height = options.height;
  frame.samples = samples;
  frame.shading = static_cast<int>(options.shading);
  frame.wireframe = options.wireframe;
  frame.vertices = vertices_.data();
  frame.triangles = triangles_.data();
  frame.materials = materials_.data();
  // The projection's inverse along a pixel's ray (GlProjection: clip.w = -z, clip.x = P00 x +
  // P01 y + P02 z, clip.y = P11 y + P12 z; x and y in NDC from the pixel).
  const double p00 = projection(0, 0), p01 = projection(0, 1), p02 = projection(0, 2),
               p11 = projection(1, 1), p12 = projection(1, 2);
  const double ey0 = (1.0 + p12) / p11, ey2 = -2.0 / (options.height * p11);
  frame.eye_y[0] = static_cast<float>(ey0);
  frame.eye_y[1] = 0.0f;
  frame.eye_y[2] = static_cast<float>(ey2);
  frame.eye_x[0] = static_cast<float>((-1.0 + p02 - p01 * ey0) / p00);
  frame.eye_x[1] = static_cast<float>(2.0 / (options.width * p00));
  frame.eye_x[2] = static_cast<float>(-p01 * ey2 / p00);
  for (int k = 0; k < 3; ++k) {
    frame.background_top[k] = options.background_top[k];
    frame.background_bottom[k] = options.background_bottom[k];
  }
  frame.tiles_x = tiles_x_;
  frame.tiles_y = tiles_y_;
  frame.bins = bins_.data();
  frame.bin_sets = threads;
  frame.sample_x = sample_x;
  frame.sample_y = sample_y;
  frame.image = image.rgb.data();
  scratch_.resize(threads);
  std::atomic<int> next{0};
  pool_.Run([&](int worker) {
    for (int tile = next++; tile < static_cast<int>(tiles); tile = next++) {
      kernels_.render_tile(frame, tile, &scratch_[worker]);
    }
  });
  DrawOverlay(options, clip_, &image);
  return image;
}

}  // namespace

std::unique_ptr<Backend> MakeCpuBackend(int threads) {
  return std::make_unique<CpuBackend>(threads);
}

}  // namespace facies::internal
