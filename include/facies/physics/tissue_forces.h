// The forces inside the layered tissue (physics/tissue_mesh.h) and the energy they derive from:
//  - biphasic springs (Lee et al. 1995, eq. 1): f = k s up to the knee stretch s_c, then
//    k s_c + k_high (s - s_c), along the spring; damping c (v_b - v_a) on the relative velocity;
//  - volume preservation per prism (Lee et al. 1995, section 4.3, as an energy):
//    E = bulk (V - V0)^2 / (2 V0), so f_i = -bulk (V - V0) / V0 dV/dx_i, V the sum of the
//    prism's three tetrahedra;
//  - the skull (section 4.4): each column's bone node is tied to its anchor there (the posed
//    skull point, `anchors`) by a soft tether, E = k_t |x - a|^2 / 2, so that the tissue slides
//    over the bone (the loose areolar plane under the facial muscles lets the skin move a
//    centimetre); KeepOutOfTheSkull below is the non-penetration constraint.
// Conservative but for the damping, so that an undamped integrator's energy can be checked.
#pragma once

#include <vector>

#include "facies/core/thread_pool.h"
#include "facies/core/types.h"
#include "facies/physics/tissue_mesh.h"

namespace facies {

// A prism's volume at x (mesh units^3): minus a sixth of the determinants of its three
// tetrahedra (nodes t .. t + 3), positive for the skin's outward triangles; and its gradient by
// node. The rest volumes are this at rest, so the forces vanish there exactly.
float TissuePrismVolume(const Positions& x, const TissuePrism& prism, Vec3f gradient[6]);

// Per-thread force buffers, kept across calls so that a step allocates nothing.
struct TissueForceScratch {
  std::vector<Positions> buffers;
  Positions predicted;           // the implicit step's x + h v
  Positions previous;            // the implicit step's x at the start
  Positions velocity;            // the implicit step's (x - previous) / h
  Positions start;               // a line search's starting point
  Positions direction, product;  // a conjugate-gradient direction and its stiffness product
};

// f (#nodes by 3) = the elastic, volume and contact forces at x, plus damping at v when v is
// not null; `anchors` (#nodes by 3; the bone nodes' rows) are the bone nodes' points on the
// posed skull. With a pool the
// springs and prisms are split over its threads (the sum order changes, so results agree to
// rounding, not bit for bit).
void TissueForces(const TissueMesh& mesh, const Positions& x, const Positions* v,
                  const Positions& anchors, Positions* f, ThreadPool* pool = nullptr,
                  TissueForceScratch* scratch = nullptr);

// The potential energy of those forces at x (J times mesh units per metre, as the forces).
double TissueEnergy(const TissueMesh& mesh, const Positions& x, const Positions& anchors);

// Rayleigh's dissipation function of the springs' damping at velocities v: sum c |v_b - v_a|^2 / 2.
double TissueDampingEnergy(const TissueMesh& mesh, const Positions& v);

// The skull as a constraint: every simulated bone node below its anchor's tangent plane
// (`bone_normals`, #columns by 3, outward) goes back onto it, and loses its velocity into the
// skull (v may be null).
void KeepOutOfTheSkull(const TissueMesh& mesh, const Positions& anchors,
                       const Positions& bone_normals, Positions* x, Positions* v);

// The rest stiffness times u (the Hessian of TissueEnergy at rest), on every
// node (kinematic rows of u are taken as given). For the stability limit.
void RestStiffnessTimes(const TissueMesh& mesh, const Eigen::MatrixX3d& u, Eigen::MatrixX3d* ku);

// K(x) u: the Gauss-Newton stiffness of TissueForces at x times u (#nodes by 3; kinematic rows
// of u taken as given): each spring's k' n n^T plus its tension over length across it (none
// under compression), each prism's bulk grad V grad V^T / V0, each touching fascia node's
// tether. Positive semi-definite, so a conjugate-gradient solve with it is sound.
void TissueStiffnessTimes(const TissueMesh& mesh, const Positions& x, const Positions& u,
                          Positions* ku);

// How well the elements hold at x: the largest |V / V0 - 1| over the prisms, the prisms turned
// inside out (no volume, or a triangle facing against the bone's normal), and the simulated
// skin, fat and fascia nodes below their column's skull plane (and how far).
struct TissueQuality {
  double max_volume_change = 0;
  int beyond_3_percent = 0;  // prisms whose volume changed by more than 3%
  int inverted_elements = 0;
  int nodes_inside_bone = 0;
  double deepest_inside = 0;  // mesh units
};
TissueQuality MeasureTissue(const TissueMesh& mesh, const Positions& x, const Positions& anchors,
                            const Positions& bone_normals);

}  // namespace facies
