#include "facies/physics/tissue_forces.h"

#include <algorithm>
#include <cmath>

namespace facies {
namespace {

using V3 = Eigen::Vector3f;

V3 At(const float* p, int node) { return {p[3 * node], p[3 * node + 1], p[3 * node + 2]}; }
void Add(float* f, int node, const V3& g) {
  f[3 * node] += g.x();
  f[3 * node + 1] += g.y();
  f[3 * node + 2] += g.z();
}

// A prism's volume and its gradient: minus a sixth of the three tetrahedra's determinants
// (the skin's outward triangles make them negative, tissue_mesh.cc).
float PrismVolume(const float* x, const TissuePrism& prism, V3 grad[6]) {
  V3 p[6];
  for (int k = 0; k < 6; ++k) p[k] = At(x, prism.nodes[k]);
  for (int k = 0; k < 6; ++k) grad[k].setZero();
  float det = 0;
  for (int t = 0; t < 3; ++t) {  // tetrahedra (t, t+1, t+2, t+3)
    const V3 e1 = p[t + 1] - p[t], e2 = p[t + 2] - p[t], e3 = p[t + 3] - p[t];
    const V3 g1 = e2.cross(e3), g2 = e3.cross(e1), g3 = e1.cross(e2);
    det += e1.dot(g1);
    grad[t + 1] += g1;
    grad[t + 2] += g2;
    grad[t + 3] += g3;
    grad[t] -= g1 + g2 + g3;
  }
  for (int k = 0; k < 6; ++k) grad[k] *= -1.0f / 6.0f;
  return -det / 6.0f;
}

float SpringForce(const TissueSpring& s, float stretch) {
  return stretch <= s.knee ? s.k * stretch : s.k * s.knee + s.k_high * (stretch - s.knee);
}

void AddRange(const TissueMesh& mesh, const float* __restrict x, const float* __restrict v,
              const float* anchors, int part, int parts, float* __restrict f) {
  const auto chunk = [parts, part](size_t n) {
    return std::pair(n * part / parts, n * (part + 1) / parts);
  };
  // The hot loop, in scalars over restrict pointers: the compiler may then keep the positions
  // in registers across the force stores (with Eigen's small vectors it reloaded them).
  const auto [s0, s1] = chunk(mesh.springs.size());
  const TissueSpring* springs = mesh.springs.data();
  for (size_t i = s0; i < s1; ++i) {
    const TissueSpring& s = springs[i];
    const float* a = x + 3 * s.a;
    const float* b = x + 3 * s.b;
    const float dx = b[0] - a[0], dy = b[1] - a[1], dz = b[2] - a[2];
    const float length = std::sqrt(dx * dx + dy * dy + dz * dz);
    float fx = 0, fy = 0, fz = 0;
    if (length > 0) {
      const float scale = SpringForce(s, length - s.rest) / length;
      fx = scale * dx;
      fy = scale * dy;
      fz = scale * dz;
    }
    if (v != nullptr) {
      const float* va = v + 3 * s.a;
      const float* vb = v + 3 * s.b;
      fx += s.damping * (vb[0] - va[0]);
      fy += s.damping * (vb[1] - va[1]);
      fz += s.damping * (vb[2] - va[2]);
    }
    float* fa = f + 3 * s.a;
    float* fb = f + 3 * s.b;
    fa[0] += fx;
    fa[1] += fy;
    fa[2] += fz;
    fb[0] -= fx;
    fb[1] -= fy;
    fb[2] -= fz;
  }
  const auto [p0, p1] = chunk(mesh.prisms.size());
  V3 grad[6];
  for (size_t i = p0; i < p1; ++i) {
    const TissuePrism& prism = mesh.prisms[i];
    const float volume = PrismVolume(x, prism, grad);
    const float scale = -prism.bulk * (volume - prism.rest_volume) / prism.rest_volume;
    if (scale == 0.0f) continue;
    for (int k = 0; k < 6; ++k) Add(f, prism.nodes[k], scale * grad[k]);
  }
  const auto [c0, c1] = chunk(static_cast<size_t>(mesh.NumColumns()));
  for (size_t c = c0; c < c1; ++c) {
    const int bone = TissueMesh::Node(static_cast<int>(c), TissueMesh::kBone);
    if (mesh.kinematic[bone]) continue;
    Add(f, bone, -mesh.tether[c] * (At(x, bone) - At(anchors, bone)));
  }
}

}  // namespace

float TissuePrismVolume(const Positions& x, const TissuePrism& prism, Vec3f gradient[6]) {
  return PrismVolume(x.data(), prism, gradient);
}

void TissueForces(const TissueMesh& mesh, const Positions& x, const Positions* v,
                  const Positions& anchors, Positions* f, ThreadPool* pool,
                  TissueForceScratch* scratch) {
  f->setZero(mesh.NumNodes(), 3);
  const float* vp = v != nullptr ? v->data() : nullptr;
  if (pool == nullptr || pool->size() == 1 || scratch == nullptr) {
    AddRange(mesh, x.data(), vp, anchors.data(), 0, 1, f->data());
    return;
  }
  // Each thread sums into a buffer of its own (springs of one thread share nodes with the
  // next's); the buffers are added after.
  const int parts = pool->size();
  scratch->buffers.resize(parts);
  pool->ParallelFor(parts, [&](int begin, int end) {
    for (int part = begin; part < end; ++part) {
      Positions& buffer = part == 0 ? *f : scratch->buffers[part];
      buffer.setZero(mesh.NumNodes(), 3);
      AddRange(mesh, x.data(), vp, anchors.data(), part, parts, buffer.data());
    }
  });
  for (int part = 1; part < parts; ++part) *f += scratch->buffers[part];
}

double TissueEnergy(const TissueMesh& mesh, const Positions& x, const Positions& anchors) {
  double energy = 0;
  const float* p = x.data();
  for (const TissueSpring& s : mesh.springs) {
    const double stretch = (At(p, s.b) - At(p, s.a)).norm() - s.rest;
    if (stretch <= s.knee) {
      energy += 0.5 * s.k * stretch * stretch;
    } else {
      const double over = stretch - s.knee;
      energy += 0.5 * s.k * s.knee * s.knee + s.k * s.knee * over + 0.5 * s.k_high * over * over;
    }
  }
  V3 grad[6];
  for (const TissuePrism& prism : mesh.prisms) {
    const double change = PrismVolume(p, prism, grad) - prism.rest_volume;
    energy += 0.5 * prism.bulk * change * change / prism.rest_volume;
  }
  for (int c = 0; c < mesh.NumColumns(); ++c) {
    const int bone = TissueMesh::Node(c, TissueMesh::kBone);
    if (mesh.kinematic[bone]) continue;
    energy += 0.5 * mesh.tether[c] * (At(p, bone) - At(anchors.data(), bone)).squaredNorm();
  }
  return energy;
}

void RestStiffnessTimes(const TissueMesh& mesh, const Eigen::MatrixX3d& u, Eigen::MatrixX3d* ku) {
  ku->setZero(mesh.NumNodes(), 3);
  for (const TissueSpring& s : mesh.springs) {
    const Eigen::Vector3d d =
        (mesh.rest.row(s.b) - mesh.rest.row(s.a)).cast<double>().normalized().transpose();
    const Eigen::Vector3d g = s.k * d.dot((u.row(s.a) - u.row(s.b)).transpose()) * d;
    ku->row(s.a) += g.transpose();
    ku->row(s.b) -= g.transpose();
  }
  V3 grad[6];
  for (const TissuePrism& prism : mesh.prisms) {
    PrismVolume(mesh.rest.data(), prism, grad);
    double dot = 0;
    for (int k = 0; k < 6; ++k) dot += grad[k].cast<double>().dot(u.row(prism.nodes[k]));
    const double scale = prism.bulk * dot / prism.rest_volume;
    for (int k = 0; k < 6; ++k) ku->row(prism.nodes[k]) += scale * grad[k].cast<double>();
  }
  for (int c = 0; c < mesh.NumColumns(); ++c) {
    const int bone = TissueMesh::Node(c, TissueMesh::kBone);
    if (!mesh.kinematic[bone]) ku->row(bone) += mesh.tether[c] * u.row(bone);
  }
}

void TissueStiffnessTimes(const TissueMesh& mesh, const Positions& x, const Positions& u,
                          Positions* ku) {
  ku->setZero(mesh.NumNodes(), 3);
  const float* p = x.data();
  const float* q = u.data();
  float* out = ku->data();
  for (const TissueSpring& s : mesh.springs) {
    const V3 d = At(p, s.b) - At(p, s.a);
    const float length = d.norm();
    if (!(length > 0)) continue;
    const V3 n = d / length;
    const float stretch = length - s.rest;
    const float slope = stretch <= s.knee ? s.k : s.k_high;
    const float tension = std::max(0.0f, SpringForce(s, stretch) / length);
    const V3 du = At(q, s.b) - At(q, s.a);
    const float along = n.dot(du);
    const V3 j = slope * along * n + tension * (du - along * n);
    Add(out, s.a, -j);
    Add(out, s.b, j);
  }
  V3 grad[6];
  for (const TissuePrism& prism : mesh.prisms) {
    PrismVolume(p, prism, grad);
    float dot = 0;
    for (int k = 0; k < 6; ++k) dot += grad[k].dot(At(q, prism.nodes[k]));
    const float scale = prism.bulk * dot / prism.rest_volume;
    for (int k = 0; k < 6; ++k) Add(out, prism.nodes[k], scale * grad[k]);
  }
  for (int c = 0; c < mesh.NumColumns(); ++c) {
    const int bone = TissueMesh::Node(c, TissueMesh::kBone);
    if (mesh.kinematic[bone]) continue;
    Add(out, bone, mesh.tether[c] * At(q, bone));
  }
}

double TissueDampingEnergy(const TissueMesh& mesh, const Positions& v) {
  double energy = 0;
  const float* p = v.data();
  for (const TissueSpring& s : mesh.springs)
    energy += 0.5 * s.damping * (At(p, s.b) - At(p, s.a)).squaredNorm();
  return energy;
}

void KeepOutOfTheSkull(const TissueMesh& mesh, const Positions& anchors,
                       const Positions& bone_normals, Positions* x, Positions* v) {
  for (int c = 0; c < mesh.NumColumns(); ++c) {
    const int bone = TissueMesh::Node(c, TissueMesh::kBone);
    if (mesh.kinematic[bone]) continue;
    const V3 n = bone_normals.row(c);
    const float height = (V3(x->row(bone)) - V3(anchors.row(bone))).dot(n);
    if (height >= 0) continue;
    x->row(bone) -= height * n.transpose();
    if (v != nullptr) {
      const float inward = V3(v->row(bone)).dot(n);
      if (inward < 0) v->row(bone) -= inward * n.transpose();
    }
  }
}

TissueQuality MeasureTissue(const TissueMesh& mesh, const Positions& x, const Positions& anchors,
                            const Positions& bone_normals) {
  TissueQuality quality;
  const float* p = x.data();
  V3 grad[6];
  for (const TissuePrism& prism : mesh.prisms) {
    const double volume = PrismVolume(p, prism, grad);
    const double change = std::abs(volume / prism.rest_volume - 1.0);
    quality.max_volume_change = std::max(quality.max_volume_change, change);
    if (change > 0.03) ++quality.beyond_3_percent;
    // Inside out: no volume left, or a face turned over against the bone's normal.
    const V3 n = V3(bone_normals.row(prism.nodes[0] / TissueMesh::kSurfaces)) +
                 V3(bone_normals.row(prism.nodes[1] / TissueMesh::kSurfaces)) +
                 V3(bone_normals.row(prism.nodes[2] / TissueMesh::kSurfaces));
    bool inverted = !(volume > 0);
    for (int face = 0; face < 6; face += 3) {
      const V3 a = At(p, prism.nodes[face]), b = At(p, prism.nodes[face + 1]),
               c = At(p, prism.nodes[face + 2]);
      if (!((b - a).cross(c - a).dot(n) > 0)) inverted = true;
    }
    if (inverted) ++quality.inverted_elements;
  }
  for (int c = 0; c < mesh.NumColumns(); ++c) {
    const V3 bone = At(anchors.data(), TissueMesh::Node(c, TissueMesh::kBone));
    const V3 n = bone_normals.row(c);
    for (int s = 0; s < TissueMesh::kBone; ++s) {
      const int node = TissueMesh::Node(c, s);
      if (mesh.kinematic[node]) continue;
      const double height = (At(p, node) - bone).dot(n);
      if (height < 0) {
        ++quality.nodes_inside_bone;
        quality.deepest_inside = std::max(quality.deepest_inside, -height);
      }
    }
  }
  return quality;
}

}  // namespace facies
