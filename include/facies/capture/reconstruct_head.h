// A personal, rigged, textured head from a capture project: the whole of `facies reconstruct`
// as one call. The cameras are calibrated and the points triangulated (SolveCapture), the
// triangulated landmarks fit the morphable head (FitPersonalHead), the default rig is fitted
// to it, and the skin's texture is baked from the photos that have images (BakeTexture).
// Nothing is written: the caller writes the mesh and the texture where it chooses.
#pragma once

#include <string>
#include <vector>

#include "facies/capture/capture_project.h"
#include "facies/model/face_fit.h"
#include "facies/capture/texture.h"
#include "facies/core/image.h"
#include "facies/core/mesh.h"

namespace facies {

struct ReconstructOptions {
  FaceFitOptions fit;
  TextureOptions texture;
  // What the skin's materials name as their colour texture (Material::diffuse_map: a file
  // name relative to the mesh's, such as "me.png"), where the caller will write `texture`.
  // Needed when a photo has an image.
  std::string texture_file;
  void Check() const;  // throws facies::Error naming the field
};

struct ReconstructSummary {
  CaptureSolution solution;  // cameras, calibrations, points, bundle adjustment
  int landmarks = 0;         // the triangulated landmarks the head was fitted to
  FaceFitSummary fit;
  int textured_photos = 0;  // photos with an image, baked into the texture (0: none)
  TextureSummary texture;   // when textured_photos > 0
  float face_scale = 0.0f;  // the default rig's, fitted to the head (Rig::face_scale)
  // Triangulated points not used for the head, for the caller to report: a name close to a
  // landmark's that is not one (a typo is likelier than a deliberate extra point), a landmark
  // behind a camera. (The solution's own warnings are in solution.warnings.)
  std::vector<std::string> warnings;
};

struct PersonalHead {
  // In the project's frame and units, with the neutral head's topology, parts, UVs and
  // landmarks; the skin's materials name options.texture_file when `texture` is not empty.
  Mesh mesh;
  Image texture;  // the skin's colour texture (options.texture.size square); empty when no
                  // photo has an image
  ReconstructSummary summary;
};

// Throws facies::Error for a photo that cannot be calibrated or whose image cannot be read
// (naming the photo), for fewer than 4 landmarks measured in two photos or more (with the
// reasons points were not used), or for options.texture_file empty when a photo has an image.
PersonalHead ReconstructHead(const CaptureProject& project, const ReconstructOptions& options = {});
// The same from a solution SolveCapture(project) gave (to report the cameras first).
PersonalHead ReconstructHead(const CaptureProject& project, const CaptureSolution& solution,
                             const ReconstructOptions& options = {});

}  // namespace facies
