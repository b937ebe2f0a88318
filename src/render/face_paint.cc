#include "face_paint.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace facies::internal {
namespace {

using Vec2 = Eigen::Vector2f;

// Texture coordinates per vertex (a vertex's first corner's), or empty.
std::vector<Vec2> VertexUvs(const Mesh& mesh) {
  std::vector<Vec2> out;
  switch (mesh.uv_layout()) {
    case UvLayout::kNone:
      return out;
    case UvLayout::kPerVertex:
      for (int v = 0; v < mesh.NumVertices(); ++v) out.emplace_back(mesh.uvs(v, 0), mesh.uvs(v, 1));
      return out;
    case UvLayout::kPerCorner: {
      out.assign(mesh.NumVertices(), Vec2(NAN, NAN));
      for (size_t c = 0; c < mesh.corner_vertices.size(); ++c) {
        Vec2& uv = out[mesh.corner_vertices[c]];
        if (std::isnan(uv.x()))
          uv = Vec2(mesh.uvs(mesh.corner_uvs[c], 0), mesh.uvs(mesh.corner_uvs[c], 1));
      }
      return out;
    }
  }
  return out;
}

float SegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const float t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12f), 0.0f, 1.0f);
  return (p - (a + t * ab)).norm();
}

// Signed distance to a closed polygon: negative inside.
float PolygonDistance(const Vec2& p, const std::vector<Vec2>& polygon) {
  float distance = 1e30f;
  bool inside = false;
  for (size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Vec2 &a = polygon[i], &b = polygon[j];
    distance = std::min(distance, SegmentDistance(p, a, b));
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside ? -distance : distance;
}

float SmootherStep(float edge0, float edge1, float x) {
  const float t = std::clamp((x - edge0) / (edge1 - edge0), 0.0f, 1.0f);
  return t * t * t * (t * (6.0f * t - 15.0f) + 10.0f);
}

void Tint(std::vector<float>* rgba, int v, const Vec3f& color, float amount) {
  for (int c = 0; c < 3; ++c) {
    float& value = (*rgba)[4 * v + c];
    value += amount * (color[c] - value);
  }
}

}  // namespace

void PaintFaceDetails(const Mesh& mesh, std::vector<float>* rgba) {
  // The mouth's interior: little light reaches into it, the less the deeper (an ambient
  // occlusion by depth behind the lips: the front teeth bright, the molars and the back of
  // the tongue in shadow).
  const Vec3f interior(0.24f, 0.08f, 0.08f);
  if (const Part* socket = mesh.FindPart(PartRole::kMouthSocket)) {
    for (int32_t v : socket->vertices) Tint(rgba, v, interior, 1.0f);
  }
  const Landmark* inner_lip = mesh.FindLandmark("upper_lip_inner_center");
  const Landmark* left_eye_corner = mesh.FindLandmark("left_eye_outer_corner");
  const Landmark* right_eye_corner = mesh.FindLandmark("right_eye_outer_corner");
  if (inner_lip != nullptr && left_eye_corner != nullptr && right_eye_corner != nullptr) {
    // Depth behind the front teeth (or the lips, for a head without teeth).
    float front = mesh.positions(inner_lip->vertex, 2);
    if (const Part* teeth = mesh.FindPart(PartRole::kTeeth);
        teeth != nullptr && !teeth->vertices.empty()) {
      front = -1e30f;
      for (int32_t v : teeth->vertices) front = std::max(front, mesh.positions(v, 2));
    }
    const float reach = 0.25f * (mesh.positions.row(left_eye_corner->vertex) -
                                 mesh.positions.row(right_eye_corner->vertex))
                                    .norm();  // about 2 cm on the built-in head
    for (const PartRole role : {PartRole::kTeeth, PartRole::kGumsAndTongue}) {
      const Part* part = mesh.FindPart(role);
      if (part == nullptr) continue;
      for (int32_t v : part->vertices) {
        const float depth = std::max(0.0f, front - mesh.positions(v, 2));
        // Toward the mouth's shadowed red, not toward grey.
        Tint(rgba, v, interior, 1.0f - std::exp(-depth / reach));
      }
    }
  }
  const std::vector<Vec2> uv = VertexUvs(mesh);
  const Part* skin = mesh.FindPart(PartRole::kFace);
  if (uv.empty() || skin == nullptr) return;
  auto at = [&](const char* name) -> const Vec2* {
    const Landmark* landmark = mesh.FindLandmark(name);
    return landmark == nullptr || std::isnan(uv[landmark->vertex].x()) ? nullptr
                                                                       : &uv[landmark->vertex];
  };
  // The outer lip contour, in the 68-point order (48-59).
  const std::array<const char*, 12> lip_names = {
      "right_mouth_corner",     "upper_lip_right_outer", "upper_lip_right_peak",
      "upper_lip_outer_center", "upper_lip_left_peak",   "upper_lip_left_outer",
      "left_mouth_corner",      "lower_lip_left_outer",  "lower_lip_left",
      "lower_lip_outer_center", "lower_lip_right",       "lower_lip_right_outer"};
  std::vector<Vec2> lips;
  for (const char* name : lip_names) {
    if (const Vec2* p = at(name)) lips.push_back(*p);
  }
  const Vec2* left_eye = at("left_eye_outer_corner");
  const Vec2* right_eye = at("right_eye_outer_corner");
  if (lips.size() != lip_names.size() || left_eye == nullptr || right_eye == nullptr) return;
  const float scale = (*left_eye - *right_eye).norm();  // the inter-ocular distance, in uv
  // The brows: from the inner end to the outer, thicker inside, a little above the landmarks
  // (which mark the brow's lower middle).
  std::vector<std::vector<Vec2>> brows;
  for (const char* side : {"left", "right"}) {
    std::vector<Vec2> brow;
    for (const char* point : {"_brow_inner", "_brow_3", "_brow_center", "_brow_1", "_brow_outer"}) {
      if (const Vec2* p = at((std::string(side) + point).c_str())) brow.push_back(*p);
    }
    if (brow.size() == 5) brows.push_back(brow);
  }
  const Vec3f vermilion(0.70f, 0.38f, 0.37f), brow_hair(0.20f, 0.14f, 0.11f);
  const float lip_edge = 0.012f * scale;  // the vermilion border's soft width
  for (int32_t v : skin->vertices) {
    const Vec2& p = uv[v];
    if (std::isnan(p.x())) continue;
    const float lip = 1.0f - SmootherStep(-lip_edge, lip_edge, PolygonDistance(p, lips));
    if (lip > 0.0f) Tint(rgba, v, vermilion, 0.85f * lip);
    for (const std::vector<Vec2>& brow : brows) {
      float best = 1e30f, along = 0.0f;
      for (size_t i = 0; i + 1 < brow.size(); ++i) {
        // Lift the curve a little toward the forehead (uv v grows up).
        const Vec2 lift(0.0f, 0.012f * scale);
        const float d = SegmentDistance(p, brow[i] + lift, brow[i + 1] + lift);
        if (d < best) best = d, along = (static_cast<float>(i) + 0.5f) / (brow.size() - 1);
      }
      const float half_width = (0.058f - 0.028f * along) * scale;
      const float hair = 1.0f - SmootherStep(0.3f * half_width, half_width, best);
      if (hair > 0.0f) Tint(rgba, v, brow_hair, 0.8f * hair);
    }
  }
}

}  // namespace facies::internal
