// The materials and thicknesses of the layered facial tissue (physics/tissue_mesh.h), in SI
// units, with the sources of their defaults. Read from JSON by physics/physics_config.h.
#pragma once

#include <string>
#include <vector>

#include "facies/core/types.h"

namespace facies {

// One tissue layer's material. Springs follow the biphasic law of Lee, Terzopoulos and Waters
// (SIGGRAPH 1995, section 4.1): stiffness `young_pa` up to a stretch of `knee_strain`, and
// `high_ratio` times stiffer beyond it (the collagen fibres taking the load).
struct LayerMaterial {
  double young_pa = 0;         // small-strain Young's modulus
  double bulk_ratio = 10;      // volume stiffness / young_pa (10: nearly incompressible)
  double damping_ratio = 0.3;  // of each spring's own oscillation (0: undamped)
  double knee_strain = 0.2;    // where the stiffer phase starts (tension only)
  double high_ratio = 3;       // stiffness beyond the knee / below it
};

// Total soft-tissue depth (skin surface to bone) near a landmark, in millimetres, blended with
// Gaussian weights of `radius` (face scale units) around the landmark moved by `offset`.
struct ThicknessAnchor {
  std::string landmark;
  Vec3f offset = Vec3f::Zero();  // face scale units, +y up
  float radius = 0.2f;
  float millimetres = 10;
};

// The forensic tissue-depth table of De Greef et al. ("Large-scale in-vivo Caucasian facial
// soft tissue thickness database for craniofacial reconstruction", Forensic Science
// International 159S, 2006), rounded, at the built-in head's landmarks: forehead 4.5 mm,
// glabella 5.5, nasion 6.5, nasal dorsum 3, brows 6.5, zygoma 7, philtrum 11, upper lip 12,
// lower lip 13, mentolabial sulcus 11, chin 11, jaw line 9; the cheeks 15 elsewhere.
std::vector<ThicknessAnchor> DefaultThicknessTable();

struct TissueOptions {
  // Dermis (with the epidermis on it), subcutaneous fat, muscle and fascia. In vivo moduli:
  // dermis 35 kPa and hypodermis 2 kPa by indentation (Pailler-Mattei et al., Medical
  // Engineering & Physics 30, 2008); passive muscle across its fibres ~10 kPa by shear-wave
  // elastography (Gennisson et al., Ultrasound Med. Biol. 36, 2010).
  LayerMaterial dermis{35e3, 10, 0.5, 0.15, 3};
  LayerMaterial fat{2e3, 10, 0.3, 0.3, 3};
  LayerMaterial muscle{10e3, 10, 0.3, 10, 1};
  double density = 1060;         // kg/m^3, soft tissue
  float dermis_mm = 2.0f;        // at most, and at most a fifth of the depth
  float muscle_fraction = 0.3f;  // of the depth, above the bone
  float default_mm = 15.0f;      // where no anchor is near (the cheeks)
  float default_weight = 0.3f;   // the default's weight in the blend (anchors weigh up to 1)
  std::vector<ThicknessAnchor> thickness = DefaultThicknessTable();
  float spacing_mm = 4.0f;   // between the tissue's columns, over the skin
  int normal_smoothing = 4;  // Laplacian passes over the normals the layers follow inward
  // Muscle forces: each muscle pulls the fascia with the force its hold on the bone (the muscle
  // layer in series with the bone node's tether) needs to keep the muscle's geometric
  // displacement, times this gain.
  float muscle_gain = 1.0f;
  // The bone node's tether to the skull, as a multiple of the muscle layer above it: the
  // periosteum and retaining ligaments hold the deep tissue closer than the muscles do.
  float tether_ratio = 10.0f;

  // Throws facies::Error "tissue physics: <field>: ..." naming the first bad field (a length,
  // modulus, density, ratio or weight that is not finite or out of its range, a negative
  // smoothing, a thickness anchor without a positive radius or depth).
  void Check() const;
};

}  // namespace facies
