#include "facies/capture/texture.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "facies/core/error.h"
#include "facies/core/triangulation.h"

namespace facies {
namespace {

struct Triangle {
  Eigen::Vector3d p[3];
  Eigen::Vector2d uv[3];
};

// Calls visit(x, y, barycentric) for each pixel centre of a w x h grid inside the triangle.
template <typename Visit>
void Raster(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c, int w,
            int h, Visit&& visit) {
  const double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  if (std::abs(area) < 1e-12) return;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
  const int x1 = std::min(w - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
  const int y1 = std::min(h - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d p(x + 0.5, y + 0.5);
      const double l1 = ((c - b).x() * (p - b).y() - (c - b).y() * (p - b).x()) / area;
      const double l2 = ((a - c).x() * (p - c).y() - (a - c).y() * (p - c).x()) / area;
      const double l3 = 1.0 - l1 - l2;
      if (l1 < -1e-9 || l2 < -1e-9 || l3 < -1e-9) continue;
      visit(x, y, Eigen::Vector3d(l1, l2, l3));
    }
  }
}

Eigen::Vector3d Sample(const Image& image, const Eigen::Vector2d& pixel) {
  // Bilinear, pixel centres at +0.5.
  const double x = std::clamp(pixel.x() - 0.5, 0.0, image.width - 1.0);
  const double y = std::clamp(pixel.y() - 0.5, 0.0, image.height - 1.0);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, image.width - 1), y1 = std::min(y0 + 1, image.height - 1);
  const double fx = x - x0, fy = y - y0;
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    out(k) = (1 - fy) * ((1 - fx) * image.Pixel(x0, y0)[k] + fx * image.Pixel(x1, y0)[k]) +
             fy * ((1 - fx) * image.Pixel(x0, y1)[k] + fx * image.Pixel(x1, y1)[k]);
  }
  return out;
}

// Push-pull hole filling: unknown texels (weight 0) take the weighted average of an ever
// coarser pyramid of the known ones.
void PushPull(std::vector<Eigen::Vector3d>* color, std::vector<double>* weight, int size) {
  if (size <= 1) return;
  const int half = (size + 1) / 2;
  std::vector<Eigen::Vector3d> coarse(static_cast<size_t>(half) * half, Eigen::Vector3d::Zero());
  std::vector<double> coarse_weight(coarse.size(), 0.0);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const size_t i = static_cast<size_t>(y) * size + x,
                   j = static_cast<size_t>(y / 2) * half + x / 2;
      coarse[j] += (*weight)[i] * (*color)[i];
      coarse_weight[j] += (*weight)[i];
    }
  }
  for (size_t j = 0; j < coarse.size(); ++j) {
    if (coarse_weight[j] > 0) coarse[j] /= coarse_weight[j];
    coarse_weight[j] = std::min(1.0, coarse_weight[j]);
  }
  PushPull(&coarse, &coarse_weight, half);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const size_t i = static_cast<size_t>(y) * size + x;
      if ((*weight)[i] > 0) continue;
      (*color)[i] = coarse[static_cast<size_t>(y / 2) * half + x / 2];
      (*weight)[i] = coarse_weight[static_cast<size_t>(y / 2) * half + x / 2] > 0 ? 1e-3 : 0.0;
    }
  }
}

}  // namespace

void TextureOptions::Check() const {
  if (size < 16 || size > 8192) throw Error("size: expected 16..8192");
  if (!(min_cos >= 0 && min_cos < 1)) throw Error("min_cos: expected 0..1");
  if (!(weight_power >= 0)) throw Error("weight_power: must not be negative");
}

Image BakeTexture(const Mesh& mesh, const std::vector<TexturePhoto>& photos,
                  const std::vector<int32_t>& faces, const TextureOptions& options,
                  TextureSummary* summary) {
  options.Check();
  if (mesh.uv_layout() == UvLayout::kNone) throw Error("the mesh has no texture coordinates");
  for (size_t p = 0; p < photos.size(); ++p) {
    if (photos[p].image == nullptr || photos[p].image->width <= 0)
      throw Error("photo " + std::to_string(p) + ": no image");
  }
  std::vector<bool> wanted(mesh.NumFaces(), faces.empty());
  for (int32_t f : faces) wanted[f] = true;
  const TriangulatedMesh t = Triangulate(mesh);
  std::vector<Triangle> triangles;
  std::vector<bool> bake;
  for (Eigen::Index i = 0, k = 0; i < t.triangles.rows(); ++i) {
    k = (i > 0 && t.face_of_triangle[i] == t.face_of_triangle[i - 1]) ? k + 1 : 0;
    const int corners[3] = {t.first_corner[i], t.first_corner[i] + static_cast<int>(k) + 1,
                            t.first_corner[i] + static_cast<int>(k) + 2};
    Triangle tri;
    for (int c = 0; c < 3; ++c) {
      tri.p[c] = mesh.positions.row(t.triangles(i, c)).cast<double>().transpose();
      tri.uv[c] = mesh.CornerUv(corners[c]).cast<double>();
    }
    triangles.push_back(tri);
    bake.push_back(wanted[t.face_of_triangle[i]]);
  }

  // A depth buffer per photo (camera z of the nearest surface), at up to 1024 pixels wide.
  struct Depth {
    int w, h;
    double scale;
    std::vector<float> z;
  };
  std::vector<Depth> depths;
  for (const TexturePhoto& photo : photos) {
    Depth d;
    d.scale = std::min(1.0, 1024.0 / photo.image->width);
    d.w = std::max(1, static_cast<int>(photo.image->width * d.scale));
    d.h = std::max(1, static_cast<int>(photo.image->height * d.scale));
    d.z.assign(static_cast<size_t>(d.w) * d.h, std::numeric_limits<float>::infinity());
    for (const Triangle& tri : triangles) {
      Eigen::Vector2d q[3];
      double z[3];
      bool front = true;
      for (int c = 0; c < 3; ++c) {
        z[c] = photo.camera.ToCamera(tri.p[c]).z();
        front = front && z[c] > 0;
        q[c] = photo.camera.Project(tri.p[c]) * d.scale;
      }
      if (!front) continue;
      Raster(q[0], q[1], q[2], d.w, d.h, [&](int x, int y, const Eigen::Vector3d& l) {
        float& depth = d.z[static_cast<size_t>(y) * d.w + x];
        depth = std::min(depth, static_cast<float>(l(0) * z[0] + l(1) * z[1] + l(2) * z[2]));
      });
    }
    depths.push_back(std::move(d));
  }

  const int size = options.size;
  std::vector<Eigen::Vector3d> color(static_cast<size_t>(size) * size, Eigen::Vector3d::Zero());
  std::vector<double> weight(color.size(), 0.0);
  std::vector<bool> inside(color.size(), false);
  for (size_t i = 0; i < triangles.size(); ++i) {
    if (!bake[i]) continue;
    const Triangle& tri = triangles[i];
    const Eigen::Vector3d normal = (tri.p[1] - tri.p[0]).cross(tri.p[2] - tri.p[0]).normalized();
    if (!normal.allFinite()) continue;
    Eigen::Vector2d q[3];
    for (int c = 0; c < 3; ++c)
      q[c] = Eigen::Vector2d(tri.uv[c].x() * size, (1.0 - tri.uv[c].y()) * size);
    Raster(q[0], q[1], q[2], size, size, [&](int x, int y, const Eigen::Vector3d& l) {
      const size_t texel = static_cast<size_t>(y) * size + x;
      inside[texel] = true;
      const Eigen::Vector3d p = l(0) * tri.p[0] + l(1) * tri.p[1] + l(2) * tri.p[2];
      for (size_t k = 0; k < photos.size(); ++k) {
        const Camera& camera = photos[k].camera;
        const double z = camera.ToCamera(p).z();
        if (z <= 0) continue;
        const double cos = normal.dot((camera.Centre() - p).normalized());
        if (cos < options.min_cos) continue;
        const Eigen::Vector2d pixel = camera.Project(p);
        const Image& image = *photos[k].image;
        if (pixel.x() < 0 || pixel.y() < 0 || pixel.x() >= image.width || pixel.y() >= image.height)
          continue;
        const Depth& d = depths[k];
        const int dx = std::min(d.w - 1, static_cast<int>(pixel.x() * d.scale));
        const int dy = std::min(d.h - 1, static_cast<int>(pixel.y() * d.scale));
        // Visible when nothing nearer covers it (with a tolerance of 1% of the depth).
        if (z > d.z[static_cast<size_t>(dy) * d.w + dx] * 1.01 + 1e-6) continue;
        const double w = std::pow(cos, options.weight_power);
        color[texel] += w * Sample(image, pixel);
        weight[texel] += w;
      }
    });
  }
  size_t in = 0, seen = 0;
  for (size_t i = 0; i < color.size(); ++i) {
    if (weight[i] > 0) color[i] /= weight[i], weight[i] = 1.0;
    in += inside[i];
    seen += inside[i] && weight[i] > 0;
  }
  PushPull(&color, &weight, size);
  Image out{size, size, std::vector<uint8_t>(static_cast<size_t>(size) * size * 3, 0)};
  for (size_t i = 0; i < color.size(); ++i) {
    for (int k = 0; k < 3; ++k)
      out.rgb[3 * i + k] = static_cast<uint8_t>(std::clamp(std::lround(color[i](k)), 0L, 255L));
  }
  if (summary != nullptr) {
    summary->seen = in > 0 ? static_cast<double>(seen) / in : 0.0;
    summary->filled = in > 0 ? static_cast<double>(in - seen) / in : 0.0;
  }
  return out;
}

}  // namespace facies
