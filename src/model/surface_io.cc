#include "facies/model/surface_io.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/json_text.h"
#include "facies/core/limits.h"
#include "facies/model/adaptive_tessellation.h"
#include "facies/model/hierarchical_surface.h"
#include "facies/model/marching_cubes.h"
#include "facies/model/nurbs.h"

namespace facies {
namespace {

using nlohmann::json;

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw Error(where + ": " + what);
}

// Every length, coordinate and parameter in a surface file: finite and within
// limits::kMaxCoordinate, so that sampling and tessellation keep their precision.
bool InRange(double value) { return std::abs(value) <= limits::kMaxCoordinate; }

double Number(const json& j, const char* field, const std::string& where) {
  if (!j.contains(field) || !j[field].is_number()) Fail(where + "." + field, "expected a number");
  const double value = j[field].get<double>();
  if (!InRange(value)) {
    Fail(where + "." + field, "expected a number within +-" + FormatNumber(limits::kMaxCoordinate) +
                                  ", got " + Excerpt(j[field].dump()));
  }
  return value;
}

// A JSON [x, y, z]; anything else fails at `at` with `what`.
Eigen::Vector3d Xyz(const json& value, const std::string& at,
                    const char* what = "expected [x, y, z]") {
  if (!value.is_array() || value.size() != 3 || !value[0].is_number() || !value[1].is_number() ||
      !value[2].is_number())
    Fail(at, what);
  const Eigen::Vector3d xyz(value[0].get<double>(), value[1].get<double>(), value[2].get<double>());
  if (!InRange(xyz.x()) || !InRange(xyz.y()) || !InRange(xyz.z())) {
    Fail(at, "expected coordinates within +-" + FormatNumber(limits::kMaxCoordinate) + ", got " +
                 Excerpt(value.dump()));
  }
  return xyz;
}

Eigen::Vector3d Vector(const json& j, const char* field, const std::string& where) {
  const std::string at = where + "." + field;
  if (!j.contains(field)) Fail(at, "expected [x, y, z]");
  return Xyz(j[field], at);
}

// `depth` (the nesting) and `*read_so_far` (shapes) are both bounded (limits::kMaxCsgDepth and
// kMaxCsgShapes), since the field calls every shape at every sample, through one call per level.
ImplicitField Shape(const json& j, const std::string& where, int depth, int* read_so_far) {
  using namespace implicit;
  if (depth > limits::kMaxCsgDepth) {
    Fail(where, "shapes are nested more than " + std::to_string(limits::kMaxCsgDepth) + " deep");
  }
  if (++*read_so_far > limits::kMaxCsgShapes) {
    Fail(where, "more than " + std::to_string(limits::kMaxCsgShapes) + " shapes in one scene");
  }
  if (!j.is_object() || j.size() != 1)
    Fail(where, "expected one shape: {\"sphere\": {...}}, {\"union\": [...]}, ...");
  // Not a structured binding: clang 14 cannot capture one in the lambda below.
  const std::string kind = j.items().begin().key();
  const json& body = j.items().begin().value();
  const std::string at = where + "." + Excerpt(kind, 24);
  auto list = [&](size_t at_least) {
    // By pointer: a conditional of json values would copy the whole subtree, recursively.
    static const json kNone;
    const json* list_of = &kNone;
    if (body.is_array()) list_of = &body;
    if (body.is_object() && body.contains("shapes")) list_of = &body["shapes"];
    const json& shapes = *list_of;
    if (!shapes.is_array() || shapes.size() < at_least)
      Fail(at, "expected " + std::to_string(at_least) + " or more shapes");
    std::vector<ImplicitField> out;
    for (size_t i = 0; i < shapes.size(); ++i)
      out.push_back(Shape(shapes[i], at + "[" + std::to_string(i) + "]", depth + 1, read_so_far));
    return out;
  };
  if (kind == "sphere") return Sphere(Vector(body, "centre", at), Number(body, "radius", at));
  if (kind == "ellipsoid") return Ellipsoid(Vector(body, "centre", at), Vector(body, "radii", at));
  if (kind == "box") return Box(Vector(body, "centre", at), Vector(body, "half_sizes", at));
  if (kind == "capsule")
    return Capsule(Vector(body, "a", at), Vector(body, "b", at), Number(body, "radius", at));
  if (kind == "cylinder")
    return Cylinder(Vector(body, "point", at), Vector(body, "axis", at),
                    Number(body, "radius", at));
  if (kind == "torus")
    return Torus(Vector(body, "centre", at), Number(body, "major", at), Number(body, "minor", at));
  if (kind == "plane") return Plane(Vector(body, "normal", at), Number(body, "offset", at));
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
    const double radius = Number(body, "radius", at);
    ImplicitField out = shapes[0];
    for (size_t i = 1; i < shapes.size(); ++i) out = SmoothUnion(out, shapes[i], radius);
    return out;
  }
  if (kind == "transform") {
    Eigen::Affine3d world_from_local = Eigen::Affine3d::Identity();
    if (body.contains("translate")) world_from_local.translate(Vector(body, "translate", at));
    if (body.contains("rotate_deg")) {
      const Eigen::Vector3d r = Vector(body, "rotate_deg", at) * M_PI / 180.0;
      world_from_local.rotate(Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()));
    }
    if (!body.contains("shape")) Fail(at, "shape: missing");
    return Transform(Shape(body["shape"], at + ".shape", depth + 1, read_so_far),
                     world_from_local.matrix());
  }
  Fail(at,
       "unknown shape (sphere, ellipsoid, box, capsule, cylinder, torus, plane, union, "
       "intersection, difference, smooth_union, transform)");
}

std::vector<double> Numbers(const json& j, const char* field, const std::string& where) {
  if (!j.contains(field) || !j[field].is_array()) Fail(where + "." + field, "expected numbers");
  std::vector<double> out;
  for (const json& v : j[field]) {
    if (!v.is_number() || !InRange(v.get<double>()))
      Fail(where + "." + field,
           "expected numbers within +-" + FormatNumber(limits::kMaxCoordinate));
    out.push_back(v.get<double>());
  }
  return out;
}

Mesh Nurbs(const json& root, const std::string& source, std::optional<double> tolerance,
           int64_t max_samples) {
  NurbsSurface s;
  if (root.contains("sphere")) {
    s = NurbsSurface::Sphere(Number(root["sphere"], "radius", source + ": sphere"));
  } else if (root.contains("cylinder")) {
    const std::string at = source + ": cylinder";
    s = NurbsSurface::Cylinder(Number(root["cylinder"], "radius", at),
                               Number(root["cylinder"], "height", at));
  } else {
    const std::vector<double> degree = Numbers(root, "degree", source);
    const std::vector<double> count = Numbers(root, "count", source);
    if (degree.size() != 2 || count.size() != 2) Fail(source, "degree, count: expected [u, v]");
    for (const double d : degree) {
      if (d != std::floor(d) || d < 1 || d > 15)
        Fail(source + ": degree", "expected 1..15 each way");
    }
    for (const double c : count) {
      if (c != std::floor(c) || c < 2 || c > 4096)
        Fail(source + ": count", "expected 2..4096 each way");
    }
    s.degree_u = static_cast<int>(degree[0]);
    s.degree_v = static_cast<int>(degree[1]);
    s.count_u = static_cast<int>(count[0]);
    s.count_v = static_cast<int>(count[1]);
    s.knots_u = Numbers(root, "knots_u", source);
    s.knots_v = Numbers(root, "knots_v", source);
    if (!root.contains("points") || !root["points"].is_array())
      Fail(source + ": points", "expected [[x, y, z], ...]");
    for (size_t i = 0; i < root["points"].size(); ++i)
      s.points.push_back(Xyz(root["points"][i], source + ": points[" + std::to_string(i) + "]"));
    if (root.contains("weights")) s.weights = Numbers(root, "weights", source);
  }
  try {
    s.Validate();
  } catch (const Error& e) {
    Fail(source, e.what());
  }
  // Hierarchical overlays (Forsey-Bartels), if any.
  HierarchicalSurface h{s, {}};
  if (root.contains("overlays")) {
    if (!root["overlays"].is_array()) Fail(source + ": overlays", "expected an array");
    for (size_t i = 0; i < root["overlays"].size(); ++i) {
      const std::string at = source + ": overlays[" + std::to_string(i) + "]";
      const json& o = root["overlays"][i];
      if (!o.is_object()) Fail(at, "expected an object");
      const std::vector<double> rect = Numbers(o, "rect", at), count = Numbers(o, "count", at);
      if (rect.size() != 4) Fail(at + ".rect", "expected [u0, u1, v0, v1]");
      if (count.size() != 2 || count[0] != std::floor(count[0]) || count[1] != std::floor(count[1]))
        Fail(at + ".count", "expected [count_u, count_v]");
      SurfaceOverlay overlay;
      overlay.u0 = rect[0], overlay.u1 = rect[1], overlay.v0 = rect[2], overlay.v1 = rect[3];
      overlay.count_u = static_cast<int>(std::clamp(count[0], -1.0, 1e6));
      overlay.count_v = static_cast<int>(std::clamp(count[1], -1.0, 1e6));
      if (!o.contains("offsets") || !o["offsets"].is_array())
        Fail(at + ".offsets", "expected [[x, y, z], ...]");
      for (const json& d : o["offsets"])
        overlay.offsets.push_back(Xyz(d, at + ".offsets", "expected [[x, y, z], ...]"));
      try {
        overlay.Validate();
      } catch (const Error& e) {
        Fail(at, e.what());
      }
      h.overlays.push_back(std::move(overlay));
    }
  }
  // Adaptive, the mesh within a distance of the surface: the caller's tolerance, else the
  // file's {"tolerance": t}.
  if (tolerance) {
    if (!(*tolerance > 0)) Fail(source, "the tolerance must be a positive distance");
  } else if (root.contains("tessellation") && root["tessellation"].is_object()) {
    const json& t = root["tessellation"];
    if (!t.contains("tolerance") || !t["tolerance"].is_number() ||
        !(t["tolerance"].get<double>() > 0))
      Fail(source + ": tessellation.tolerance", "expected a positive distance");
    tolerance = t["tolerance"].get<double>();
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
  if (root.contains("tessellation")) {
    const std::vector<double> t = Numbers(root, "tessellation", source);
    if (t.size() != 2 || t[0] < 1 || t[1] < 1 || t[0] > 4096 || t[1] > 4096)
      Fail(source + ": tessellation",
           "expected [segments_u, segments_v], 1..4096, or {\"tolerance\": distance}");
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
  CheckJsonNesting(text, source);
  const json root = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded()) Fail(source, "not valid JSON");
  if (root.is_object() && root.contains("facies_nurbs"))
    return Nurbs(root, source, read.tolerance, read.max_samples);
  if (read.tolerance)
    Fail(source, "a tolerance applies to NURBS surfaces; an implicit scene has its grid");
  if (!root.is_object() || !root.contains("facies_implicit"))
    Fail(source, "expected {\"facies_nurbs\": 1, ...} or {\"facies_implicit\": 1, ...}");
  if (!root.contains("shape")) Fail(source, "shape: missing");
  int read_so_far = 0;
  const ImplicitField field = Shape(root["shape"], source + ": shape", 0, &read_so_far);
  if (!root.contains("grid") || !root["grid"].is_object())
    Fail(source, "grid: expected {min, max, spacing}");
  const json& grid = root["grid"];
  const std::string at = source + ": grid";
  VoxelGrid samples;
  const Eigen::Vector3d min = Vector(grid, "min", at), max = Vector(grid, "max", at);
  const double spacing = Number(grid, "spacing", at);
  try {
    samples = SampleField(field, min, max, spacing, read.max_samples);
  } catch (const Error& e) {
    Fail(at, e.what());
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
