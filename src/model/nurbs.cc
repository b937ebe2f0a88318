#include "facies/model/nurbs.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "bspline_basis.h"
#include "facies/core/error.h"
#include "welded_mesh.h"

namespace facies {
namespace internal {

int FindSpan(int count, int degree, double t, const std::vector<double>& knots) {
  if (t >= knots[count]) return count - 1;
  if (t <= knots[degree]) return degree;
  int low = degree, high = count;
  int mid = (low + high) / 2;
  while (t < knots[mid] || t >= knots[mid + 1]) {
    if (t < knots[mid]) {
      high = mid;
    } else {
      low = mid;
    }
    mid = (low + high) / 2;
  }
  return mid;
}

std::vector<std::vector<double>> BasisDerivatives(int span, double t, int degree, int n,
                                                  const std::vector<double>& knots) {
  std::vector<std::vector<double>> ndu(degree + 1, std::vector<double>(degree + 1, 0.0));
  std::vector<double> left(degree + 1), right(degree + 1);
  ndu[0][0] = 1.0;
  for (int j = 1; j <= degree; ++j) {
    left[j] = t - knots[span + 1 - j];
    right[j] = knots[span + j] - t;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  std::vector<std::vector<double>> ders(n + 1, std::vector<double>(degree + 1, 0.0));
  for (int j = 0; j <= degree; ++j) ders[0][j] = ndu[j][degree];
  std::vector<std::vector<double>> a(2, std::vector<double>(degree + 1, 0.0));
  for (int r = 0; r <= degree; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= n; ++k) {
      double d = 0.0;
      const int rk = r - k, pk = degree - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : degree - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      ders[k][r] = d;
      std::swap(s1, s2);
    }
  }
  int factor = degree;
  for (int k = 1; k <= n; ++k) {
    for (int j = 0; j <= degree; ++j) ders[k][j] *= factor;
    factor *= degree - k;
  }
  return ders;
}

}  // namespace internal

namespace {

using internal::BasisDerivatives;
using internal::FindSpan;

// One knot inserted into a curve of homogeneous points (Boehm; A5.1 with r = 1).
void InsertIntoCurve(int degree, std::vector<double>* knots, std::vector<Eigen::Vector4d>* pw,
                     double t, int span) {
  std::vector<Eigen::Vector4d> out(pw->size() + 1);
  for (int i = 0; i <= span - degree; ++i) out[i] = (*pw)[i];
  for (int i = span; i < static_cast<int>(pw->size()); ++i) out[i + 1] = (*pw)[i];
  for (int i = span - degree + 1; i <= span; ++i) {
    const double alpha = (t - (*knots)[i]) / ((*knots)[i + degree] - (*knots)[i]);
    out[i] = alpha * (*pw)[i] + (1.0 - alpha) * (*pw)[i - 1];
  }
  knots->insert(knots->begin() + span + 1, t);
  *pw = std::move(out);
}

int Multiplicity(const std::vector<double>& knots, double t) {
  return static_cast<int>(std::count(knots.begin(), knots.end(), t));
}

}  // namespace

void NurbsSurface::Validate() const {
  if (degree_u < 1 || degree_v < 1) throw Error("degree: must be at least 1 in u and v");
  if (count_u <= degree_u || count_v <= degree_v)
    throw Error("control points: need more than the degree in each direction");
  if (static_cast<int>(knots_u.size()) != count_u + degree_u + 1)
    throw Error("knots_u: expected " + std::to_string(count_u + degree_u + 1) + " knots");
  if (static_cast<int>(knots_v.size()) != count_v + degree_v + 1)
    throw Error("knots_v: expected " + std::to_string(count_v + degree_v + 1) + " knots");
  for (const auto* knots : {&knots_u, &knots_v}) {
    for (size_t i = 1; i < knots->size(); ++i) {
      if (!((*knots)[i] >= (*knots)[i - 1]))
        throw Error(std::string(knots == &knots_u ? "knots_u" : "knots_v") +
                    ": not non-decreasing");
    }
  }
  if (static_cast<int>(points.size()) != count_u * count_v)
    throw Error("points: expected " + std::to_string(count_u * count_v) + " control points");
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite())
      throw Error("points[" + std::to_string(i) + "]: not a finite point");
  }
  if (!weights.empty()) {
    if (weights.size() != points.size()) throw Error("weights: one per control point");
    for (double w : weights) {
      if (!(w > 0)) throw Error("weights: must be positive");
    }
  }
  if (!(MaxU() > MinU()) || !(MaxV() > MinV())) throw Error("knots: the domain is empty");
}

NurbsSurface::Derivatives NurbsSurface::Derive(double u, double v) const {
  const int su = FindSpan(count_u, degree_u, u, knots_u);
  const int sv = FindSpan(count_v, degree_v, v, knots_v);
  const int n = 2;
  const auto nu = BasisDerivatives(su, u, degree_u, std::min(n, degree_u), knots_u);
  const auto nv = BasisDerivatives(sv, v, degree_v, std::min(n, degree_v), knots_v);
  // Homogeneous derivatives A^(k,l) (w x, w y, w z, w).
  Eigen::Vector4d a[3][3];
  for (auto& row : a) {
    for (auto& x : row) x.setZero();
  }
  for (int k = 0; k <= std::min(n, degree_u); ++k) {
    for (int l = 0; l + k <= n && l <= std::min(n, degree_v); ++l) {
      for (int i = 0; i <= degree_u; ++i) {
        for (int j = 0; j <= degree_v; ++j) {
          const int index = (su - degree_u + i) * count_v + (sv - degree_v + j);
          const double w = weights.empty() ? 1.0 : weights[index];
          Eigen::Vector4d pw;
          pw << w * points[index], w;
          a[k][l] += nu[k][i] * nv[l][j] * pw;
        }
      }
    }
  }
  // The rational surface's derivatives from the homogeneous ones (The NURBS Book, eq. 4.20).
  auto xyz = [](const Eigen::Vector4d& h) { return Eigen::Vector3d(h.head<3>()); };
  const double w = a[0][0](3), wu = a[1][0](3), wv = a[0][1](3), wuu = a[2][0](3), wuv = a[1][1](3),
               wvv = a[0][2](3);
  Derivatives d;
  d.s = xyz(a[0][0]) / w;
  d.su = (xyz(a[1][0]) - wu * d.s) / w;
  d.sv = (xyz(a[0][1]) - wv * d.s) / w;
  d.suu = (xyz(a[2][0]) - 2 * wu * d.su - wuu * d.s) / w;
  d.suv = (xyz(a[1][1]) - wu * d.sv - wv * d.su - wuv * d.s) / w;
  d.svv = (xyz(a[0][2]) - 2 * wv * d.sv - wvv * d.s) / w;
  return d;
}

Eigen::Vector3d NurbsSurface::Evaluate(double u, double v) const {
  // The basis functions alone (no derivatives), then the weighted mean of the points.
  const int su = FindSpan(count_u, degree_u, u, knots_u);
  const int sv = FindSpan(count_v, degree_v, v, knots_v);
  const auto nu = BasisDerivatives(su, u, degree_u, 0, knots_u);
  const auto nv = BasisDerivatives(sv, v, degree_v, 0, knots_v);
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  for (int i = 0; i <= degree_u; ++i) {
    for (int j = 0; j <= degree_v; ++j) {
      const int index = (su - degree_u + i) * count_v + (sv - degree_v + j);
      const double w = (weights.empty() ? 1.0 : weights[index]) * nu[0][i] * nv[0][j];
      sum.head<3>() += w * points[index];
      sum(3) += w;
    }
  }
  return sum.head<3>() / sum(3);
}

std::vector<Eigen::Vector3d> NurbsSurface::EvaluateGrid(const std::vector<double>& us,
                                                        const std::vector<double>& vs) const {
  const int p = degree_u, q = degree_v;
  // The homogeneous control points (w x, w y, w z, w).
  std::vector<Eigen::Vector4d> pw(points.size());
  for (size_t n = 0; n < points.size(); ++n) {
    const double w = weights.empty() ? 1.0 : weights[n];
    pw[n] << w * points[n], w;
  }
  std::vector<int> first_v(vs.size());
  std::vector<double> basis_v(vs.size() * (q + 1));
  for (size_t b = 0; b < vs.size(); ++b) {
    const int span = FindSpan(count_v, q, vs[b], knots_v);
    first_v[b] = span - q;
    const auto n = BasisDerivatives(span, vs[b], q, 0, knots_v);
    std::copy(n[0].begin(), n[0].end(), basis_v.begin() + b * (q + 1));
  }
  std::vector<Eigen::Vector3d> out(us.size() * vs.size());
  std::vector<Eigen::Vector4d> row(count_v);  // the net contracted along u at us[a]
  for (size_t a = 0; a < us.size(); ++a) {
    const int span = FindSpan(count_u, p, us[a], knots_u);
    const auto nu = BasisDerivatives(span, us[a], p, 0, knots_u);
    for (int j = 0; j < count_v; ++j) {
      Eigen::Vector4d sum = Eigen::Vector4d::Zero();
      for (int i = 0; i <= p; ++i) sum += nu[0][i] * pw[(span - p + i) * count_v + j];
      row[j] = sum;
    }
    for (size_t b = 0; b < vs.size(); ++b) {
      const double* n = &basis_v[b * (q + 1)];
      const Eigen::Vector4d* r = &row[first_v[b]];
      Eigen::Vector4d sum = n[0] * r[0];
      for (int l = 1; l <= q; ++l) sum += n[l] * r[l];
      out[a * vs.size() + b] = sum.head<3>() / sum(3);
    }
  }
  return out;
}

Eigen::Vector3d NurbsSurface::Normal(double u, double v) const {
  const Derivatives d = Derive(u, v);
  const Eigen::Vector3d n = d.su.cross(d.sv);
  const double length = n.norm();
  return length > 1e-12 * (d.su.norm() * d.sv.norm() + 1e-300) ? Eigen::Vector3d(n / length)
                                                               : Eigen::Vector3d::Zero();
}

void NurbsSurface::InsertKnotU(double u, int times) {
  for (int t = 0; t < times; ++t) {
    if (!(u > MinU() && u < MaxU())) throw Error("InsertKnotU: the knot must be inside the domain");
    if (Multiplicity(knots_u, u) >= degree_u)
      throw Error("InsertKnotU: the knot would exceed the degree's multiplicity");
    const int span = FindSpan(count_u, degree_u, u, knots_u);
    std::vector<double> knots;
    std::vector<std::vector<Eigen::Vector4d>> columns(count_v);
    for (int j = 0; j < count_v; ++j) {
      knots = knots_u;
      std::vector<Eigen::Vector4d>& pw = columns[j];
      for (int i = 0; i < count_u; ++i) {
        const int index = i * count_v + j;
        const double w = weights.empty() ? 1.0 : weights[index];
        Eigen::Vector4d h;
        h << w * points[index], w;
        pw.push_back(h);
      }
      InsertIntoCurve(degree_u, &knots, &pw, u, span);
    }
    knots_u = knots;
    ++count_u;
    points.assign(static_cast<size_t>(count_u) * count_v, Eigen::Vector3d::Zero());
    weights.assign(points.size(), 1.0);
    for (int i = 0; i < count_u; ++i) {
      for (int j = 0; j < count_v; ++j) {
        const Eigen::Vector4d& h = columns[j][i];
        points[i * count_v + j] = h.head<3>() / h(3);
        weights[i * count_v + j] = h(3);
      }
    }
  }
}

void NurbsSurface::InsertKnotV(double v, int times) {
  // Transpose, insert in u, transpose back.
  NurbsSurface t;
  t.degree_u = degree_v, t.degree_v = degree_u;
  t.knots_u = knots_v, t.knots_v = knots_u;
  t.count_u = count_v, t.count_v = count_u;
  for (int j = 0; j < count_v; ++j) {
    for (int i = 0; i < count_u; ++i) {
      t.points.push_back(points[i * count_v + j]);
      t.weights.push_back(weights.empty() ? 1.0 : weights[i * count_v + j]);
    }
  }
  try {
    t.InsertKnotU(v, times);
  } catch (const Error& e) {
    std::string message = e.what();
    message.replace(0, std::string("InsertKnotU").size(), "InsertKnotV");
    throw Error(message);
  }
  knots_v = t.knots_u;
  count_v = t.count_u;
  points.assign(static_cast<size_t>(count_u) * count_v, Eigen::Vector3d::Zero());
  weights.assign(points.size(), 1.0);
  for (int i = 0; i < count_u; ++i) {
    for (int j = 0; j < count_v; ++j) {
      points[i * count_v + j] = t.points[j * count_u + i];
      weights[i * count_v + j] = t.weights[j * count_u + i];
    }
  }
}

namespace {

// The unit circle as a degree-2 rational curve: 9 points, the quadrants' corners weighted
// 1/sqrt(2).
void UnitCircle(std::vector<Eigen::Vector2d>* points, std::vector<double>* weights,
                std::vector<double>* knots) {
  const double c = std::sqrt(0.5);
  *points = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}, {1, 0}};
  *weights = {1, c, 1, c, 1, c, 1, c, 1};
  *knots = {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1};
}

}  // namespace

NurbsSurface NurbsSurface::Sphere(double radius) {
  std::vector<Eigen::Vector2d> circle;
  std::vector<double> circle_weights;
  NurbsSurface s;
  UnitCircle(&circle, &circle_weights, &s.knots_u);
  // The meridian: a semicircle from the south pole to the north pole in the (r, z) plane, so
  // that su x sv points out.
  const double c = std::sqrt(0.5);
  const std::vector<Eigen::Vector2d> meridian = {{0, -1}, {1, -1}, {1, 0}, {1, 1}, {0, 1}};
  const std::vector<double> meridian_weights = {1, c, 1, c, 1};
  s.knots_v = {0, 0, 0, 0.5, 0.5, 1, 1, 1};
  s.degree_u = s.degree_v = 2;
  s.count_u = 9;
  s.count_v = 5;
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 5; ++j) {
      s.points.emplace_back(radius * meridian[j].x() * circle[i].x(),
                            radius * meridian[j].x() * circle[i].y(), radius * meridian[j].y());
      s.weights.push_back(circle_weights[i] * meridian_weights[j]);
    }
  }
  return s;
}

NurbsSurface NurbsSurface::Cylinder(double radius, double height) {
  std::vector<Eigen::Vector2d> circle;
  std::vector<double> circle_weights;
  NurbsSurface s;
  UnitCircle(&circle, &circle_weights, &s.knots_u);
  s.knots_v = {0, 0, 1, 1};
  s.degree_u = 2;
  s.degree_v = 1;
  s.count_u = 9;
  s.count_v = 2;
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 2; ++j) {
      s.points.emplace_back(radius * circle[i].x(), radius * circle[i].y(), height * j);
      s.weights.push_back(circle_weights[i]);
    }
  }
  return s;
}

Mesh Tessellate(const NurbsSurface& surface, int segments_u, int segments_v) {
  surface.Validate();
  if (segments_u < 1 || segments_v < 1) throw Error("tessellation: at least one segment each way");
  const int nu = segments_u + 1, nv = segments_v + 1;
  std::vector<double> us(nu), vs(nv);
  for (int i = 0; i < nu; ++i)
    us[i] = surface.MinU() + (surface.MaxU() - surface.MinU()) * i / segments_u;
  for (int j = 0; j < nv; ++j)
    vs[j] = surface.MinV() + (surface.MaxV() - surface.MinV()) * j / segments_v;
  const std::vector<Eigen::Vector3d> samples = surface.EvaluateGrid(us, vs);
  std::vector<Vec2f> uvs;
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j)
      uvs.emplace_back(static_cast<float>(i) / segments_u,
                       1.0f - static_cast<float>(j) / segments_v);
  }
  // Counter-clockwise in (u, v): counter-clockwise seen from the side su x sv points to.
  std::vector<std::vector<int>> faces;
  for (int i = 0; i < segments_u; ++i) {
    for (int j = 0; j < segments_v; ++j)
      faces.push_back({i * nv + j, (i + 1) * nv + j, (i + 1) * nv + j + 1, i * nv + j + 1});
  }
  return internal::WeldedMesh(samples, uvs, faces);
}

}  // namespace facies
