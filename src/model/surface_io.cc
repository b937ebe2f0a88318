#include "facies/model/surface_io.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/limits.h"
#include "facies/model/adaptive_tessellation.h"
#include "facies/model/hierarchical_surface.h"
#include "facies/model/marching_cubes.h"
#include "facies/model/nurbs.h"
#include "facies_internal/json_fields.h"

namespace facies {
namespace {

using nlohmann::json;

using internal::Field;
using internal::Range;

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw Error(where + ": " + what);
}

// Every length, coordinate and parameter in a surface file: finite and within
// limits::kMaxCoordinate, so that sampling and tessellation keep their precision.
const Range kCoordinate = Range::Within(limits::kMaxCoordinate);

double Number(const Field& j, const char* field) { return j.Number(field, kCoordinate); }

// A JSON [x, y, z] of coordinates.
Eigen::Vector3d Xyz(const Field& value, const char* what = "[x, y, z]") {
  return value.AsVector<3>(what, kCoordinate, "coordinates");
}

Eigen::Vector3d Vector(const Field& j, const char* field) { return Xyz(j.Get(field, "[x, y, z]")); }

// `depth` (the nesting) and `*read_so_far` (shapes) are both bounded (limits::kMaxCsgDepth and
// kMaxCsgShapes), since the field calls every shape at every sample, through one call per level.
ImplicitField Shape(const Field& j, int depth, int* read_so_far) {
  using namespace implicit;
  if (depth > limits::kMaxCsgDepth) {
    j.Fail("shapes are nested more than " + std::to_string(limits::kMaxCsgDepth) + " deep");
  }
  if (++*read_so_far > limits::kMaxCsgShapes) {
    j.Fail("more than " + std::to_string(limits::kMaxCsgShapes) + " shapes in one scene");
  }
  if (!j.IsObject() || j.Size() != 1)
    j.Expected("one shape: {\"sphere\": {...}}, {\"union\": [...]}, ...");
  const std::string kind = j.json().items().begin().key();
  const Field body = j.Get(kind);
  auto list = [&](size_t at_least) {
    const std::optional<Field> listed = body.IsObject() ? body.Find("shapes") : std::nullopt;
    const Field& shapes = listed ? *listed : body;
    const std::string what = std::to_string(at_least) + " or more shapes";
    if (!shapes.IsArray() || shapes.Size() < at_least) shapes.Expected(what);
    std::vector<ImplicitField> out;
    for (const Field& shape : shapes.Elements(what))
      out.push_back(Shape(shape, depth + 1, read_so_far));
    return out;
  };
  if (kind == "sphere") return Sphere(Vector(body, "centre"), Number(body, "radius"));
  if (kind == "ellipsoid") return Ellipsoid(Vector(body, "centre"), Vector(body, "radii"));
  if (kind == "box") return Box(Vector(body, "centre"), Vector(body, "half_sizes"));
  if (kind == "capsule")
    return Capsule(Vector(body, "a"), Vector(body, "b"), Number(body, "radius"));
  if (kind == "cylinder")
    return Cylinder(Vector(body, "point"), Vector(body, "axis"), Number(body, "radius"));
  if (kind == "torus")
    return Torus(Vector(body, "centre"), Number(body, "major"), Number(body, "minor"));
  if (kind == "plane") return Plane(Vector(body, "normal"), Number(body, "offset"));
  if (kind == "union" || kind == "intersection") {
    std::vector<ImplicitField> shapes = list(2);
    ImplicitField out = shapes[0];
    for (size_t i = 1; i < shapes.size(); ++i)
      out = kind == "union" ? Union(out, shapes[i]) : Intersection(out, shapes[i]);
    return out;
  }
  if (kind == "difference") {
    std::vector<ImplicitField> shapes = list(2);
    ImplicitField out = shapes[0];
    for (size_t i = 1; i < shapes.size(); ++i) out = Difference(out, shapes[i]);
    return out;
  }
  if (kind == "smooth_union") {
    std::vector<ImplicitField> shapes = list(2);
    const double radius = Number(body, "radius");
    ImplicitField out = shapes[0];
    for (size_t i = 1; i < shapes.size(); ++i) out = SmoothUnion(out, shapes[i], radius);
    return out;
  }
  if (kind == "transform") {
    body.Object();
    Eigen::Affine3d world_from_local = Eigen::Affine3d::Identity();
    if (body.Has("translate")) world_from_local.translate(Vector(body, "translate"));
    if (body.Has("rotate_deg")) {
      const Eigen::Vector3d r = Vector(body, "rotate_deg") * M_PI / 180.0;
      world_from_local.rotate(Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()));
    }
    return Transform(Shape(body.Get("shape", "a shape"), depth + 1, read_so_far),
                     world_from_local.matrix());
  }
  body.Fail(
      "unknown shape (sphere, ellipsoid, box, capsule, cylinder, torus, plane, union, "
      "intersection, difference, smooth_union, transform)");
}

std::vector<double> Numbers(const Field& j, const char* field) {
  return j.Get(field, "numbers").AsNumbers(kCoordinate);
}

Mesh Nurbs(const Field& root, std::optional<double> tolerance, int64_t max_samples) {
  const std::string& source = root.source();
  NurbsSurface s;
  if (const auto sphere = root.Find("sphere")) {
    s = NurbsSurface::Sphere(Number(*sphere, "radius"));
  } else if (const auto cylinder = root.Find("cylinder")) {
    s = NurbsSurface::Cylinder(Number(*cylinder, "radius"), Number(*cylinder, "height"));
  } else {
    const std::vector<double> degree = Numbers(root, "degree");
    const std::vector<double> count = Numbers(root, "count");
    if (degree.size() != 2 || count.size() != 2) Fail(source, "degree, count: expected [u, v]");
    for (const double d : degree) {
      if (d != std::floor(d) || d < 1 || d > 15)
        root.Get("degree").Expected("whole numbers 1..15 each way");
    }
    for (const double c : count) {
      if (c != std::floor(c) || c < 2 || c > 4096)
        root.Get("count").Expected("whole numbers 2..4096 each way");
    }
    s.degree_u = static_cast<int>(degree[0]);
    s.degree_v = static_cast<int>(degree[1]);
    s.count_u = static_cast<int>(count[0]);
    s.count_v = static_cast<int>(count[1]);
    s.knots_u = Numbers(root, "knots_u");
    s.knots_v = Numbers(root, "knots_v");
    for (const Field& point : root.Get("points", "[[x, y, z], ...]").Elements("[[x, y, z], ...]"))
      s.points.push_back(Xyz(point));
    if (root.Has("weights")) s.weights = Numbers(root, "weights");
  }
  try {
    s.Validate();
  } catch (const Error& e) {
    Fail(source, e.what());
  }
  // Hierarchical overlays (Forsey-Bartels), if any.
  HierarchicalSurface h{s, {}};
  if (const auto overlays = root.Find("overlays")) {
    for (const Field& o : overlays->Elements()) {
      o.Object();
      const std::vector<double> rect = Numbers(o, "rect"), count = Numbers(o, "count");
      if (rect.size() != 4) o.Get("rect").Expected("[u0, u1, v0, v1]");
      if (count.size() != 2 || count[0] != std::floor(count[0]) || count[1] != std::floor(count[1]))
        o.Get("count").Expected("[count_u, count_v]");
      SurfaceOverlay overlay;
      overlay.u0 = rect[0], overlay.u1 = rect[1], overlay.v0 = rect[2], overlay.v1 = rect[3];
      overlay.count_u = static_cast<int>(std::clamp(count[0], -1.0, 1e6));
      overlay.count_v = static_cast<int>(std::clamp(count[1], -1.0, 1e6));
      for (const Field& d : o.Get("offsets", "[[x, y, z], ...]").Elements("[[x, y, z], ...]"))
        overlay.offsets.push_back(Xyz(d));
      try {
        overlay.Validate();
      } catch (const Error& e) {
        o.Fail(e.what());
      }
      h.overlays.push_back(std::move(overlay));
    }
  }
  // Adaptive, the mesh within a distance of the surface: the caller's tolerance, else the
  // file's {"tolerance": t}.
  const std::optional<Field> tessellation = root.Find("tessellation");
  if (tolerance) {
    if (!(*tolerance > 0)) Fail(source, "the tolerance must be a positive distance");
  } else if (tessellation && tessellation->IsObject()) {
    tolerance = tessellation->Number("tolerance", Range::Above(0.0), std::nullopt, "a distance");
  }
  if (tolerance) {
    AdaptiveTessellationOptions options;
    options.tolerance = *tolerance;
    options.max_cells = std::min(options.max_cells, max_samples);
    try {
      return TessellateAdaptive(ParametricOf(h), options);
    } catch (const Error& e) {
      Fail(source, e.what());
    }
  }
  int su = 48, sv = 24;
  if (tessellation) {
    const char* what = "[segments_u, segments_v], 1..4096, or {\"tolerance\": distance}";
    if (!tessellation->IsArray()) tessellation->Expected(what);
    const std::vector<double> t = tessellation->AsNumbers(kCoordinate);
    if (t.size() != 2 || t[0] < 1 || t[1] < 1 || t[0] > 4096 || t[1] > 4096)
      tessellation->Expected(what);
    su = static_cast<int>(t[0]);
    sv = static_cast<int>(t[1]);
  }
  if (static_cast<int64_t>(su + 1) * (sv + 1) > max_samples) {
    Fail(source + ": tessellation", std::to_string(su) + " x " + std::to_string(sv) +
                                        " segments would make more than " +
                                        std::to_string(max_samples) + " vertices");
  }
  return Tessellate(h, su, sv);
}

}  // namespace

Mesh SurfaceFromJson(std::string_view text, std::string_view source_view,
                     const SurfaceReadOptions& read) {
  const std::string source(source_view);
  const json document = internal::ParseJson(text, source);
  const Field root(document, source);
  if (const auto version = root.Find("facies_nurbs")) {
    version->AsVersion(kSurfaceVersion);
    return Nurbs(root, read.tolerance, read.max_samples);
  }
  if (read.tolerance)
    Fail(source, "a tolerance applies to NURBS surfaces; an implicit scene has its grid");
  if (!root.Has("facies_implicit"))
    Fail(source, "expected {\"facies_nurbs\": 1, ...} or {\"facies_implicit\": 1, ...}");
  root.Get("facies_implicit").AsVersion(kSurfaceVersion);
  int read_so_far = 0;
  const ImplicitField field = Shape(root.Get("shape", "a shape"), 0, &read_so_far);
  const Field grid = root.Get("grid", "{min, max, spacing}");
  grid.Object("{min, max, spacing}");
  VoxelGrid samples;
  const Eigen::Vector3d min = Vector(grid, "min"), max = Vector(grid, "max");
  const double spacing = Number(grid, "spacing");
  try {
    samples = SampleField(field, min, max, spacing, read.max_samples);
  } catch (const Error& e) {
    grid.Fail(e.what());
  }
  PolygoniseOptions options;
  options.refine = &field;
  Mesh mesh = Polygonise(samples, options);
  if (mesh.NumFaces() == 0) Fail(source, "the shape has no surface inside the grid");
  return mesh;
}

Mesh ReadSurface(const std::filesystem::path& path, const SurfaceReadOptions& options) {
  return SurfaceFromJson(ReadFileToString(path), path.string(), options);
}

void WriteNrrd(const VoxelGrid& grid, const std::filesystem::path& path) {
  char header[512];
  std::snprintf(header, sizeof header,
                "NRRD0004\n# written by facies: the distance to the surface, negative inside\n"
                "type: float\ndimension: 3\nsizes: %d %d %d\nspace: right-anterior-superior\n"
                "space directions: (%.9g,0,0) (0,%.9g,0) (0,0,%.9g)\nspace origin: "
                "(%.9g,%.9g,%.9g)\nencoding: raw\nendian: little\n\n",
                grid.nx, grid.ny, grid.nz, grid.spacing, grid.spacing, grid.spacing,
                grid.origin.x(), grid.origin.y(), grid.origin.z());
  std::string bytes = header;
  const size_t at = bytes.size();
  bytes.resize(at + grid.values.size() * sizeof(float));
  std::memcpy(bytes.data() + at, grid.values.data(), grid.values.size() * sizeof(float));
  WriteFileAtomically(path, bytes);
}

}  // namespace facies
