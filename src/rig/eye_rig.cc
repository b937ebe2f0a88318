#include "eye_rig.h"

#include <Eigen/Dense>
#include <cmath>

#include "facies/core/error.h"
#include "facies/core/kd_tree.h"
#include "facies/model/ict_head.h"
#include "facies/rig/face_regions.h"

namespace facies::internal {
namespace {

constexpr float kDegree = static_cast<float>(M_PI / 180.0);

Vec3f LandmarkPosition(const Mesh& mesh, IctLandmark landmark) {
  const Landmark* found = mesh.FindLandmark(IctLandmarkName(landmark));
  if (found == nullptr) {
    throw Error("the mesh has no landmark '" + std::string(IctLandmarkName(landmark)) + "'");
  }
  return mesh.positions.row(found->vertex);
}

// Least-squares sphere through points: |p|^2 = 2 c.p + (r^2 - |c|^2), linear in c and r.
std::pair<Vec3f, float> FitSphere(const Mesh& mesh, const std::vector<int32_t>& vertices) {
  Eigen::MatrixXd a(vertices.size(), 4);
  Eigen::VectorXd b(vertices.size());
  for (size_t i = 0; i < vertices.size(); ++i) {
    const Eigen::Vector3d p = mesh.positions.row(vertices[i]).cast<double>();
    a.row(i) << 2 * p.x(), 2 * p.y(), 2 * p.z(), 1.0;
    b[i] = p.squaredNorm();
  }
  const Eigen::Vector4d x = a.colPivHouseholderQr().solve(b);
  const Vec3f centre = x.head<3>().cast<float>();
  return {centre, static_cast<float>(std::sqrt(x[3] + x.head<3>().squaredNorm()))};
}

// Piecewise-linear interpolation of (key, value) pairs sorted by key, clamped at the ends.
float Interpolate(const std::vector<std::pair<float, float>>& table, float key) {
  if (key <= table.front().first) return table.front().second;
  for (size_t i = 1; i < table.size(); ++i) {
    if (key <= table[i].first) {
      const auto [k0, v0] = table[i - 1];
      const auto [k1, v1] = table[i];
      return v0 + (key - k0) / (k1 - k0) * (v1 - v0);
    }
  }
  return table.back().second;
}

void Rotate(const Vec3f& centre, const Eigen::AngleAxisf& rotation, Positions* positions, int v) {
  const Vec3f p = positions->row(v);
  positions->row(v) = (centre + rotation * (p - centre)).transpose();
}

}  // namespace

EyeRig BuildEyeRig(const Mesh& mesh, bool left, float face_scale) {
  const Side side = left ? Side::kLeft : Side::kRight;
  const Part* eyeball = mesh.FindPart(PartRole::kEyeball, side);
  if (eyeball == nullptr) {
    throw Error("the mesh has no part with role 'eyeball' and side '" +
                std::string(ToString(side)) + "' (needed for the eyes)");
  }
  const Part* sclera = mesh.FindPart(PartRole::kSclera, side);
  EyeRig eye;
  std::tie(eye.centre, eye.radius) = FitSphere(mesh, sclera ? sclera->vertices : eyeball->vertices);
  eye.eyeball = eyeball->vertices;

  const IctLandmark inner = left ? kLeftEyeInnerCorner : kRightEyeInnerCorner;
  const IctLandmark outer = left ? kLeftEyeOuterCorner : kRightEyeOuterCorner;
  const IctLandmark upper_inner = left ? kLeftEyeUpperInner : kRightEyeUpperInner;
  const IctLandmark upper_outer = left ? kLeftEyeUpperOuter : kRightEyeUpperOuter;
  const IctLandmark lower_inner = left ? kLeftEyeLowerInner : kRightEyeLowerInner;
  const IctLandmark lower_outer = left ? kLeftEyeLowerOuter : kRightEyeLowerOuter;
  // Positions across the eye, h in [-1 (inner corner), 1 (outer corner)], and elevation
  // angles around the centre (0 straight ahead, positive up).
  const Vec3f c = eye.centre;
  const float x_inner = LandmarkPosition(mesh, inner).x(),
              x_outer = LandmarkPosition(mesh, outer).x();
  eye.medial = Vec3f(x_inner > x_outer ? 1.0f : -1.0f, 0.0f, 0.0f);
  auto across = [&](const Vec3f& p) {
    return 2.0f * (p.x() - x_inner) / (x_outer - x_inner) - 1.0f;
  };
  auto elevation = [&](const Vec3f& p) { return std::atan2(p.y() - c.y(), p.z() - c.z()); };
  auto margin = [&](IctLandmark a, IctLandmark b) {
    std::vector<std::pair<float, float>> table;
    for (IctLandmark l : {inner, a, b, outer}) {
      const Vec3f p = LandmarkPosition(mesh, l);
      table.emplace_back(across(p), elevation(p));
    }
    std::sort(table.begin(), table.end());
    return table;
  };
  const auto upper_margin = margin(upper_inner, upper_outer);
  const auto lower_margin = margin(lower_inner, lower_outer);

  // Lid skin: the face part around the eye opening.
  std::vector<float> up_blink(mesh.NumVertices(), 0.0f), low_blink(mesh.NumVertices(), 0.0f);
  std::vector<float> up_weight(mesh.NumVertices(), 0.0f), low_weight(mesh.NumVertices(), 0.0f);
  const Part* face = mesh.FindPart(PartRole::kFace);
  std::vector<int32_t> skin;
  if (face) {
    skin = face->vertices;
  } else {
    for (int v = 0; v < mesh.NumVertices(); ++v) skin.push_back(v);
  }
  std::vector<int32_t> lid_skin;
  for (int32_t v : skin) {
    const Vec3f p = mesh.positions.row(v);
    const float h = across(p);
    const float distance = (p - c).norm();
    if (std::abs(h) > 1.6f || distance > eye.radius + 0.12f * face_scale || p.z() < c.z()) continue;
    const float lateral = SmoothStep(1.5f, 0.95f, std::abs(h));
    const float near =
        SmoothStep(eye.radius + 0.12f * face_scale, eye.radius + 0.03f * face_scale, distance);
    const float phi = elevation(p);
    const float phi_up = Interpolate(upper_margin, h), phi_low = Interpolate(lower_margin, h);
    const float gap = std::max(0.0f, phi_up - phi_low);
    if (phi >= 0.5f * (phi_up + phi_low)) {
      const float w = SmoothStep(phi_up + 45 * kDegree, phi_up + 1 * kDegree, phi) * lateral * near;
      up_weight[v] = w;
      up_blink[v] = w * gap;
    } else {
      const float w =
          SmoothStep(phi_low - 30 * kDegree, phi_low - 1 * kDegree, phi) * lateral * near;
      low_weight[v] = w;
      low_blink[v] = w * gap;
    }
    lid_skin.push_back(v);  // weight 0 included, so the kernel below is continuous
  }
  // Lashes, eye blend, eye occlusion and lacrimal fluid move with the nearest lid skin.
  if (!lid_skin.empty()) {
    Positions lid_points(lid_skin.size(), 3);
    for (size_t i = 0; i < lid_skin.size(); ++i)
      lid_points.row(i) = mesh.positions.row(lid_skin[i]);
    const KdTree tree(lid_points);
    for (const PartRole role :
         {PartRole::kLashes, PartRole::kEyeBlend, PartRole::kEyeOcclusion, PartRole::kTearFilm}) {
      const Part* part = mesh.FindPart(role, side);
      if (part == nullptr) continue;
      for (int32_t v : part->vertices) {
        // A smooth average of the lid skin nearby (a kernel of radius r), so that the lashes
        // bend as smoothly as the skin and the two sides stay mirror images.
        const float r = 0.05f * face_scale;
        float total = 0.0f, ub = 0.0f, lb = 0.0f, uw = 0.0f, lw = 0.0f;
        for (const Neighbor& n : tree.WithinRadius(mesh.positions.row(v), r)) {
          const float k = std::pow(1.0f - std::sqrt(n.squared_distance) / r, 2.0f);
          const int s_v = lid_skin[n.index];
          total += k;
          ub += k * up_blink[s_v], lb += k * low_blink[s_v], uw += k * up_weight[s_v],
              lw += k * low_weight[s_v];
        }
        if (total == 0.0f) {
          const int nearest = lid_skin[tree.Nearest(mesh.positions.row(v)).index];
          up_blink[v] = up_blink[nearest], low_blink[v] = low_blink[nearest];
          up_weight[v] = up_weight[nearest], low_weight[v] = low_weight[nearest];
          continue;
        }
        up_blink[v] = ub / total, low_blink[v] = lb / total, up_weight[v] = uw / total,
        low_weight[v] = lw / total;
      }
    }
  }
  for (int v = 0; v < mesh.NumVertices(); ++v) {
    if (up_weight[v] > 0) {
      eye.upper.push_back(v);
      eye.upper_blink.push_back(up_blink[v]);
      eye.upper_weight.push_back(up_weight[v]);
    }
    if (low_weight[v] > 0) {
      eye.lower.push_back(v);
      eye.lower_blink.push_back(low_blink[v]);
      eye.lower_weight.push_back(low_weight[v]);
    }
  }
  return eye;
}

void ApplyEye(const EyeRig& eye, const EyeControls& k, int begin, int end, Positions* positions) {
  auto range = [begin, end](const std::vector<int32_t>& v) {
    const auto first = std::lower_bound(v.begin(), v.end(), begin);
    return std::make_pair(static_cast<size_t>(first - v.begin()),
                          static_cast<size_t>(std::lower_bound(first, v.end(), end) - v.begin()));
  };
  // Rotating about +x by a positive angle turns the front (+z) down (-y).
  const Vec3f axis = Vec3f::UnitX();
  const EyeLimits& limits = eye.limits;
  // The turns that follow the gaze, and the lids' slide toward the inner corner (per weight).
  const float pitch = k.pitch * limits.max_pitch;
  const float upper_follow =
      pitch * (k.pitch > 0 ? limits.upper_follow_up : limits.upper_follow_down);
  const float lower_follow = pitch * limits.lower_follow;
  const float yaw_follow = k.yaw * limits.max_yaw * limits.yaw_follow;
  const Vec3f slide =
      (k.blink * limits.blink_medial + k.squint * limits.squint_medial) * eye.medial;
  const bool slides = slide.squaredNorm() > 0.0f;
  const auto [u0, u1] = range(eye.upper);
  for (size_t i = u0; i < u1; ++i) {
    const float down =
        (limits.blink_upper_share * k.blink + limits.squint_upper * k.squint) * eye.upper_blink[i] -
        (k.wide * limits.wide + upper_follow) * eye.upper_weight[i];
    if (down != 0.0f) Rotate(eye.centre, Eigen::AngleAxisf(down, axis), positions, eye.upper[i]);
    const float side = yaw_follow * eye.upper_weight[i];
    if (side != 0.0f) {
      Rotate(eye.centre, Eigen::AngleAxisf(side, Vec3f::UnitY()), positions, eye.upper[i]);
    }
    if (slides) positions->row(eye.upper[i]) += eye.upper_weight[i] * slide.transpose();
  }
  const auto [l0, l1] = range(eye.lower);
  for (size_t i = l0; i < l1; ++i) {
    const float up =
        ((1.0f - limits.blink_upper_share) * k.blink + limits.squint_lower * k.squint) *
            eye.lower_blink[i] +
        lower_follow * eye.lower_weight[i];
    if (up != 0.0f) Rotate(eye.centre, Eigen::AngleAxisf(-up, axis), positions, eye.lower[i]);
    const float side = yaw_follow * eye.lower_weight[i];
    if (side != 0.0f) {
      Rotate(eye.centre, Eigen::AngleAxisf(side, Vec3f::UnitY()), positions, eye.lower[i]);
    }
    if (slides) positions->row(eye.lower[i]) += eye.lower_weight[i] * slide.transpose();
  }
  if (k.yaw != 0.0f || k.pitch != 0.0f) {
    // Yaw about +y turns +z toward +x (the subject's left); pitch up turns +z toward +y.
    const Eigen::Matrix3f rotation =
        (Eigen::AngleAxisf(k.yaw * limits.max_yaw, Vec3f::UnitY()) *
         Eigen::AngleAxisf(-k.pitch * limits.max_pitch, Vec3f::UnitX()))
            .toRotationMatrix();
    const auto [e0, e1] = range(eye.eyeball);
    for (size_t i = e0; i < e1; ++i) {
      const Vec3f p = positions->row(eye.eyeball[i]);
      positions->row(eye.eyeball[i]) = (eye.centre + rotation * (p - eye.centre)).transpose();
    }
  }
}

}  // namespace facies::internal
