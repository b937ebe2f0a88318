// The tissue in time: its state (node positions and velocities), what drives it (the bone and
// the border, and the muscles' forces), and three ways to move it:
//  - StepSymplectic: semi-implicit (symplectic) Euler, as Lee et al. 1995 (section 5):
//    v += h M^-1 f(x, v); x += h v. Stable for h below StabilityLimit() = 2 / omega_max (the
//    highest undamped frequency, by power iteration on M^-1 K at rest); damping ratio zeta
//    lowers it to (sqrt(1 + zeta^2) - zeta) times that.
//  - StepImplicit: backward Euler, one Newton step about x + h v (Baraff and Witkin, "Large
//    Steps in Cloth Simulation", SIGGRAPH 1998): (M + h C + h^2 K) dv = h f(x + h v, v). The
//    system is solved with a constant stiffness K0 that bounds the true one (Desbrun,
//    Schroeder and Barr, "Interactive Animation of Structured Deformable Objects", Graphics
//    Interface 1999), factored (sparse Cholesky) once per step size, optionally refined by
//    conjugate gradients with the Gauss-Newton stiffness at x. K0 is isotropic per spring and
//    volume element (their stiffest phase spread on the identity), so it holds under any
//    rotation; with K <= 2 K0 the step is stable at any h.
//  - SolveStatic: the rest under the drive: x += K0^-1 f(x) (or the refined solve), halved
//    until the energy goes down, until the largest move is below a tolerance.
// Units as tissue_mesh.h.
#pragma once

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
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
  // `linear_iterations` conjugate-gradient iterations refine the step's linear solve with the
  // stiffness at x (0: the constant bound alone, Desbrun et al.'s step).
  void StepImplicit(double h, int linear_iterations = 0, ThreadPool* pool = nullptr);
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
  // Conjugate-gradient iterations of the last implicit step.
  int last_linear_iterations() const { return last_linear_iterations_; }

 private:
  struct Solver;
  void MoveKinematic(double h);
  int SolveLinear(const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>>& factor, double a,
                  double b, double c, const Positions& x, int max_iterations, double tolerance);
  const Solver& Factor(double h);

  TissueMesh mesh_;
  Positions x_, v_, f_, target_, external_, normals_;
  TissueForceScratch scratch_;
  std::unique_ptr<Solver> solver_;
  double stability_limit_ = 0;
  int last_linear_iterations_ = 0;
};

}  // namespace facies
