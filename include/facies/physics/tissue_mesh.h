// The layered tissue under a rigged face, after Lee, Terzopoulos and Waters ("Realistic
// Modeling for Facial Animation", SIGGRAPH 1995, section 4): every skin triangle of the face
// becomes three stacked prism elements, dermis, subcutaneous fat and muscle, whose nodes lie on
// four surfaces along the smoothed inward normals: the epidermis (on the rig's skin),
// the dermis-fat boundary, the fascia (where the muscles pull) and the bone (nodes that slide
// on the skull, tethered to the points the skull and the jaw carry). Springs join the nodes along
// every prism edge and across every side face; each prism keeps its volume.
//
// Units: lengths in mesh units; masses in kg; spring stiffness in N/m and damping in N s/m
// (k / m is in 1/s^2 whatever the length unit); volume stiffness in Pa times the unit's size
// in metres, so that forces come out in N/m times mesh units (physics/tissue_forces.h).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "facies/core/types.h"
#include "facies/physics/tissue_options.h"

namespace facies {

class Rig;

struct TissueSpring {
  int32_t a = 0, b = 0;  // nodes
  float rest = 0;        // length
  float k = 0;           // stiffness up to the knee
  float k_high = 0;      // beyond it (tension)
  float knee = 0;        // stretch where the second phase starts, mesh units (rest * strain)
  float damping = 0;     // of the relative velocity
};

struct TissuePrism {
  // Top triangle (outer node surface) then the bottom one, node for node beneath it; the
  // order makes the rest volume positive (three tetrahedra, physics/tissue_forces.h).
  std::array<int32_t, 6> nodes{};
  float rest_volume = 0;  // mesh units^3
  float bulk = 0;         // Pa * metres per unit
};

struct TissueMesh {
  static constexpr int kSurfaces = 4;  // epidermis, dermis-fat, fascia, bone
  static constexpr int kFascia = 2;
  static constexpr int kBone = 3;
  static int Node(int column, int surface) { return column * kSurfaces + surface; }

  // Per column: its point on the rig's skin, as weights of a skin triangle's vertices (the
  // columns stand on an even grid laid over the skin's texture coordinates).
  std::vector<std::array<int32_t, 3>> skin_vertices;
  std::vector<Vec3f> skin_weights;
  std::vector<uint8_t> pinned;  // on the tissue's border: its skin follows the geometric rig
  Positions normals;            // smoothed rest normals the layers follow inward
  // The muscle layer's stiffness between the fascia node and the bone nodes (N/m), and the
  // bone node's tether to its point on the skull (TissueOptions::tether_ratio times it).
  std::vector<float> attachment;
  std::vector<float> tether;
  // Per node (column * kSurfaces + surface):
  Positions rest;                  // mesh units
  std::vector<float> depth;        // below the skin along the column's normal
  std::vector<float> mass;         // kg; 0 for the kinematic nodes
  std::vector<uint8_t> kinematic;  // the pinned columns' skin nodes: driven, not simulated

  std::vector<std::array<int32_t, 3>> triangles;  // columns, as the skin's triangles
  std::vector<std::array<int32_t, 2>> edges;      // columns joined by a triangle edge
  std::vector<TissueSpring> springs;
  std::vector<TissuePrism> prisms;
  double meters_per_unit = 0.01;

  // The rig's skin vertices that the tissue carries, each on an epidermis triangle (columns
  // and weights): a vertex moves by what the simulation adds to its triangle's geometric pose.
  struct Embedded {
    int32_t vertex;
    std::array<int32_t, 3> columns;
    Vec3f weights;
  };
  std::vector<Embedded> embedded;

  int NumColumns() const { return static_cast<int>(skin_weights.size()); }
  int NumNodes() const { return static_cast<int>(rest.rows()); }
  int NumFreeNodes() const;
};

// Grows the tissue under `rig`'s face: columns on an even grid (TissueOptions::spacing_mm)
// over the texture coordinates of the skin part (PartRole::kFace, or all), less what other
// rig stages own (the lids, which slide over the eyes, and the fixed vertices); grid cells do
// not bridge the lips. One ring of border columns is pinned to the geometric rig. Depths come
// from the thickness table, shortened where the inward columns would fold a prism over.
// Throws facies::Error, before it reads the rig, when `options` fail TissueOptions::Check, when
// the head is not self-consistent (Mesh::Validate) or lacks faces, texture coordinates or the
// rig's face regions (a rig made by Rig::Restrict keeps positions only); and later when there
// is no textured skin to grow it on (no skin triangle, a grid too fine or too coarse for it).
TissueMesh BuildTissueMesh(const Rig& rig, const TissueOptions& options = {});

// Each column's point on the skin of a pose of the rig (#V by 3) -> #columns by 3.
void ColumnPoints(const TissueMesh& mesh, const Positions& pose, Positions* points);
// Area-weighted normals of the tissue's triangles at the column points, smoothed `passes` times
// over the tissue's edges, unit length. What the layers follow inward.
void TissueNormals(const TissueMesh& mesh, const Positions& points, int passes, Positions* normals);

}  // namespace facies
