#include "facies/rig/face_regions.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "facies/core/adjacency.h"
#include "facies/core/error.h"
#include "facies/core/kd_tree.h"
#include "facies/model/ict_head.h"

namespace facies {
namespace {

std::vector<uint8_t> PartMask(const Mesh& mesh, PartRole role, bool all_if_missing) {
  std::vector<uint8_t> mask(mesh.NumVertices(), 0);
  const Part* part = mesh.FindPart(role);
  if (part == nullptr) {
    if (all_if_missing) mask.assign(mesh.NumVertices(), 1);
    return mask;
  }
  for (int32_t v : part->vertices) mask[v] = 1;
  return mask;
}

int LandmarkVertex(const Mesh& mesh, IctLandmark landmark) {
  const Landmark* found = mesh.FindLandmark(IctLandmarkName(landmark));
  if (found == nullptr) {
    throw Error("the mesh has no landmark '" + std::string(IctLandmarkName(landmark)) +
                "' (the rig needs the 68 named landmarks)");
  }
  return found->vertex;
}

// Multi-source Dijkstra over the polygon edges between vertices where `inside` is set.
std::vector<float> GeodesicDistance(const Mesh& mesh, const Adjacency& neighbors,
                                    const std::vector<uint8_t>& inside,
                                    const std::vector<int>& seeds) {
  std::vector<float> distance(mesh.NumVertices(), std::numeric_limits<float>::infinity());
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (int seed : seeds) {
    distance[seed] = 0.0f;
    queue.emplace(0.0f, seed);
  }
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[v]) continue;
    for (int32_t w : neighbors[v]) {
      if (!inside[w]) continue;
      const float nd = d + (mesh.positions.row(v) - mesh.positions.row(w)).norm();
      if (nd < distance[w]) {
        distance[w] = nd;
        queue.emplace(nd, w);
      }
    }
  }
  return distance;
}

// Piecewise-linear y of the jawline (landmarks 0-16) at x, for the fade toward the neck.
float JawlineY(const Mesh& mesh, float x) {
  float best_y = 0.0f, best_dx = std::numeric_limits<float>::infinity();
  for (int i = kJawRight0; i < kJawLeft0; ++i) {
    const Vec3f a = mesh.positions.row(LandmarkVertex(mesh, static_cast<IctLandmark>(i)));
    const Vec3f b = mesh.positions.row(LandmarkVertex(mesh, static_cast<IctLandmark>(i + 1)));
    const float lo = std::min(a.x(), b.x()), hi = std::max(a.x(), b.x());
    if (x >= lo && x <= hi && hi > lo)
      return a.y() + (x - a.x()) / (b.x() - a.x()) * (b.y() - a.y());
    const float dx = std::min(std::abs(x - a.x()), std::abs(x - b.x()));
    if (dx < best_dx) {
      best_dx = dx;
      best_y = std::abs(x - a.x()) < std::abs(x - b.x()) ? a.y() : b.y();
    }
  }
  return best_y;
}

}  // namespace

float SmoothStep(float edge0, float edge1, float x) {
  const float t = std::clamp((x - edge0) / (edge1 - edge0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

FaceRegions ComputeFaceRegions(const Mesh& mesh, float face_scale, const Vec3f& jaw_pivot) {
  const int n = mesh.NumVertices();
  FaceRegions regions;
  regions.lip_side.assign(n, -1.0f);
  regions.upper_lip.assign(n, 0.0f);
  regions.lower_lip.assign(n, 0.0f);
  regions.jaw.assign(n, 0.0f);
  regions.fixed.assign(n, 0);
  regions.tongue.assign(n, 0.0f);

  const std::vector<uint8_t> skin = PartMask(mesh, PartRole::kFace, true);
  std::vector<int> upper_seeds, lower_seeds;
  for (IctLandmark l :
       {kUpperLipRightOuter, kUpperLipRightPeak, kUpperLipOuterCenter, kUpperLipLeftPeak,
        kUpperLipLeftOuter, kUpperLipInnerRight, kUpperLipInnerCenter, kUpperLipInnerLeft}) {
    upper_seeds.push_back(LandmarkVertex(mesh, l));
  }
  for (IctLandmark l :
       {kLowerLipLeftOuter, kLowerLipLeft, kLowerLipOuterCenter, kLowerLipRight,
        kLowerLipRightOuter, kLowerLipInnerLeft, kLowerLipInnerCenter, kLowerLipInnerRight}) {
    lower_seeds.push_back(LandmarkVertex(mesh, l));
  }
  // Distances run over the whole outer skin (the face and the head and neck), so that every
  // face vertex is reached; the head and neck itself never moves.
  const std::vector<uint8_t> back = PartMask(mesh, PartRole::kHeadAndNeck, false);
  const std::vector<uint8_t> socket = PartMask(mesh, PartRole::kMouthSocket, false);
  std::vector<uint8_t> outer = skin;
  for (int v = 0; v < n; ++v) outer[v] = outer[v] || socket[v];
  std::vector<int> back_seeds;
  for (int v = 0; v < n; ++v) {
    if (back[v]) {
      outer[v] = 1;
      back_seeds.push_back(v);
    }
  }
  const Adjacency neighbors = VertexNeighbors(mesh);
  const std::vector<float> d_upper = GeodesicDistance(mesh, neighbors, outer, upper_seeds);
  const std::vector<float> d_lower = GeodesicDistance(mesh, neighbors, outer, lower_seeds);
  const std::vector<float> d_back =
      back_seeds.empty() ? std::vector<float>(n, std::numeric_limits<float>::infinity())
                         : GeodesicDistance(mesh, neighbors, outer, back_seeds);
  // The jaw's skin weight blends two fields: near the mouth, the lip side (the upper lip 0,
  // the lower lip 1, split exactly by the mouth opening); elsewhere, the angle below the
  // mouth corners around the temporomandibular axis. Below the jawline it fades into the neck.
  const Vec3f corner_left = mesh.positions.row(LandmarkVertex(mesh, kLeftMouthCorner));
  const Vec3f corner_right = mesh.positions.row(LandmarkVertex(mesh, kRightMouthCorner));
  const Vec3f mouth = 0.5f * (corner_left + corner_right);
  const Vec3f pivot = jaw_pivot;
  auto angle_below = [&](const Vec3f& p) {  // radians, around the x axis through the pivot
    return std::atan2(p.y() - pivot.y(), p.z() - pivot.z());
  };
  const float corner_angle = angle_below(mouth);
  constexpr float kDegree = static_cast<float>(M_PI / 180.0);
  for (int v = 0; v < n; ++v) {
    if (socket[v]) {
      // The inside of the mouth follows the lip it hangs from.
      const bool reached = std::isfinite(d_upper[v]) && std::isfinite(d_lower[v]);
      regions.jaw[v] =
          reached ? SmoothStep(0.4f, 0.6f, d_upper[v] / (d_upper[v] + d_lower[v] + 1e-12f)) : 0.0f;
      continue;
    }
    if (!skin[v] || back[v]) continue;
    const bool reached = std::isfinite(d_upper[v]) && std::isfinite(d_lower[v]);
    const float side =
        reached && d_upper[v] + d_lower[v] > 0 ? d_upper[v] / (d_upper[v] + d_lower[v]) : 0.5f;
    regions.lip_side[v] = side;
    regions.upper_lip[v] = SmoothStep(0.5f, 0.3f, side);
    regions.lower_lip[v] = SmoothStep(0.5f, 0.7f, side);
    const Vec3f p = mesh.positions.row(v);
    const float near_mouth = SmoothStep(0.55f * face_scale, 0.3f * face_scale, (p - mouth).norm());
    const float by_angle =
        SmoothStep(corner_angle + 3 * kDegree, corner_angle - 22 * kDegree, angle_below(p));
    const float by_side = SmoothStep(0.5f, 0.6f, side);
    const float below_jaw = JawlineY(mesh, p.x()) - p.y();
    const float neck_fade = 1.0f - SmoothStep(0.0f, 0.45f * face_scale, below_jaw);
    // Zero behind the joints and at the border with the (still) back of the head.
    const float in_front =
        SmoothStep(pivot.z() + 0.1f * face_scale, pivot.z() + 0.5f * face_scale, p.z());
    const float off_border = SmoothStep(0.0f, 0.3f * face_scale, d_back[v]);
    regions.jaw[v] =
        ((1.0f - near_mouth) * by_angle + near_mouth * by_side) * neck_fade * in_front * off_border;
  }

  // Inside the mouth: follow the nearer row of teeth.
  const std::vector<uint8_t> upper_teeth = PartMask(mesh, PartRole::kUpperTeeth, false);
  const std::vector<uint8_t> lower_teeth = PartMask(mesh, PartRole::kLowerTeeth, false);
  auto positions_of = [&](const std::vector<uint8_t>& mask) {
    Positions p(std::count(mask.begin(), mask.end(), 1), 3);
    int row = 0;
    for (int v = 0; v < n; ++v) {
      if (mask[v]) p.row(row++) = mesh.positions.row(v);
    }
    return p;
  };
  if (std::count(upper_teeth.begin(), upper_teeth.end(), 1) > 0 &&
      std::count(lower_teeth.begin(), lower_teeth.end(), 1) > 0) {
    const KdTree upper_tree(positions_of(upper_teeth)), lower_tree(positions_of(lower_teeth));
    {
      const std::vector<uint8_t> mask = PartMask(mesh, PartRole::kGumsAndTongue, false);
      float z_min = std::numeric_limits<float>::infinity(), z_max = -z_min;
      for (int v = 0; v < n; ++v) {
        if (mask[v])
          z_min = std::min(z_min, mesh.positions(v, 2)),
          z_max = std::max(z_max, mesh.positions(v, 2));
      }
      for (int v = 0; v < n; ++v) {
        if (!mask[v]) continue;
        const Vec3f p = mesh.positions.row(v);
        const float du = std::sqrt(upper_tree.Nearest(p).squared_distance);
        const float dl = std::sqrt(lower_tree.Nearest(p).squared_distance);
        regions.jaw[v] = SmoothStep(0.4f, 0.6f, du / (du + dl + 1e-12f));
        // The gums hug the teeth; the tongue lies away from them, its tip at the front.
        regions.tongue[v] = regions.jaw[v] *
                            SmoothStep(0.02f * face_scale, 0.06f * face_scale, std::min(du, dl)) *
                            SmoothStep(z_min, z_max, p.z());
      }
    }
    for (int v = 0; v < n; ++v) {
      if (lower_teeth[v]) regions.jaw[v] = 1.0f;
      if (upper_teeth[v]) regions.fixed[v] = 1;
    }
  }
  const std::vector<uint8_t> rigid = PartMask(mesh, PartRole::kSkull, false);
  for (int v = 0; v < n; ++v) {
    if (rigid[v] && !skin[v])
      regions.fixed[v] = 1;  // the skull, not the kit's few rigid skin points
    if (regions.fixed[v]) regions.jaw[v] = 0.0f;
  }
  return regions;
}

}  // namespace facies
