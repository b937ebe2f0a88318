#include "facies/physics/tissue_mesh.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>
#include <vector>

#include "facies/core/check.h"
#include "facies/core/error.h"
#include "facies/core/triangulation.h"
#include "facies/physics/tissue_forces.h"
#include "facies/rig/rig.h"

namespace facies {
namespace {

// Vertices other stages own: whatever the eyes' parameters (blink, wide, squint, gaze) move.
// The lids slide over the eyeballs, where the tissue would need a skull it does not have.
std::vector<uint8_t> EyeOwned(const Rig& rig) {
  const int n = rig.rest().NumVertices();
  std::vector<uint8_t> owned(n, 0);
  Positions posed;
  const float tolerance = 1e-6f * rig.face_scale();
  for (const RigParamRange& range : rig.param_layout()) {
    if (!range.stage.starts_with("eye_")) continue;
    for (int p = range.first; p < range.first + range.count; ++p) {
      for (const float value : {rig.params()[p].min, rig.params()[p].max}) {
        if (value == 0.0f) continue;
        RigParams params = rig.Neutral();
        params.values[p] = value;
        rig.DeformGeometry(params, &posed);
        for (int v = 0; v < n; ++v) {
          if ((posed.row(v) - rig.rest().positions.row(v)).squaredNorm() > tolerance * tolerance)
            owned[v] = 1;
        }
      }
    }
  }
  return owned;
}

// Total tissue depth at each column, in mesh units: the anchors' Gaussian blend with the
// default (tissue_options.h).
std::vector<float> Thickness(const Rig& rig, const Positions& points, const TissueOptions& options,
                             double meters_per_unit) {
  struct Anchor {
    Vec3f at;
    float radius, depth;
  };
  const float mm = static_cast<float>(1e-3 / meters_per_unit);
  const float scale = rig.face_scale();
  std::vector<Anchor> anchors;
  for (const ThicknessAnchor& a : options.thickness) {
    const Landmark* landmark = rig.rest().FindLandmark(a.landmark);
    if (landmark == nullptr) continue;  // another head's landmarks: the default there
    anchors.push_back({Vec3f(rig.rest().positions.row(landmark->vertex)) + scale * a.offset,
                       a.radius * scale, a.millimetres * mm});
  }
  std::vector<float> depth(points.rows());
  for (Eigen::Index c = 0; c < points.rows(); ++c) {
    const Vec3f p = points.row(c);
    float weight = options.default_weight, sum = options.default_weight * options.default_mm * mm;
    for (const Anchor& a : anchors) {
      const float w = std::exp(-(p - a.at).squaredNorm() / (a.radius * a.radius));
      weight += w;
      sum += w * a.depth;
    }
    depth[c] = sum / weight;
  }
  return depth;
}

// What the tissue needs of the rig, checked before any of it is read: a self-consistent head
// with faces and texture coordinates, and the rig's face regions for every vertex. A rig made
// by Rig::Restrict keeps positions only (no faces, texture coordinates or regions).
void CheckTissueRig(const Rig& rig) {
  const Mesh& head = rig.rest();
  head.Validate("tissue physics: the rig's head");
  const auto n = static_cast<size_t>(head.NumVertices());
  if (n == 0) throw Error("tissue physics: the rig's head has no vertices");
  FACIES_CHECK(static_cast<size_t>(rig.rest_normals().rows()) == n);
  std::vector<std::string> lacks;
  if (head.NumFaces() == 0) lacks.push_back("no faces");
  if (head.uv_layout() == UvLayout::kNone) lacks.push_back("no texture coordinates");
  const FaceRegions& regions = rig.regions();
  const bool no_regions = regions.fixed.size() != n || regions.lip_side.size() != n;
  if (no_regions) lacks.push_back("no face regions");
  if (lacks.empty()) return;
  std::string what = lacks[0];
  for (size_t i = 1; i < lacks.size(); ++i)
    what += (i + 1 == lacks.size() ? " and " : ", ") + lacks[i];
  throw Error("tissue physics: the rig's head has " + what +
              (no_regions ? " (a rig made by Rig::Restrict keeps positions only: add the physics "
                            "to the rig it was restricted from)"
                          : "") +
              "; the tissue is laid out over the skin's triangles by their texture coordinates, "
              "so it needs a rig built (Rig::Build) on a head with faces and texture coordinates");
}

// The prism under a tissue triangle between node surfaces `top` and top + 1.
TissuePrism LayerPrism(const std::array<int32_t, 3>& triangle, int top) {
  TissuePrism prism;
  for (int k = 0; k < 3; ++k) {
    prism.nodes[k] = TissueMesh::Node(triangle[k], top);
    prism.nodes[k + 3] = TissueMesh::Node(triangle[k], top + 1);
  }
  return prism;
}

}  // namespace

int TissueMesh::NumFreeNodes() const {
  return static_cast<int>(std::count(kinematic.begin(), kinematic.end(), uint8_t{0}));
}

void ColumnPoints(const TissueMesh& mesh, const Positions& pose, Positions* points) {
  points->resize(mesh.NumColumns(), 3);
  for (int c = 0; c < mesh.NumColumns(); ++c) {
    const auto& v = mesh.skin_vertices[c];
    const Vec3f& w = mesh.skin_weights[c];
    points->row(c) = w[0] * pose.row(v[0]) + w[1] * pose.row(v[1]) + w[2] * pose.row(v[2]);
  }
}

void TissueNormals(const TissueMesh& mesh, const Positions& points, int passes,
                   Positions* normals) {
  const int columns = mesh.NumColumns();
  normals->setZero(columns, 3);
  for (const auto& t : mesh.triangles) {
    const Vec3f a = points.row(t[0]), b = points.row(t[1]), c = points.row(t[2]);
    const Vec3f n = (b - a).cross(c - a);  // twice the area, outward
    for (const int32_t column : t) normals->row(column) += n.transpose();
  }
  for (int c = 0; c < columns; ++c) normals->row(c).normalize();
  // Smoothing spreads the direction of a crease over its neighbours, so that the columns of a
  // concave fold (the nasolabial fold, the lips' corners) do not cross below the skin.
  thread_local Positions sum;
  for (int pass = 0; pass < passes; ++pass) {
    sum = *normals;
    for (const auto& [a, b] : mesh.edges) {
      sum.row(a) += normals->row(b);
      sum.row(b) += normals->row(a);
    }
    for (int c = 0; c < columns; ++c) normals->row(c) = sum.row(c).normalized();
  }
}

TissueMesh BuildTissueMesh(const Rig& rig, const TissueOptions& options) {
  options.Check();
  CheckTissueRig(rig);
  const Mesh& head = rig.rest();
  const int n = head.NumVertices();
  TissueMesh mesh;
  mesh.meters_per_unit = head.MetersPerUnitOrCm();
  const double unit = mesh.meters_per_unit;

  // The skin that may take part, and the triangles wholly in it.
  std::vector<uint8_t> skin(n, 0);
  if (const Part* face = head.FindPart(PartRole::kFace)) {
    for (const int32_t v : face->vertices) skin[v] = 1;
  } else {
    std::fill(skin.begin(), skin.end(), 1);
  }
  const std::vector<uint8_t> eyes = EyeOwned(rig);
  for (int v = 0; v < n; ++v) {
    if (eyes[v] || rig.regions().fixed[v]) skin[v] = 0;
  }
  // The skin's triangles with their corners' texture coordinates.
  struct SkinTriangle {
    std::array<int32_t, 3> v;
    std::array<Vec2f, 3> uv;
  };
  std::vector<SkinTriangle> skin_triangles;
  const TriangulatedMesh triangulated = Triangulate(head);
  for (int t = 0; t < triangulated.triangles.rows(); ++t) {
    const auto tri = triangulated.triangles.row(t);
    if (!skin[tri(0)] || !skin[tri(1)] || !skin[tri(2)]) continue;
    SkinTriangle st;
    const int face = triangulated.face_of_triangle[t];
    for (int k = 0; k < 3; ++k) {
      st.v[k] = tri(k);
      for (int corner = head.face_offsets[face]; corner < head.face_offsets[face + 1]; ++corner) {
        if (head.corner_vertices[corner] == tri(k)) st.uv[k] = head.CornerUv(corner);
      }
    }
    skin_triangles.push_back(st);
  }
  if (skin_triangles.empty()) {
    throw Error(
        "tissue physics: the head has no skin triangles to grow the tissue on (the face part's, "
        "or every triangle's without one, less the lids and the fixed vertices)");
  }

  // Texture space to mesh units, on average, and the grid's step.
  double length_3d = 0, length_uv = 0;
  Eigen::AlignedBox2f bounds;
  for (const SkinTriangle& t : skin_triangles) {
    for (int k = 0; k < 3; ++k) {
      length_3d += (head.positions.row(t.v[k]) - head.positions.row(t.v[(k + 1) % 3])).norm();
      length_uv += (t.uv[k] - t.uv[(k + 1) % 3]).norm();
      bounds.extend(t.uv[k]);
    }
  }
  if (!(length_uv > 0)) throw Error("tissue physics: the skin's texture coordinates are all equal");
  if (!(length_3d > 0)) throw Error("tissue physics: the skin's vertices are all at one point");
  const float spacing_3d = static_cast<float>(options.spacing_mm * 1e-3 / unit);
  const float step = static_cast<float>(spacing_3d * length_uv / length_3d);
  if (!(step > 0) || !std::isfinite(step))
    throw Error("tissue physics: spacing_mm makes no grid over the skin's texture coordinates");
  // The grid is centred on the face's midline in texture space (the nose tip's), so that a
  // symmetric face gets a mirror-symmetric tissue.
  Vec2f origin = bounds.min();
  float midline = bounds.center().x();
  if (const Landmark* middle = head.FindLandmark("nose_tip")) {
    for (const SkinTriangle& t : skin_triangles) {
      for (int k = 0; k < 3; ++k) {
        if (t.v[k] == middle->vertex) {
          midline = t.uv[k].x();
          origin.x() = t.uv[k].x() - step * std::ceil((t.uv[k].x() - bounds.min().x()) / step);
        }
      }
    }
  }
  // The grid's size before it is cast to int (a tiny spacing would overflow it).
  const double grid_x = std::ceil((bounds.max().x() - origin.x()) / step) + 1;
  const double grid_y = std::ceil(bounds.sizes().y() / step) + 1;
  if (!(grid_x * grid_y <= 4e6))
    throw Error("tissue physics: spacing_mm makes a grid of more than 4 million points");
  const int nx = static_cast<int>(grid_x), ny = static_cast<int>(grid_y);

  // Which skin triangle holds a texture point, and where: buckets of the grid's cells.
  std::vector<std::vector<int32_t>> buckets(static_cast<size_t>(nx) * ny);
  auto cell_of = [&](const Vec2f& uv) {
    const Vec2f g = (uv - origin) / step;
    return Eigen::Vector2i(std::clamp(static_cast<int>(std::floor(g.x())), 0, nx - 1),
                           std::clamp(static_cast<int>(std::floor(g.y())), 0, ny - 1));
  };
  for (size_t t = 0; t < skin_triangles.size(); ++t) {
    Eigen::AlignedBox2f box;
    for (const Vec2f& uv : skin_triangles[t].uv) box.extend(uv);
    const Eigen::Vector2i lo = cell_of(box.min()), hi = cell_of(box.max());
    for (int j = lo.y(); j <= hi.y(); ++j) {
      for (int i = lo.x(); i <= hi.x(); ++i)
        buckets[static_cast<size_t>(j) * nx + i].push_back(static_cast<int32_t>(t));
    }
  }
  auto barycentric = [](const std::array<Vec2f, 3>& q, const Vec2f& p) {
    const Vec2f e1 = q[1] - q[0], e2 = q[2] - q[0], d = p - q[0];
    const float det = e1.x() * e2.y() - e1.y() * e2.x();
    if (det == 0) return Vec3f(-1, -1, -1);
    const float b1 = (d.x() * e2.y() - d.y() * e2.x()) / det;
    const float b2 = (e1.x() * d.y() - e1.y() * d.x()) / det;
    return Vec3f(1 - b1 - b2, b1, b2);
  };
  auto locate = [&](const Vec2f& uv, std::array<int32_t, 3>* vertices, Vec3f* weights) {
    const Eigen::Vector2i cell = cell_of(uv);
    for (const int32_t t : buckets[static_cast<size_t>(cell.y()) * nx + cell.x()]) {
      const Vec3f b = barycentric(skin_triangles[t].uv, uv);
      if (b.minCoeff() >= -1e-5f) {
        *vertices = skin_triangles[t].v;
        *weights = b.cwiseMax(0.0f) / b.cwiseMax(0.0f).sum();
        return true;
      }
    }
    return false;
  };

  // Grid points on the skin, and the cells whose four corners are (two triangles each).
  std::vector<int32_t> point_column(static_cast<size_t>(nx) * ny, -1);
  std::vector<std::array<int32_t, 3>> point_vertices(point_column.size());
  std::vector<Vec3f> point_weights(point_column.size());
  std::vector<uint8_t> on_skin(point_column.size(), 0);
  std::vector<uint8_t> cell_split(point_column.size(), 0);  // 0: no triangles, 1: 0-2, 2: 1-3
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const size_t g = static_cast<size_t>(j) * nx + i;
      on_skin[g] = locate(origin + step * Vec2f(static_cast<float>(i), static_cast<float>(j)),
                          &point_vertices[g], &point_weights[g]);
    }
  }
  auto point_at = [&](size_t g) {
    const auto& v = point_vertices[g];
    const Vec3f& w = point_weights[g];
    return Vec3f(w[0] * head.positions.row(v[0]) + w[1] * head.positions.row(v[1]) +
                 w[2] * head.positions.row(v[2]));
  };
  auto lip_side = [&](size_t g) {
    float side = 0;
    for (int k = 0; k < 3; ++k)
      side += point_weights[g][k] * rig.regions().lip_side[point_vertices[g][k]];
    return side;
  };
  auto add_column = [&](size_t g) {
    if (point_column[g] < 0) {
      point_column[g] = mesh.NumColumns();
      mesh.skin_vertices.push_back(point_vertices[g]);
      mesh.skin_weights.push_back(point_weights[g]);
    }
    return point_column[g];
  };
  for (int j = 0; j + 1 < ny; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      const size_t g[4] = {static_cast<size_t>(j) * nx + i, static_cast<size_t>(j) * nx + i + 1,
                           static_cast<size_t>(j + 1) * nx + i + 1,
                           static_cast<size_t>(j + 1) * nx + i};
      if (!on_skin[g[0]] || !on_skin[g[1]] || !on_skin[g[2]] || !on_skin[g[3]]) continue;
      // A cell must not bridge a gap the texture closes over (the lips, across the mouth), nor
      // stretch over far-apart skin.
      float lo = 2, hi = -2;
      bool far = false;
      for (int k = 0; k < 4; ++k) {
        const float side = lip_side(g[k]);
        lo = std::min(lo, side);
        hi = std::max(hi, side);
        if ((point_at(g[k]) - point_at(g[(k + 1) % 4])).norm() > 3.0f * spacing_3d) far = true;
      }
      if (far || hi - lo > 0.5f) continue;
      const Vec3f p0 = point_at(g[0]), p1 = point_at(g[1]), p2 = point_at(g[2]);
      // Outward as the skin: the winding whose normal agrees with the rig's normals there.
      const auto& v0 = point_vertices[g[0]];
      const Vec3f skin_normal = rig.rest_normals().row(v0[0]) + rig.rest_normals().row(v0[1]) +
                                rig.rest_normals().row(v0[2]);
      const bool flip = (p1 - p0).cross(p2 - p0).dot(skin_normal) < 0;
      const int32_t c[4] = {add_column(g[0]), add_column(g[1]), add_column(g[2]), add_column(g[3])};
      // Diagonals mirror each other across the midline: a symmetric face, a symmetric tissue.
      const bool diagonal02 = origin.x() + step * (static_cast<float>(i) + 0.5f) < midline;
      cell_split[g[0]] = diagonal02 ? 1 : 2;
      std::array<int32_t, 3> t1 =
          diagonal02 ? std::array{c[0], c[1], c[2]} : std::array{c[0], c[1], c[3]};
      std::array<int32_t, 3> t2 =
          diagonal02 ? std::array{c[0], c[2], c[3]} : std::array{c[1], c[2], c[3]};
      if (flip) {
        std::swap(t1[1], t1[2]);
        std::swap(t2[1], t2[2]);
      }
      mesh.triangles.push_back(t1);
      mesh.triangles.push_back(t2);
    }
  }
  if (mesh.triangles.empty()) throw Error("tissue physics: the skin is smaller than one grid cell");
  const int columns = mesh.NumColumns();
  auto key = [](int32_t a, int32_t b) {
    return (static_cast<uint64_t>(std::min(a, b)) << 32) | static_cast<uint32_t>(std::max(a, b));
  };
  {
    std::unordered_map<uint64_t, int> edge_uses;
    for (const auto& t : mesh.triangles) {
      for (int k = 0; k < 3; ++k) ++edge_uses[key(t[k], t[(k + 1) % 3])];
    }
    mesh.pinned.assign(columns, 0);
    for (const auto& [edge, uses] : edge_uses) {
      const auto a = static_cast<int32_t>(edge >> 32), b = static_cast<int32_t>(edge & 0xffffffffu);
      mesh.edges.push_back({a, b});
      if (uses == 1) mesh.pinned[a] = mesh.pinned[b] = 1;
    }
    std::sort(mesh.edges.begin(), mesh.edges.end());
  }
  Positions skin_points;
  ColumnPoints(mesh, head.positions, &skin_points);
  TissueNormals(mesh, skin_points, options.normal_smoothing, &mesh.normals);

  // The skin vertices the tissue carries: each on the grid triangle over its texture point.
  {
    std::vector<uint8_t> done(n, 0);
    for (const SkinTriangle& t : skin_triangles) {
      for (int k = 0; k < 3; ++k) {
        const int32_t v = t.v[k];
        if (done[v]) continue;
        done[v] = 1;
        const Vec2f g = (t.uv[k] - origin) / step;
        const int i = static_cast<int>(std::floor(g.x())), j = static_cast<int>(std::floor(g.y()));
        if (i < 0 || j < 0 || i + 1 >= nx || j + 1 >= ny) continue;
        const size_t corners[4] = {
            static_cast<size_t>(j) * nx + i, static_cast<size_t>(j) * nx + i + 1,
            static_cast<size_t>(j + 1) * nx + i + 1, static_cast<size_t>(j + 1) * nx + i};
        const uint8_t split = cell_split[corners[0]];
        if (split == 0) continue;
        int32_t c[4];
        for (int q = 0; q < 4; ++q) c[q] = point_column[corners[q]];
        // The cell's two triangles, in texture space.
        const std::array<Vec2f, 4> uv = {origin + step * Vec2f(float(i), float(j)),
                                         origin + step * Vec2f(float(i + 1), float(j)),
                                         origin + step * Vec2f(float(i + 1), float(j + 1)),
                                         origin + step * Vec2f(float(i), float(j + 1))};
        const std::array<std::array<int, 3>, 2> halves =
            split == 1 ? std::array{std::array{0, 1, 2}, std::array{0, 2, 3}}
                       : std::array{std::array{0, 1, 3}, std::array{1, 2, 3}};
        for (const auto& tri : halves) {
          const Vec3f b = barycentric({uv[tri[0]], uv[tri[1]], uv[tri[2]]}, t.uv[k]);
          if (b.minCoeff() < -1e-4f) continue;
          const std::array<int32_t, 3> cols = {c[tri[0]], c[tri[1]], c[tri[2]]};
          mesh.embedded.push_back({v, cols, b.cwiseMax(0.0f) / b.cwiseMax(0.0f).sum()});
          break;
        }
      }
    }
  }

  // Node surfaces along the smoothed normals, shortened where a prism would fold.
  std::vector<float> total = Thickness(rig, skin_points, options, unit);
  const float dermis_max = static_cast<float>(options.dermis_mm * 1e-3 / unit);
  mesh.rest.resize(static_cast<Eigen::Index>(columns) * TissueMesh::kSurfaces, 3);
  mesh.depth.assign(mesh.rest.rows(), 0.0f);
  auto place = [&]() {
    for (int c = 0; c < columns; ++c) {
      const float h = total[c];
      const float dermis = std::min(dermis_max, 0.2f * h);
      const float fascia = h * (1.0f - options.muscle_fraction);
      const std::array<float, TissueMesh::kSurfaces> depths = {0.0f, dermis, fascia, h};
      const Vec3f skin_point = skin_points.row(c);
      for (int s = 0; s < TissueMesh::kSurfaces; ++s) {
        const int node = TissueMesh::Node(c, s);
        mesh.depth[node] = depths[s];
        mesh.rest.row(node) = (skin_point - depths[s] * Vec3f(mesh.normals.row(c))).transpose();
      }
    }
  };
  // A prism folds where a node surface's triangle turns against its columns' normals (tall
  // prisms shear, so single tetrahedra may turn while the element holds: the volume is the
  // element's, physics/tissue_forces.h).
  auto folds = [&](const std::array<int32_t, 3>& t) {
    const Vec3f n = mesh.normals.row(t[0]) + mesh.normals.row(t[1]) + mesh.normals.row(t[2]);
    Vec3f gradient[6];
    for (int s = 0; s < TissueMesh::kSurfaces; ++s) {
      const Vec3f a = mesh.rest.row(TissueMesh::Node(t[0], s)),
                  b = mesh.rest.row(TissueMesh::Node(t[1], s)),
                  c = mesh.rest.row(TissueMesh::Node(t[2], s));
      if (!((b - a).cross(c - a).dot(n) > 0)) return true;
      if (s > 0 && !(TissuePrismVolume(mesh.rest, LayerPrism(t, s - 1), gradient) > 0)) return true;
    }
    return false;
  };
  std::vector<uint8_t> folded(columns, 0);
  auto find_folds = [&]() {
    std::fill(folded.begin(), folded.end(), uint8_t{0});
    bool any = false;
    for (const auto& t : mesh.triangles) {
      if (!folds(t)) continue;
      for (const int32_t column : t) folded[column] = 1;
      any = true;
    }
    return any;
  };
  place();
  const float shallowest = static_cast<float>(options.dermis_mm * 1e-3 / unit);
  for (int round = 0; round < 12; ++round) {
    if (!find_folds()) break;
    for (int c = 0; c < columns; ++c) {
      if (folded[c]) total[c] = std::max(shallowest, 0.8f * total[c]);
    }
    place();
  }
  // Where even a shallow tissue folds (a crease the texture grid cuts across), the skin is left
  // to the rig: those triangles go, and their columns follow the geometric pose.
  if (find_folds()) {
    std::erase_if(mesh.triangles, folds);
    if (mesh.triangles.empty())
      throw Error("tissue physics: every tissue triangle folds over (the skin is too creased)");
    for (int c = 0; c < columns; ++c) {
      if (folded[c]) mesh.pinned[c] = 1;
    }
    std::erase_if(mesh.embedded, [&](const TissueMesh::Embedded& e) {
      return mesh.pinned[e.columns[0]] && mesh.pinned[e.columns[1]] && mesh.pinned[e.columns[2]];
    });
  }

  // Kinematic nodes: the epidermis of the pinned columns (the rig's skin there); the tissue
  // below them is simulated.
  mesh.kinematic.assign(mesh.rest.rows(), 0);
  for (int c = 0; c < columns; ++c) {
    for (int s = 0; s < TissueMesh::kSurfaces; ++s) {
      if (mesh.pinned[c] && s == 0) mesh.kinematic[TissueMesh::Node(c, s)] = 1;
    }
  }

  // Prisms, their springs (each prism's volume shared by its 15 edges), masses.
  const std::array<const LayerMaterial*, 3> layers = {&options.dermis, &options.fat,
                                                      &options.muscle};
  std::unordered_map<uint64_t, int> spring_of;
  std::vector<float> mass(mesh.rest.rows(), 0.0f);
  auto add_spring = [&](int32_t a, int32_t b, float volume, const LayerMaterial& material) {
    if (mesh.kinematic[a] && mesh.kinematic[b]) return;  // nothing between two driven nodes
    // The force loop's own expression (tissue_forces.cc), so that the rest is exactly at rest.
    const float dx = mesh.rest(b, 0) - mesh.rest(a, 0), dy = mesh.rest(b, 1) - mesh.rest(a, 1),
                dz = mesh.rest(b, 2) - mesh.rest(a, 2);
    const float rest = std::sqrt(dx * dx + dy * dy + dz * dz);
    // A uniaxial stretch e of an element stores about E e^2 V / 2 when each of its 15 springs
    // has k = E V / (5 l^2) (the spring directions' sum of cos^4 is about 5 of 15).
    const float k = static_cast<float>(material.young_pa * unit) * volume / (5.0f * rest * rest);
    auto [it, inserted] = spring_of.try_emplace(key(a, b), static_cast<int>(mesh.springs.size()));
    if (inserted) {
      TissueSpring spring;
      spring.a = std::min(a, b);
      spring.b = std::max(a, b);
      spring.rest = rest;
      spring.knee = static_cast<float>(material.knee_strain) * rest;
      mesh.springs.push_back(spring);
    }
    TissueSpring& spring = mesh.springs[it->second];
    spring.k += k;
    spring.k_high += k * static_cast<float>(material.high_ratio);
    spring.knee = std::min(spring.knee, static_cast<float>(material.knee_strain) * rest);
    // Damping as a fraction of critical for this spring on its lighter node (set below).
    spring.damping = std::max(spring.damping, static_cast<float>(material.damping_ratio));
  };
  for (const auto& t : mesh.triangles) {
    for (int s = 0; s + 1 < TissueMesh::kSurfaces; ++s) {
      TissuePrism prism = LayerPrism(t, s);
      Vec3f gradient[6];
      prism.rest_volume = TissuePrismVolume(mesh.rest, prism, gradient);
      const LayerMaterial& material = *layers[s];
      prism.bulk = static_cast<float>(material.bulk_ratio * material.young_pa * unit);
      mesh.prisms.push_back(prism);
      const float share = prism.rest_volume / 15.0f;
      const auto& q = prism.nodes;
      for (int k = 0; k < 3; ++k) {
        const int k1 = (k + 1) % 3;
        add_spring(q[k], q[k1], share, material);          // top
        add_spring(q[k + 3], q[k1 + 3], share, material);  // bottom
        add_spring(q[k], q[k + 3], share, material);       // across the layer
        add_spring(q[k], q[k1 + 3], share, material);      // the side face's diagonals
        add_spring(q[k1], q[k + 3], share, material);
      }
      const float node_mass =
          static_cast<float>(options.density * prism.rest_volume * unit * unit * unit / 6.0);
      for (const int32_t node : q) mass[node] += node_mass;
    }
  }
  // A prism wholly on the border moves no simulated node.
  std::erase_if(mesh.prisms, [&](const TissuePrism& prism) {
    return std::all_of(prism.nodes.begin(), prism.nodes.end(),
                       [&](int32_t node) { return mesh.kinematic[node] != 0; });
  });
  mesh.mass.assign(mesh.rest.rows(), 0.0f);
  for (int node = 0; node < mesh.NumNodes(); ++node) {
    if (!mesh.kinematic[node]) mesh.mass[node] = mass[node];
  }
  for (TissueSpring& spring : mesh.springs) {
    // The lighter simulated node's mass on this spring: c = 2 zeta sqrt(k m).
    float m = 0;
    for (const int32_t node : {spring.a, spring.b}) {
      if (!mesh.kinematic[node]) m = m == 0 ? mass[node] : std::min(m, mass[node]);
    }
    spring.damping *= 2.0f * std::sqrt(spring.k * m);
  }
  // Sorted by first node, for locality in the force loop.
  std::sort(mesh.springs.begin(), mesh.springs.end(),
            [](const auto& x, const auto& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  mesh.attachment.assign(columns, 0.0f);
  for (const TissueSpring& spring : mesh.springs) {
    const int32_t ends[2][2] = {{spring.a, spring.b}, {spring.b, spring.a}};
    for (const auto& [fascia, bone] : ends) {
      if (fascia % TissueMesh::kSurfaces == TissueMesh::kFascia &&
          bone % TissueMesh::kSurfaces == TissueMesh::kBone)
        mesh.attachment[fascia / TissueMesh::kSurfaces] += spring.k;
    }
  }
  mesh.tether.resize(columns);
  for (int c = 0; c < columns; ++c) mesh.tether[c] = options.tether_ratio * mesh.attachment[c];
  return mesh;
}

}  // namespace facies
