// The tissue in time: its state (node positions and velocities), what drives it (the bone and
// the border, and the muscles' forces), and three ways to move it:
//  - StepSymplectic: semi-implicit (symplectic) Euler, as Lee et al. 1995 (section 5):
//    v += h M^-1 f(x, v); x += h v. Stable for h below StabilityLimit() = 2 / omega_max (the
//    highest undamped frequency, by power iteration on M^-1 K at rest); damping ratio zeta
//    lowers it to (sqrt(1 + zeta^2) - zeta) times that.
//  - StepImplicit: backward Euler as a minimisation (Gast et al., "Optimization Integrator for
//    Large Time Steps", IEEE TVCG 2015): x minimises |x - x_n - h v_n|^2_M / (2 h^2) + U(x)
//    + h D((x - x_n) / h) - f_ext . x (D the springs' damping), by a few Newton steps solved by
//    conjugate gradients preconditioned with M / h^2 + C / h + K0, each halved until the
//    objective goes down, so it is stable at any h. K0 is a constant stiffness that bounds
//    the true one (Desbrun, Schroeder and Barr, Graphics Interface 1999): isotropic per spring
//    and volume element, so it holds under any rotation, factored (sparse Cholesky) once per
//    step size.
//  - SolveStatic: the rest under the drive: x += K0^-1 f(x) (or the refined solve), halved
//    until the energy goes down, until the largest move is below a tolerance.
// Units as tissue_mesh.h.
#pragma once

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <functional>
#include <memory>

#include "facies/core/thread_pool.h"
#include "facies/physics/tissue_forces.h"
#include "facies/physics/tissue_mesh.h"

namespace facies {

class TissueSimulation {
 public:
  explicit TissueSimulation(TissueMesh mesh);
  ~TissueSimulation();
  TissueSimulation(TissueSimulation&&) noexcept;
  TissueSimulation& operator=(TissueSimulation&&) noexcept;

  const TissueMesh& mesh() const { return mesh_; }
  const Positions& positions() const { return x_; }
  const Positions& velocities() const { return v_; }
  const Positions& bone_normals() const { return normals_; }
  const Positions& targets() const { return target_; }
  // For tests and tools that set a state of their own (a perturbation to release).
  Positions& positions() { return x_; }
  Positions& velocities() { return v_; }

  // Back to rest: every node at its rest position, still, unloaded.
  void Reset();
  // What the next step (or solve) ends at: every kinematic node's position and every bone
  // node's anchor on the skull (other rows are ignored), the force on every simulated node
  // (N/m times mesh units; kinematic rows ignored), the skull's normals per column.
  void Drive(const Positions& kinematic, const Positions& external, const Positions& normals);
  // Puts every node at `positions` (a first guess: the simulated rows too), still.
  void Place(const Positions& positions);

  void StepSymplectic(double h, ThreadPool* pool = nullptr);
  // `iterations` Newton steps (at least one; fewer when the objective stops moving), each
  // solved with up to `linear_iterations` conjugate-gradient iterations.
  void StepImplicit(double h, int iterations = 3, int linear_iterations = 10,
                    ThreadPool* pool = nullptr);
  // Returns the iterations it took (max_iterations when no step got below tolerance, mesh
  // units); `linear_iterations` as StepImplicit (0: each iteration is x += K0^-1 f, halved
  // until the energy goes down).
  int SolveStatic(int max_iterations, double tolerance, int linear_iterations = 0,
                  ThreadPool* pool = nullptr);

  // 2 / omega_max for StepSymplectic without damping, seconds (computed once).
  double StabilityLimit();
  double KineticEnergy() const;
  // Elastic, volume and contact energy, less the external forces' work from rest.
  double PotentialEnergy() const;

 private:
  struct Solver;
  void MoveKinematic(double h);
  // Moves the simulated nodes along the last solution by the largest of 1, 1/2, 1/4, ... (at
  // most `halvings`) that does not raise `objective` above *value (which it updates), the
  // skull kept out; returns that step, or 0 and the nodes where they were.
  double LineSearch(int halvings, const std::function<double()>& objective, double* value);
  // The largest node move in the last solution.
  double LargestMove() const;
  int SolveLinear(const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>>& factor, double a,
                  double b, double c, const Positions& x, int max_iterations, double tolerance);
  const Solver& Factor(double h);

  TissueMesh mesh_;
  Positions x_, v_, f_, target_, external_, normals_;
  TissueForceScratch scratch_;
  std::unique_ptr<Solver> solver_;
  double stability_limit_ = 0;
};

}  // namespace facies
