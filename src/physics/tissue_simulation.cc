#include "facies/physics/tissue_simulation.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <cmath>
#include <random>

#include "facies/core/check.h"
#include "facies/core/error.h"

namespace facies {
namespace {

using Sparse = Eigen::SparseMatrix<double>;

}  // namespace

struct TissueSimulation::Solver {
  std::vector<int32_t> free_of;  // per node: its row among the simulated nodes, or -1
  std::vector<int32_t> nodes;    // per row: the node
  Eigen::VectorXd mass;
  Sparse stiffness, damping;  // K0 and C over the simulated nodes
  double h = -1;
  Eigen::SimplicialLLT<Sparse> step;     // M + h C + h^2 K0, for the last h
  Eigen::SimplicialLLT<Sparse> statics;  // K0
  bool statics_ready = false;
  Eigen::MatrixX3d rhs, solution;

  explicit Solver(const TissueMesh& mesh) {
    free_of.assign(mesh.NumNodes(), -1);
    for (int node = 0; node < mesh.NumNodes(); ++node) {
      if (!mesh.kinematic[node]) {
        free_of[node] = static_cast<int32_t>(nodes.size());
        nodes.push_back(node);
      }
    }
    const int n = static_cast<int>(nodes.size());
    mass.resize(n);
    for (int i = 0; i < n; ++i) mass[i] = mesh.mass[nodes[i]];
    std::vector<Eigen::Triplet<double>> k, c;
    // A weight w between nodes a and b: the Laplacian's w on both diagonals and -w off them;
    // a kinematic end only adds to the simulated one's diagonal.
    auto pair = [this](std::vector<Eigen::Triplet<double>>* out, int a, int b, double w) {
      const int i = free_of[a], j = free_of[b];
      if (i >= 0) out->emplace_back(i, i, w);
      if (j >= 0) out->emplace_back(j, j, w);
      if (i >= 0 && j >= 0) {
        out->emplace_back(i, j, -w);
        out->emplace_back(j, i, -w);
      }
    };
    // The springs at their mean phase stiffness: 2 k_high / (k + k_high) < 2 bounds K0^-1 K.
    for (const TissueSpring& s : mesh.springs) {
      pair(&k, s.a, s.b, 0.5 * (s.k + s.k_high));
      pair(&c, s.a, s.b, s.damping);
    }
    // Volume: bulk g g^T / V0 over the prism's six nodes is at most bulk |g|^2 / (6 V0) times
    // the six nodes' clique Laplacian (g sums to zero); half as much again for the gradient's
    // growth under strain.
    for (const TissuePrism& prism : mesh.prisms) {
      Eigen::Vector3f grad[6];
      TissuePrismVolume(mesh.rest, prism, grad);
      double g2 = 0;
      for (const Eigen::Vector3f& g : grad) g2 += g.squaredNorm();
      const double w = 1.5 * prism.bulk * g2 / (6.0 * prism.rest_volume);
      for (int a = 0; a < 6; ++a) {
        for (int b = a + 1; b < 6; ++b) pair(&k, prism.nodes[a], prism.nodes[b], w);
      }
    }
    // The bone nodes' tethers.
    for (int col = 0; col < mesh.NumColumns(); ++col) {
      const int i = free_of[TissueMesh::Node(col, TissueMesh::kBone)];
      if (i >= 0) k.emplace_back(i, i, mesh.tether[col]);
    }
    stiffness.resize(n, n);
    stiffness.setFromTriplets(k.begin(), k.end());
    damping.resize(n, n);
    damping.setFromTriplets(c.begin(), c.end());
  }

  // The simulated nodes' rows of f, as the right-hand side.
  void Gather(const Positions& f) {
    rhs.resize(static_cast<Eigen::Index>(nodes.size()), 3);
    for (size_t i = 0; i < nodes.size(); ++i) rhs.row(i) = f.row(nodes[i]).cast<double>();
  }
};

TissueSimulation::TissueSimulation(TissueMesh mesh) : mesh_(std::move(mesh)) {
  solver_ = std::make_unique<Solver>(mesh_);
  Reset();
}
TissueSimulation::~TissueSimulation() = default;
TissueSimulation::TissueSimulation(TissueSimulation&&) noexcept = default;
TissueSimulation& TissueSimulation::operator=(TissueSimulation&&) noexcept = default;

void TissueSimulation::Reset() {
  x_ = mesh_.rest;
  target_ = mesh_.rest;
  v_.setZero(mesh_.NumNodes(), 3);
  external_.setZero(mesh_.NumNodes(), 3);
  normals_ = mesh_.normals;
}

void TissueSimulation::Drive(const Positions& kinematic, const Positions& external,
                             const Positions& normals) {
  FACIES_CHECK(kinematic.rows() == mesh_.NumNodes() && external.rows() == mesh_.NumNodes());
  target_ = kinematic;
  external_ = external;
  normals_ = normals;
}

void TissueSimulation::Place(const Positions& positions) {
  x_ = positions;
  v_.setZero(mesh_.NumNodes(), 3);
}

void TissueSimulation::MoveKinematic(double h) {
  for (int node = 0; node < mesh_.NumNodes(); ++node) {
    if (!mesh_.kinematic[node]) continue;
    v_.row(node) = (target_.row(node) - x_.row(node)) / static_cast<float>(h);
    x_.row(node) = target_.row(node);
  }
}

void TissueSimulation::StepSymplectic(double h, ThreadPool* pool) {
  MoveKinematic(h);
  TissueForces(mesh_, x_, &v_, target_, &f_, pool, &scratch_);
  const float hf = static_cast<float>(h);
  for (int node = 0; node < mesh_.NumNodes(); ++node) {
    if (mesh_.kinematic[node]) continue;
    v_.row(node) += (hf / mesh_.mass[node]) * (f_.row(node) + external_.row(node));
    x_.row(node) += hf * v_.row(node);
  }
  KeepOutOfTheSkull(mesh_, target_, normals_, &x_, &v_);
}

const TissueSimulation::Solver& TissueSimulation::Factor(double h) {
  Solver& s = *solver_;
  if (s.h != h) {
    Sparse a = (h * h) * s.stiffness + h * s.damping;
    for (Eigen::Index i = 0; i < a.rows(); ++i) a.coeffRef(i, i) += s.mass[i];
    s.step.compute(a);
    if (s.step.info() != Eigen::Success) throw Error("tissue physics: the step matrix is singular");
    s.h = h;
  }
  return s;
}

// Solves (a M + b C + c K(x)) z = r over the simulated nodes by conjugate gradients,
// preconditioned by the Cholesky factor of a M + b C + c K0 (`factor`); K(x) is the
// Gauss-Newton stiffness at x (tissue_forces.h). Stops at a relative residual `tolerance` or
// after `max_iterations`; returns the iterations.
int TissueSimulation::SolveLinear(const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>>& factor,
                                  double a, double b, double c, const Positions& x,
                                  int max_iterations, double tolerance) {
  Solver& s = *solver_;
  const Eigen::Index n = static_cast<Eigen::Index>(s.nodes.size());
  auto apply = [&](const Eigen::MatrixX3d& z, Eigen::MatrixX3d* out) {
    scratch_.direction.setZero(mesh_.NumNodes(), 3);
    for (Eigen::Index i = 0; i < n; ++i)
      scratch_.direction.row(s.nodes[i]) = z.row(i).cast<float>();
    TissueStiffnessTimes(mesh_, x, scratch_.direction, &scratch_.product);
    out->resize(n, 3);
    for (Eigen::Index i = 0; i < n; ++i)
      out->row(i) = c * scratch_.product.row(s.nodes[i]).cast<double>() + a * s.mass[i] * z.row(i);
    if (b != 0) *out += b * (s.damping * z);
  };
  Eigen::MatrixX3d& z = s.solution;
  z = factor.solve(s.rhs);  // the preconditioned first guess
  Eigen::MatrixX3d az, r, y, p, ap;
  apply(z, &az);
  r = s.rhs - az;
  const double goal = tolerance * s.rhs.norm();
  y = factor.solve(r);
  p = y;
  double ry = (r.array() * y.array()).sum();
  int iteration = 0;
  while (iteration < max_iterations && r.norm() > goal) {
    ++iteration;
    apply(p, &ap);
    const double pap = (p.array() * ap.array()).sum();
    if (!(pap > 0)) break;
    const double alpha = ry / pap;
    z += alpha * p;
    r -= alpha * ap;
    y = factor.solve(r);
    const double ry_next = (r.array() * y.array()).sum();
    p = y + (ry_next / ry) * p;
    ry = ry_next;
  }
  return iteration;
}

void TissueSimulation::StepImplicit(double h, int iterations, int linear_iterations,
                                    ThreadPool* pool) {
  Positions& previous = scratch_.previous;
  previous = x_;  // before the bone and the border move
  MoveKinematic(h);
  Solver& s = *solver_;
  Factor(h);
  // Backward Euler as a minimisation (Gast, Schroeder, Stomakhin, Jiang and Teran,
  // "Optimization Integrator for Large Time Steps", IEEE TVCG 2015): the new positions minimise
  //   Phi(x) = |x - (x_n + h v_n)|^2_M / (2 h^2) + h D((x - x_n) / h) + U(x) - f_ext . x,
  // D the springs' damping (Rayleigh's dissipation function), by Newton steps
  // (M / h^2 + C / h + K(x)) dx = -grad Phi, solved by conjugate gradients preconditioned with
  // M / h^2 + C / h + K0 (factored once per h), each halved until Phi goes down: stable at any
  // step, however far the bone moves in one.
  Positions& inertial = scratch_.predicted;
  Positions& velocity = scratch_.velocity;
  inertial = x_;
  for (const int32_t node : s.nodes) inertial.row(node) += static_cast<float>(h) * v_.row(node);
  x_ = inertial;  // the first guess: where inertia alone goes, out of the skull
  KeepOutOfTheSkull(mesh_, target_, normals_, &x_, nullptr);
  const float inv_h = static_cast<float>(1.0 / h);
  const double inv_h2 = 1.0 / (h * h);
  auto objective = [&]() {
    double kinetic = 0;
    for (size_t i = 0; i < s.nodes.size(); ++i) {
      const int node = s.nodes[i];
      kinetic += s.mass[i] * (x_.row(node) - inertial.row(node)).cast<double>().squaredNorm();
    }
    velocity = (x_ - previous) * inv_h;
    return 0.5 * inv_h2 * kinetic + h * TissueDampingEnergy(mesh_, velocity) + PotentialEnergy();
  };
  double phi = objective();
  for (int iteration = 0; iteration < std::max(1, iterations); ++iteration) {
    velocity = (x_ - previous) * inv_h;
    TissueForces(mesh_, x_, &velocity, target_, &f_, pool, &scratch_);
    f_ += external_;
    // -grad Phi = f - M (x - inertial) / h^2, scaled by h^2 for the factor of h^2 P.
    s.rhs.resize(static_cast<Eigen::Index>(s.nodes.size()), 3);
    for (size_t i = 0; i < s.nodes.size(); ++i) {
      const int node = s.nodes[i];
      s.rhs.row(i) = h * h * f_.row(node).cast<double>() -
                     s.mass[i] * (x_.row(node) - inertial.row(node)).cast<double>();
    }
    SolveLinear(s.step, 1.0, h, h * h, x_, linear_iterations, 1e-2);
    const double step = LineSearch(20, objective, &phi);
    if (step == 0) break;  // no step lowers it (or the direction was not finite)
    if (step * LargestMove() < 1e-7 * std::max(1.0f, mesh_.rest.cwiseAbs().maxCoeff())) break;
  }
  for (const int32_t node : s.nodes)
    v_.row(node) = (x_.row(node) - previous.row(node)) / static_cast<float>(h);
}

int TissueSimulation::SolveStatic(int max_iterations, double tolerance, int linear_iterations,
                                  ThreadPool* pool) {
  MoveKinematic(1.0);
  v_.setZero();
  Solver& s = *solver_;
  if (!s.statics_ready) {
    s.statics.compute(s.stiffness);
    if (s.statics.info() != Eigen::Success)
      throw Error("tissue physics: the tissue is not held by its bone");
    s.statics_ready = true;
  }
  // Newton's method on the energy: each step solves K(x) z = f by preconditioned conjugate
  // gradients (a descent direction: K is positive semi-definite), halved until the energy goes
  // down, so that a far first guess (a strained geometric pose) cannot throw it off.
  double energy = PotentialEnergy();
  for (int iteration = 1; iteration <= max_iterations; ++iteration) {
    TissueForces(mesh_, x_, nullptr, target_, &f_, pool, &scratch_);
    f_ += external_;
    s.Gather(f_);
    SolveLinear(s.statics, 0.0, 0.0, 1.0, x_, linear_iterations, 1e-2);
    const double step = LineSearch(
        30, [this] { return PotentialEnergy(); }, &energy);
    if (step == 0) return iteration;  // converged as far as the energy can tell
    if (step * LargestMove() < tolerance) return iteration;
  }
  return max_iterations;
}

double TissueSimulation::LargestMove() const {
  double largest = 0;
  for (Eigen::Index i = 0; i < solver_->solution.rows(); ++i)
    largest = std::max(largest, solver_->solution.row(i).norm());
  return largest;
}

double TissueSimulation::LineSearch(int halvings, const std::function<double()>& objective,
                                    double* value) {
  const Solver& s = *solver_;
  Positions& start = scratch_.start;
  start = x_;
  double step = 1.0;
  for (int halving = 0; halving < halvings; ++halving, step *= 0.5) {
    for (size_t i = 0; i < s.nodes.size(); ++i) {
      const int node = s.nodes[i];
      x_.row(node) = start.row(node) + static_cast<float>(step) * s.solution.row(i).cast<float>();
    }
    KeepOutOfTheSkull(mesh_, target_, normals_, &x_, nullptr);
    const double trial = objective();
    if (trial <= *value) {
      *value = trial;
      return step;
    }
  }
  x_ = start;
  return 0;
}

double TissueSimulation::StabilityLimit() {
  if (stability_limit_ > 0) return stability_limit_;
  // Power iteration on M^-1 K (K the rest Hessian) over the simulated nodes.
  const Solver& s = *solver_;
  std::mt19937 random(7);
  std::normal_distribution<double> normal;
  Eigen::MatrixX3d u = Eigen::MatrixX3d::Zero(mesh_.NumNodes(), 3), ku;
  for (const int32_t node : s.nodes) u.row(node) << normal(random), normal(random), normal(random);
  double lambda = 0;
  for (int iteration = 0; iteration < 300; ++iteration) {
    RestStiffnessTimes(mesh_, u, &ku);
    double uku = 0, umu = 0;
    for (size_t i = 0; i < s.nodes.size(); ++i) {
      const int node = s.nodes[i];
      uku += u.row(node).dot(ku.row(node));
      umu += s.mass[i] * u.row(node).squaredNorm();
    }
    lambda = uku / umu;
    u.setZero();
    double norm = 0;
    for (size_t i = 0; i < s.nodes.size(); ++i) {
      const int node = s.nodes[i];
      u.row(node) = ku.row(node) / s.mass[i];
      norm = std::max(norm, u.row(node).cwiseAbs().maxCoeff());
    }
    u /= norm;
  }
  stability_limit_ = 2.0 / std::sqrt(lambda);
  return stability_limit_;
}

double TissueSimulation::KineticEnergy() const {
  double energy = 0;
  for (int node = 0; node < mesh_.NumNodes(); ++node)
    energy += 0.5 * mesh_.mass[node] * v_.row(node).cast<double>().squaredNorm();
  return energy;
}

double TissueSimulation::PotentialEnergy() const {
  double work = 0;
  for (int node = 0; node < mesh_.NumNodes(); ++node) {
    if (!mesh_.kinematic[node])
      work += external_.row(node).cast<double>().dot(
          (x_.row(node) - mesh_.rest.row(node)).cast<double>());
  }
  return TissueEnergy(mesh_, x_, target_) - work;
}

}  // namespace facies
