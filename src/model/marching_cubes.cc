// Marching cubes (Lorensen and Cline 1987) with the face ambiguity resolved by the asymptotic
// decider (Nielson and Hamann 1991), so that neighbouring cubes always agree on how the surface
// crosses their shared face: the mesh is watertight and manifold.
//
// The case table is not typed in: it is derived once from the rule that defines it. On every
// face of the cube the crossing edges are paired into segments (on an ambiguous face, by the
// decider's choice), each segment directed so that the outside corners lie on its left seen
// from outside the cube; the segments then link up into closed loops, and each loop is
// triangulated. The table is indexed by the 8 corner signs and one decider bit per face.
//
// The sweep follows flying edges (Schroeder et al. 2015) in spirit: a first pass finds, for
// every row of samples, where its sign changes, so that whole rows of cubes the surface does
// not cross are skipped and the others are trimmed to where it can be.
#include "facies/model/marching_cubes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include "facies/core/error.h"

namespace facies {
namespace {

// Corner c sits at (c & 1, (c >> 1) & 1, (c >> 2) & 1).
constexpr int kEdgeCorners[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7},   // along x
                                     {0, 2}, {1, 3}, {4, 6}, {5, 7},   // along y
                                     {0, 4}, {1, 5}, {2, 6}, {3, 7}};  // along z
// The faces -x, +x, -y, +y, -z, +z: their corners in cyclic order.
constexpr int kFaceCorners[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                    {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
constexpr int kFaceAxis[6] = {0, 0, 1, 1, 2, 2};
constexpr int kFaceSide[6] = {-1, 1, -1, 1, -1, 1};

constexpr int kMaxTriangles = 16;  // 12 crossing edges, at most 4 loops

// One table entry: triangles over the vertex slots 0-11 (the edges' crossings) and 12-15 (the
// centres of loops that are triangulated around their centre).
struct Entry {
  uint16_t edges = 0;  // the crossing edges, one bit each
  uint8_t num_triangles = 0;
  uint8_t num_centres = 0;
  uint8_t triangles[kMaxTriangles][3] = {};
  uint16_t centre_edges[4] = {};  // the edges whose crossings each centre averages
};

Eigen::Vector3d CornerPosition(int c) { return Eigen::Vector3d(c & 1, (c >> 1) & 1, (c >> 2) & 1); }

int EdgeOf(int a, int b) {
  for (int e = 0; e < 12; ++e) {
    if ((kEdgeCorners[e][0] == a && kEdgeCorners[e][1] == b) ||
        (kEdgeCorners[e][0] == b && kEdgeCorners[e][1] == a))
      return e;
  }
  return -1;
}

Eigen::Vector3d EdgeMidpoint(int e) {
  return 0.5 * (CornerPosition(kEdgeCorners[e][0]) + CornerPosition(kEdgeCorners[e][1]));
}

// The faces each edge lies on, as a bit mask.
int EdgeFaces(int e) {
  int mask = 0;
  for (int f = 0; f < 6; ++f) {
    for (int k = 0; k < 4; ++k) {
      if (EdgeOf(kFaceCorners[f][k], kFaceCorners[f][(k + 1) % 4]) == e) mask |= 1 << f;
    }
  }
  return mask;
}

// Whether a face has four crossings (its diagonal corners share signs, the two pairs differ).
bool Ambiguous(int signs, int f) {
  const auto in = [&](int k) { return (signs >> kFaceCorners[f][k]) & 1; };
  return in(0) == in(2) && in(1) == in(3) && in(0) != in(1);
}

// The entry for corner signs `signs` (bit c: corner c inside) and decider bits `connect` (bit
// f: on ambiguous face f the inside corners are connected across the face).
Entry BuildEntry(int signs, int connect) {
  const auto inside = [&](int c) { return ((signs >> c) & 1) != 0; };
  int next[12];
  std::fill(next, next + 12, -1);
  Entry entry;
  for (int f = 0; f < 6; ++f) {
    const int* cs = kFaceCorners[f];
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    normal[kFaceAxis[f]] = kFaceSide[f];
    // Segments as (edge, edge, a corner off the segment whose side is known).
    std::vector<std::array<int, 3>> segments;
    std::vector<int> crossing;  // cycle positions k whose edge cs[k]-cs[k+1] is crossed
    for (int k = 0; k < 4; ++k) {
      if (inside(cs[k]) != inside(cs[(k + 1) % 4])) crossing.push_back(k);
    }
    const auto edge_at = [&](int k) { return EdgeOf(cs[(k + 4) % 4], cs[(k + 5) % 4]); };
    if (crossing.size() == 2) {
      const int k0 = crossing[0], k1 = crossing[1];
      // Adjacent crossed edges cut off the corner between them; opposite ones split the face
      // in halves, and any corner is off the segment.
      const int witness = k1 == k0 + 1 ? cs[k1] : cs[0];
      segments.push_back({edge_at(k0), edge_at(k1), witness});
    } else if (crossing.size() == 4) {
      const bool inside_connected = ((connect >> f) & 1) != 0;
      // Cut off the corners that are not connected across the face.
      for (int k = 0; k < 4; ++k) {
        if (inside(cs[k]) == inside_connected) continue;
        segments.push_back({edge_at(k - 1), edge_at(k), cs[k]});
      }
    }
    for (auto [a, b, witness] : segments) {
      const Eigen::Vector3d p = EdgeMidpoint(a), q = EdgeMidpoint(b);
      const bool left = (q - p).cross(CornerPosition(witness) - p).dot(normal) > 0;
      if (left == inside(witness)) std::swap(a, b);  // outside corners go on the left
      next[a] = b;
      entry.edges |= static_cast<uint16_t>(1u << a);
    }
  }
  // Link the segments into loops and triangulate each: as a fan where no diagonal of the fan
  // joins two crossings on one face (on an ambiguous face the neighbouring cube could draw the
  // same diagonal, and the edge would have four triangles), else around the loop's centre.
  bool visited[12] = {};
  for (int start = 0; start < 12; ++start) {
    if (next[start] < 0 || visited[start]) continue;
    std::vector<int> loop;
    for (int e = start; !visited[e]; e = next[e]) {
      visited[e] = true;
      loop.push_back(e);
    }
    const int n = static_cast<int>(loop.size());
    int fan = -1;
    for (int s = 0; s < n && fan < 0 && n > 3; ++s) {
      bool ok = true;
      for (int d = 2; d <= n - 2 && ok; ++d) {
        ok = (EdgeFaces(loop[s]) & EdgeFaces(loop[(s + d) % n])) == 0;
      }
      if (ok) fan = s;
    }
    if (n == 3) fan = 0;
    auto add = [&](int a, int b, int c) {
      uint8_t* t = entry.triangles[entry.num_triangles++];
      t[0] = static_cast<uint8_t>(a), t[1] = static_cast<uint8_t>(b),
      t[2] = static_cast<uint8_t>(c);
    };
    if (fan >= 0) {
      for (int d = 1; d + 1 < n; ++d) add(loop[fan], loop[(fan + d) % n], loop[(fan + d + 1) % n]);
    } else {
      const int centre = 12 + entry.num_centres;
      for (int e : loop) entry.centre_edges[entry.num_centres] |= static_cast<uint16_t>(1u << e);
      ++entry.num_centres;
      for (int d = 0; d < n; ++d) add(centre, loop[d], loop[(d + 1) % n]);
    }
  }
  return entry;
}

struct Table {
  Table() : entries(256 * 64) {
    for (int signs = 0; signs < 256; ++signs) {
      for (int f = 0; f < 6; ++f) {
        if (Ambiguous(signs, f)) ambiguous[signs] |= static_cast<uint8_t>(1u << f);
      }
      // Every subset of the ambiguous faces' decider bits.
      const int mask = ambiguous[signs];
      for (int connect = mask;; connect = (connect - 1) & mask) {
        entries[signs * 64 + connect] = BuildEntry(signs, connect);
        if (connect == 0) break;
      }
    }
  }
  std::vector<Entry> entries;
  uint8_t ambiguous[256] = {};
};

const Table& CaseTable() {
  static const Table table;
  return table;
}

// Where a row of samples changes sign: the first and one past the last sample i with a sign
// change between i and i + 1, and the signs at its two ends.
struct RowSpan {
  int first = 0, last = 0;  // first == last: no change
  bool start_inside = false, end_inside = false;
};

// The grid's gradient at p: central differences at the samples (one-sided at the border),
// trilinearly interpolated.
Eigen::Vector3d GridGradient(const VoxelGrid& grid, const Eigen::Vector3d& p) {
  const int n[3] = {grid.nx, grid.ny, grid.nz};
  const Eigen::Vector3d x = (p - grid.origin) / grid.spacing;
  int base[3];
  double frac[3];
  for (int a = 0; a < 3; ++a) {
    base[a] = std::clamp(static_cast<int>(std::floor(x[a])), 0, n[a] - 2);
    frac[a] = std::clamp(x[a] - base[a], 0.0, 1.0);
  }
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  for (int c = 0; c < 8; ++c) {
    int s[3];
    double w = 1.0;
    for (int a = 0; a < 3; ++a) {
      const int bit = (c >> a) & 1;
      s[a] = base[a] + bit;
      w *= bit ? frac[a] : 1.0 - frac[a];
    }
    for (int a = 0; a < 3; ++a) {
      int lo[3] = {s[0], s[1], s[2]}, hi[3] = {s[0], s[1], s[2]};
      lo[a] = std::max(s[a] - 1, 0);
      hi[a] = std::min(s[a] + 1, n[a] - 1);
      g[a] += w * (grid.At(hi[0], hi[1], hi[2]) - grid.At(lo[0], lo[1], lo[2])) /
              ((hi[a] - lo[a]) * grid.spacing);
    }
  }
  return g;
}

}  // namespace

Mesh Polygonise(const VoxelGrid& grid, const PolygoniseOptions& options) {
  const int nx = grid.nx, ny = grid.ny, nz = grid.nz;
  if (nx < 2 || ny < 2 || nz < 2) throw Error("polygonise: the grid needs 2 samples each way");
  const float iso = static_cast<float>(options.iso);
  const float* values = grid.values.data();
  // Pass 1: each sample row's sign changes.
  std::vector<RowSpan> rows(static_cast<size_t>(ny) * nz);
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      const float* row = values + (static_cast<size_t>(k) * ny + j) * nx;
      int count = 0;  // inside samples (a loop the compiler vectorises)
      for (int i = 0; i < nx; ++i) count += row[i] < iso;
      RowSpan& span = rows[static_cast<size_t>(k) * ny + j];
      span.start_inside = row[0] < iso;
      span.end_inside = row[nx - 1] < iso;
      if (count == 0 || count == nx) continue;
      int first = 0, last = nx - 1;
      while ((row[first] < iso) == (row[first + 1] < iso)) ++first;
      while ((row[last] < iso) == (row[last - 1] < iso)) --last;
      span.first = first, span.last = last;
    }
  }
  const Table& table = CaseTable();
  std::vector<Eigen::Vector3d> positions;
  std::vector<int32_t> triangles;
  // Crossing vertices on the grid edges: x and y edges of two sample layers (by parity), z
  // edges of the current slab. An id is valid when it was made since the slab that could
  // make it began (older ids are left over from two layers down).
  std::vector<int32_t> x_edge(2 * static_cast<size_t>(nx) * ny, -1),
      y_edge(2 * static_cast<size_t>(nx) * ny, -1), z_edge(static_cast<size_t>(nx) * ny, -1);
  std::vector<int32_t> slab_first(nz, 0);
  for (int k = 0; k + 1 < nz; ++k) {
    slab_first[k] = static_cast<int32_t>(positions.size());
    const int32_t layer_valid[2] = {k > 0 ? slab_first[k - 1] : 0, slab_first[k]};
    for (int j = 0; j + 1 < ny; ++j) {
      const RowSpan* r[4] = {&rows[static_cast<size_t>(k) * ny + j],
                             &rows[static_cast<size_t>(k) * ny + j + 1],
                             &rows[static_cast<size_t>(k + 1) * ny + j],
                             &rows[static_cast<size_t>(k + 1) * ny + j + 1]};
      // The cubes of this row the surface can cross: where any of the four rows changes sign,
      // widened to the row's ends where the rows disagree there.
      int lo = nx, hi = 0;
      bool same_start = true, same_end = true;
      for (const RowSpan* s : r) {
        if (s->first != s->last) lo = std::min(lo, s->first), hi = std::max(hi, s->last);
        same_start = same_start && s->start_inside == r[0]->start_inside;
        same_end = same_end && s->end_inside == r[0]->end_inside;
      }
      if (!same_start) lo = 0;
      if (!same_end) hi = nx - 1;
      if (lo >= hi) continue;
      for (int i = lo; i < hi; ++i) {
        float v[8];
        int signs = 0;
        for (int c = 0; c < 8; ++c) {
          v[c] = grid.At(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)) - iso;
          signs |= (v[c] < 0.0f) << c;
        }
        if (signs == 0 || signs == 255) continue;
        // The asymptotic decider: on a face whose diagonals have opposite signs, the inside
        // corners are connected when the bilinear saddle is inside, that is when the product
        // of the inside pair exceeds the outside pair's (a symmetric test, so both cubes of a
        // face decide alike).
        int connect = 0;
        for (int f = 0, mask = table.ambiguous[signs]; mask; ++f, mask >>= 1) {
          if (!(mask & 1)) continue;
          const int* cs = kFaceCorners[f];
          const double p02 = static_cast<double>(v[cs[0]]) * v[cs[2]];
          const double p13 = static_cast<double>(v[cs[1]]) * v[cs[3]];
          const bool zero_inside = v[cs[0]] < 0.0f;
          if (zero_inside ? p02 > p13 : p13 > p02) connect |= 1 << f;
        }
        const Entry& entry = table.entries[signs * 64 + connect];
        int32_t slot[16];
        for (int e = 0; e < 12; ++e) {
          if (!((entry.edges >> e) & 1)) continue;
          const int a = kEdgeCorners[e][0], b = kEdgeCorners[e][1];
          const int ai = i + (a & 1), aj = j + ((a >> 1) & 1), ak = (a >> 2) & 1;
          int32_t* cache;
          int32_t valid;
          if (e < 4) {
            cache = &x_edge[((k + ak) & 1) * static_cast<size_t>(nx) * ny + aj * nx + ai];
            valid = layer_valid[ak];
          } else if (e < 8) {
            cache = &y_edge[((k + ak) & 1) * static_cast<size_t>(nx) * ny + aj * nx + ai];
            valid = layer_valid[ak];
          } else {
            cache = &z_edge[static_cast<size_t>(aj) * nx + ai];
            valid = slab_first[k];
          }
          if (*cache < valid) {
            const double t = static_cast<double>(v[a]) / (static_cast<double>(v[a]) - v[b]);
            Eigen::Vector3d p(ai, aj, k + ak);
            p[e / 4] += t;
            *cache = static_cast<int32_t>(positions.size());
            positions.push_back(grid.origin + grid.spacing * p);
          }
          slot[e] = *cache;
        }
        for (int c = 0; c < entry.num_centres; ++c) {
          Eigen::Vector3d sum = Eigen::Vector3d::Zero();
          int n = 0;
          for (int e = 0; e < 12; ++e) {
            if ((entry.centre_edges[c] >> e) & 1) sum += positions[slot[e]], ++n;
          }
          slot[12 + c] = static_cast<int32_t>(positions.size());
          positions.push_back(sum / n);
        }
        for (int t = 0; t < entry.num_triangles; ++t) {
          triangles.insert(triangles.end(),
                           {slot[entry.triangles[t][0]], slot[entry.triangles[t][1]],
                            slot[entry.triangles[t][2]]});
        }
      }
    }
  }
  if (options.refine != nullptr) {
    for (Eigen::Vector3d& p : positions) {
      for (int s = 0; s < options.refine_steps; ++s) {
        const double f = (*options.refine)(p)-options.iso;
        const Eigen::Vector3d g = ImplicitGradient(*options.refine, p, 1e-4 * grid.spacing);
        if (g.squaredNorm() < 1e-20 || std::abs(f) < 1e-12) break;
        p -= f * g / g.squaredNorm();
      }
    }
  }
  if (options.normals != nullptr) {
    // The field's gradient where there is a field, else the grid's (central differences,
    // trilinearly interpolated).
    options.normals->resize(positions.size());
    for (size_t n = 0; n < positions.size(); ++n) {
      const Eigen::Vector3d g =
          options.refine != nullptr
              ? ImplicitGradient(*options.refine, positions[n], 1e-4 * grid.spacing)
              : GridGradient(grid, positions[n]);
      (*options.normals)[n] = g.normalized().cast<float>();
    }
  }
  Mesh mesh;
  mesh.positions.resize(static_cast<Eigen::Index>(positions.size()), 3);
  for (size_t n = 0; n < positions.size(); ++n)
    mesh.positions.row(n) = positions[n].cast<float>().transpose();
  const size_t count = triangles.size() / 3;
  mesh.face_offsets.resize(count + 1);
  for (size_t f = 0; f <= count; ++f) mesh.face_offsets[f] = static_cast<int32_t>(3 * f);
  mesh.corner_vertices = std::move(triangles);
  return mesh;
}

}  // namespace facies
