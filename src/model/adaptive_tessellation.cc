#include "facies/model/adaptive_tessellation.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "facies/core/error.h"
#include "facies/core/limits.h"
#include "welded_mesh.h"

namespace facies {
namespace {

// Cells live on an integer lattice: starting cell (i, j) spans [i, i + 1) x [j, j + 1) times
// 2^max_depth lattice units, and a cell of depth d is 2^(max_depth - d) units wide.
struct Cell {
  int64_t x, y;
  int depth;
};

uint64_t Key(int64_t x, int64_t y) {
  return (static_cast<uint64_t>(x) << 32) | static_cast<uint64_t>(y);
}

// The cell whose lower-left corner has that key.
Cell CellOf(uint64_t key, int depth) {
  return {static_cast<int64_t>(key >> 32), static_cast<int64_t>(key & 0xffffffffu), depth};
}

}  // namespace

ParametricSurface ParametricOf(const NurbsSurface& surface) {
  surface.Validate();
  ParametricSurface p;
  p.point = [surface](double u, double v) { return surface.Evaluate(u, v); };
  auto breaks = [](const std::vector<double>& knots, double lo, double hi) {
    std::vector<double> out;
    for (double k : knots) {
      if (k >= lo && k <= hi && (out.empty() || k > out.back())) out.push_back(k);
    }
    return out;
  };
  p.breaks_u = breaks(surface.knots_u, surface.MinU(), surface.MaxU());
  p.breaks_v = breaks(surface.knots_v, surface.MinV(), surface.MaxV());
  return p;
}

void AdaptiveTessellationOptions::Check() const {
  if (!(tolerance > 0)) throw Error("tolerance: must be positive");
  if (max_depth < 0 || max_depth > 20) throw Error("max_depth: expected 0..20");
  if (min_depth < 0 || min_depth > max_depth) throw Error("min_depth: expected 0..max_depth");
  if (max_cells < 1 || max_cells > limits::kMaxMeshFaces / 8)
    throw Error("max_cells: expected 1.." + std::to_string(limits::kMaxMeshFaces / 8));
}

Mesh TessellateAdaptive(const ParametricSurface& surface,
                        const AdaptiveTessellationOptions& options) {
  options.Check();
  const std::vector<double>&bu = surface.breaks_u, &bv = surface.breaks_v;
  for (const auto* breaks : {&bu, &bv}) {
    if (breaks->size() < 2) throw Error("tessellation: the domain needs two breaks each way");
    for (size_t i = 1; i < breaks->size(); ++i) {
      if (!((*breaks)[i] > (*breaks)[i - 1])) throw Error("tessellation: breaks must increase");
    }
  }
  const int D = options.max_depth;
  const int64_t unit = int64_t{1} << D;
  const int64_t width = unit * static_cast<int64_t>(bu.size() - 1);
  const int64_t height = unit * static_cast<int64_t>(bv.size() - 1);
  if (4 * std::max(width, height) >= (int64_t{1} << 31))
    throw Error("tessellation: too many knot spans for max_depth " + std::to_string(D));
  // The parameter at a lattice coordinate (a fraction of a unit too: centres, quarter points).
  auto param = [&](const std::vector<double>& breaks, double value) {
    const int64_t cell = std::min<int64_t>(static_cast<int64_t>(value) >> D,
                                           static_cast<int64_t>(breaks.size()) - 2);
    const double t = (value - static_cast<double>(cell << D)) / static_cast<double>(unit);
    return breaks[cell] + t * (breaks[cell + 1] - breaks[cell]);
  };
  // Each point evaluated once (keyed in quarter lattice units).
  std::unordered_map<uint64_t, Eigen::Vector3d> cache;
  auto point = [&](double x, double y) {
    const uint64_t key = Key(std::llround(4 * x), std::llround(4 * y));
    const auto found = cache.find(key);
    if (found != cache.end()) return found->second;
    const Eigen::Vector3d p = surface.point(param(bu, x), param(bv, y));
    cache.emplace(key, p);
    return p;
  };
  // A cell is flat enough when the surface at its centre, edge midpoints and quarter points is
  // within the tolerance of the bilinear patch through its corners, measured along the patch's
  // normal: a point that only slides within the patch (the parametrisation is not linear)
  // does not bend the mesh. Degenerate cells (a pole) use the whole distance.
  auto flat = [&](const Cell& c) {
    const double s = static_cast<double>(int64_t{1} << (D - c.depth));
    const double x = static_cast<double>(c.x), y = static_cast<double>(c.y);
    const Eigen::Vector3d p00 = point(x, y), p10 = point(x + s, y), p01 = point(x, y + s),
                          p11 = point(x + s, y + s);
    const Eigen::Vector3d du = p10 - p00 + p11 - p01, dv = p01 - p00 + p11 - p10;
    Eigen::Vector3d normal = du.cross(dv);
    const bool degenerate = normal.norm() < 1e-6 * du.norm() * dv.norm() || normal.norm() == 0.0;
    if (!degenerate) normal.normalize();
    static constexpr double kTests[9][2] = {{0.5, 0.5},   {0.5, 0.0},   {0.0, 0.5},
                                            {1.0, 0.5},   {0.5, 1.0},   {0.25, 0.25},
                                            {0.75, 0.25}, {0.25, 0.75}, {0.75, 0.75}};
    for (const auto& [a, b] : kTests) {
      const Eigen::Vector3d bilinear =
          (1 - a) * (1 - b) * p00 + a * (1 - b) * p10 + (1 - a) * b * p01 + a * b * p11;
      const Eigen::Vector3d off = point(x + a * s, y + b * s) - bilinear;
      if ((degenerate ? off.norm() : std::abs(off.dot(normal))) > options.tolerance) return false;
    }
    return true;
  };
  // Split while not flat.
  std::unordered_map<uint64_t, int> leaves;  // lower-left corner -> depth
  std::vector<Cell> todo;
  for (size_t i = 0; i + 1 < bu.size(); ++i) {
    for (size_t j = 0; j + 1 < bv.size(); ++j)
      todo.push_back({static_cast<int64_t>(i) * unit, static_cast<int64_t>(j) * unit, 0});
  }
  auto split = [&](const Cell& c, std::vector<Cell>* out) {
    const int64_t h = int64_t{1} << (D - c.depth - 1);
    for (int k = 0; k < 4; ++k)
      out->push_back({c.x + (k & 1) * h, c.y + (k >> 1) * h, c.depth + 1});
  };
  while (!todo.empty()) {
    const Cell c = todo.back();
    todo.pop_back();
    if (c.depth < D && (c.depth < options.min_depth || !flat(c))) {
      // Checked as it grows: a tolerance far below the surface's size would split every cell
      // to max_depth (4^max_depth cells each).
      if (static_cast<int64_t>(leaves.size() + todo.size()) + 4 > options.max_cells) {
        throw Error("tessellation: tolerance " + FormatNumber(options.tolerance) +
                    " needs more than " + std::to_string(options.max_cells) +
                    " cells (max_cells); use a larger tolerance");
      }
      split(c, &todo);
    } else {
      leaves[Key(c.x, c.y)] = c.depth;
    }
  }
  // The depth of the leaf holding lattice point (x, y), or -1 outside the domain.
  auto depth_at = [&](int64_t x, int64_t y) {
    if (x < 0 || y < 0 || x >= width || y >= height) return -1;
    for (int d = D; d >= 0; --d) {
      const int64_t mask = ~((int64_t{1} << (D - d)) - 1);
      const auto it = leaves.find(Key(x & mask, y & mask));
      if (it != leaves.end() && it->second == d) return d;
    }
    return -1;
  };
  // Balance: split every leaf with a neighbour two levels finer somewhere along an edge (seen
  // at the start of each quarter of the edge), until none is left.
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<Cell> cells;
    for (const auto& [key, depth] : leaves) cells.push_back(CellOf(key, depth));
    for (const Cell& c : cells) {
      if (c.depth + 2 > D) continue;
      const int64_t s = int64_t{1} << (D - c.depth), q = s / 4;
      bool unbalanced = false;
      for (int k = 0; k < 4 && !unbalanced; ++k) {
        const int64_t along = k * q;
        for (const auto& [x, y] :
             {std::pair{c.x + along, c.y - 1}, std::pair{c.x + along, c.y + s},
              std::pair{c.x - 1, c.y + along}, std::pair{c.x + s, c.y + along}})
          unbalanced = unbalanced || depth_at(x, y) > c.depth + 1;
      }
      if (!unbalanced) continue;
      leaves.erase(Key(c.x, c.y));
      std::vector<Cell> children;
      split(c, &children);
      for (const Cell& child : children) leaves[Key(child.x, child.y)] = child.depth;
      changed = true;
    }
  }
  // Vertices: every leaf's corners, then a centre for each leaf with a finer neighbour.
  std::unordered_map<uint64_t, int> vertex_of;
  std::vector<Eigen::Vector3d> samples;
  std::vector<Vec2f> uvs;
  const double u0 = bu.front(), u1 = bu.back(), v0 = bv.front(), v1 = bv.back();
  auto vertex = [&](int64_t x2, int64_t y2) {  // half lattice units, for the centres
    const auto [it, added] = vertex_of.try_emplace(Key(x2, y2), static_cast<int>(samples.size()));
    if (added) {
      const double x = 0.5 * static_cast<double>(x2), y = 0.5 * static_cast<double>(y2);
      samples.push_back(point(x, y));
      uvs.emplace_back(static_cast<float>((param(bu, x) - u0) / (u1 - u0)),
                       static_cast<float>(1.0 - (param(bv, y) - v0) / (v1 - v0)));
    }
    return it->second;
  };
  std::unordered_set<uint64_t> corners;
  for (const auto& [key, depth] : leaves) {
    const auto [x, y, d] = CellOf(key, depth);
    const int64_t s = int64_t{1} << (D - d);
    for (const auto& [cx, cy] :
         {std::pair{x, y}, std::pair{x + s, y}, std::pair{x, y + s}, std::pair{x + s, y + s}})
      corners.insert(Key(cx, cy));
  }
  std::vector<std::vector<int>> faces;
  for (const auto& [key, depth] : leaves) {
    const auto [x, y, d] = CellOf(key, depth);
    const int64_t s = int64_t{1} << (D - d), h = s / 2;
    // The boundary counter-clockwise in (u, v), with the edge midpoints finer neighbours made.
    const std::pair<int64_t, int64_t> ring[8] = {{x, y},         {x + h, y},     {x + s, y},
                                                 {x + s, y + h}, {x + s, y + s}, {x + h, y + s},
                                                 {x, y + s},     {x, y + h}};
    std::vector<int> boundary;
    bool hanging = false;
    for (int k = 0; k < 8; ++k) {
      const auto [px, py] = ring[k];
      if (k % 2 == 1 && (s < 2 || !corners.count(Key(px, py)))) continue;
      hanging = hanging || k % 2 == 1;
      boundary.push_back(vertex(2 * px, 2 * py));
    }
    if (!hanging) {
      faces.push_back(boundary);
      continue;
    }
    const int centre = vertex(2 * x + s, 2 * y + s);
    for (size_t k = 0; k < boundary.size(); ++k)
      faces.push_back({centre, boundary[k], boundary[(k + 1) % boundary.size()]});
  }
  return internal::WeldedMesh(samples, uvs, faces);
}

}  // namespace facies
