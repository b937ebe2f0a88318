#include "scene.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "face_paint.h"
#include "facies/core/triangulation.h"

namespace facies::internal {
namespace {
constexpr float kPi = static_cast<float>(M_PI);
}  // namespace

bool Scene::Update(const Mesh& mesh) {
  size_t key = static_cast<size_t>(mesh.NumVertices()) * 1000003u +
               mesh.corner_vertices.size() * 31u + mesh.materials.size();
  // The looks and roles choose the colours and the eye paint: another mesh of the same size
  // with other looks (or, without looks, other colours) must be uploaded again.
  for (const Material& m : mesh.materials) {
    key = key * 31u + static_cast<size_t>(m.look);
    const Appearance look = AppearanceOf(m);
    for (float value : {look.color.x(), look.color.y(), look.color.z(), look.alpha, look.specular,
                        look.shininess, look.wrap}) {
      key = key * 1000003u + std::hash<float>()(value);
    }
  }
  for (const Part& p : mesh.parts)
    key = key * 31u + 3u * static_cast<size_t>(p.role) + static_cast<size_t>(p.side);
  if (key == this->key && triangles.rows() > 0) return false;
  this->key = key;
  const TriangulatedMesh t = Triangulate(mesh);
  // Group the triangles by material, opaque ones first, see-through ones after.
  std::vector<Appearance> looks;
  for (const Material& m : mesh.materials) looks.push_back(AppearanceOf(m));
  const int default_material = static_cast<int>(looks.size());
  looks.push_back(AppearanceOf(Look::kNone));
  std::vector<int> material_of(t.triangles.rows());
  for (Eigen::Index i = 0; i < t.triangles.rows(); ++i) {
    const int f = t.face_of_triangle[i];
    const int m = mesh.face_materials.empty() ? -1 : mesh.face_materials[f];
    material_of[i] = m < 0 ? default_material : m;
  }
  std::vector<int> order(looks.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return looks[a].alpha > looks[b].alpha; });
  triangles.resize(t.triangles.rows(), 3);
  ranges.clear();
  Eigen::Index row = 0;
  for (int m : order) {
    SceneRange range{looks[m], static_cast<int>(3 * row), 0};
    for (Eigen::Index i = 0; i < t.triangles.rows(); ++i) {
      if (material_of[i] == m) triangles.row(row++) = t.triangles.row(i);
    }
    range.count = static_cast<int>(3 * row) - range.first;
    if (range.count > 0 && range.look.alpha > 0.0f) ranges.push_back(range);
  }
  // Per-vertex colours: the material's, with a darker pupil in the middle of each iris.
  colors.assign(4 * static_cast<size_t>(mesh.NumVertices()), 1.0f);
  for (Eigen::Index i = 0; i < t.triangles.rows(); ++i) {
    const Appearance& look = looks[material_of[i]];
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c) colors[4 * t.triangles(i, k) + c] = look.color[c];
    }
  }
  // Eyes as the kit makes them, textured spheres: an inner iris sphere (the part with the iris
  // role, per side) inside a sclera sphere whose front cap is the clear cornea. Without the
  // textures, colour them by the angle from the eye's forward axis (+z at rest; the colours
  // then turn with the eye): pupil within 7 degrees, iris to 28, a dark limbal ring to 30; the
  // sclera's cap within 30 degrees is cut.
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const Part* iris = mesh.FindPart(PartRole::kIris, side);
    const Part* sclera = mesh.FindPart(PartRole::kSclera, side);
    if (iris == nullptr || sclera == nullptr || sclera->vertices.empty()) continue;
    Vec3f centre = Vec3f::Zero();
    for (int32_t v : sclera->vertices) centre += mesh.positions.row(v).transpose();
    centre /= static_cast<float>(sclera->vertices.size());
    // The eye's axis: toward the iris (so a mesh first seen looking sideways is coloured right).
    Vec3f forward = Vec3f::Zero();
    for (int32_t v : iris->vertices) forward += Vec3f(mesh.positions.row(v)) - centre;
    forward = forward.squaredNorm() > 0.0f ? Vec3f(forward.normalized()) : Vec3f::UnitZ();
    auto angle = [&](int32_t v) {
      const Vec3f d = (Vec3f(mesh.positions.row(v)) - centre).normalized();
      return std::acos(std::clamp(d.dot(forward), -1.0f, 1.0f)) * 180.0f / kPi;
    };
    for (int32_t v : iris->vertices) {
      const float a = angle(v);
      const float pupil = a < 6.0f ? 1.0f : a < 7.5f ? (7.5f - a) / 1.5f : 0.0f;
      const float ring = a < 26.0f ? 0.0f : std::min((a - 26.0f) / 3.0f, 1.0f);
      for (int c = 0; c < 3; ++c) {
        float& value = colors[4 * v + c];
        value = value * (1.0f - pupil) * (1.0f - 0.75f * ring) + 0.02f * pupil;
      }
    }
    for (int32_t v : sclera->vertices) {
      if (angle(v) < 30.0f) colors[4 * v + 3] = 0.0f;
    }
    // The lower lash cards, untextured, read as a grey crescent under the eye: leave them out
    // and keep the upper lashes' dark line.
    if (const Part* lashes = mesh.FindPart(PartRole::kLashes, side)) {
      for (int32_t v : lashes->vertices) {
        if (mesh.positions(v, 1) < centre.y()) colors[4 * v + 3] = 0.0f;
      }
    }
  }
  internal::PaintFaceDetails(mesh, &colors);
  for (SceneRange& range : ranges) {
    for (int i = range.first; i < range.first + range.count && !range.alpha_test; ++i) {
      range.alpha_test = colors[4 * static_cast<size_t>(triangles.data()[i]) + 3] < 0.5f;
    }
  }
  // Opaque ranges without cuts first (early depth testing culls what they hide), then the cut
  // ones, then the see-through ones.
  std::stable_sort(ranges.begin(), ranges.end(), [](const SceneRange& a, const SceneRange& b) {
    const int ka = a.look.alpha < 1.0f ? 2
                   : a.alpha_test      ? 1
                                       : 0,
              kb = b.look.alpha < 1.0f ? 2
                   : b.alpha_test      ? 1
                                       : 0;
    return ka < kb;
  });
  return true;
}

}  // namespace facies::internal
