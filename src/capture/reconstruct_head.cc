#include "facies/capture/reconstruct_head.h"

#include <algorithm>

#include "facies/core/check.h"
#include "facies/core/error.h"
#include "facies/core/names.h"
#include "facies/model/ict_head.h"
#include "facies/model/morphable_head.h"
#include "facies/rig/rig.h"
#include "facies/rig/rig_spec.h"

namespace facies {
namespace {

// The triangulated points that are landmarks of the model and in front of the cameras; why
// the others are left out goes to `warnings`.
std::vector<MeasuredLandmark> HeadLandmarks(const CaptureSolution& solution, const Mesh& neutral,
                                            std::vector<std::string>* warnings) {
  std::vector<std::string> names;
  for (const Landmark& l : neutral.landmarks) names.push_back(l.name);
  std::vector<MeasuredLandmark> landmarks;
  for (const auto& [name, p] : solution.points) {
    if (neutral.FindLandmark(name) == nullptr) {
      // Not a landmark: a typo is likelier than a deliberate extra point near a landmark name.
      const std::vector<std::string> close = CloseMatches(name, names, 1);
      if (!close.empty()) {
        warnings->push_back("'" + name + "' is not one of the 68 landmarks (did you mean '" +
                            close[0] + "'?): triangulated, not used for the head");
      }
      continue;
    }
    if (p.behind) {
      warnings->push_back("'" + name + "' triangulates behind a camera: not used");
      continue;
    }
    landmarks.push_back({name, p.x_in_world});
  }
  return landmarks;
}

// The skin's faces: the texture covers them and their materials name it.
std::vector<int32_t> SkinFaces(const Mesh& head) {
  std::vector<int32_t> skin;
  for (const PartRole role : {PartRole::kFace, PartRole::kHeadAndNeck}) {
    if (const Part* p = head.FindPart(role))
      skin.insert(skin.end(), p->faces.begin(), p->faces.end());
  }
  return skin;
}

void UseTexture(const std::vector<int32_t>& skin, const std::string& file, Mesh* head) {
  std::vector<bool> textured(head->materials.size(), false);
  for (int32_t f : skin) {
    if (!head->face_materials.empty() && head->face_materials[f] >= 0)
      textured[head->face_materials[f]] = true;
  }
  for (size_t m = 0; m < head->materials.size(); ++m) {
    if (!textured[m]) continue;
    head->materials[m].diffuse_map = file;
    head->materials[m].diffuse = Vec3f::Ones();  // the texture carries the colour
  }
}

}  // namespace

void ReconstructOptions::Check() const {
  try {
    fit.Check();
  } catch (const Error& e) {
    throw Error(std::string("fit.") + e.what());
  }
  try {
    texture.Check();
  } catch (const Error& e) {
    throw Error(std::string("texture.") + e.what());
  }
}

PersonalHead ReconstructHead(const CaptureProject& project, const ReconstructOptions& options) {
  options.Check();
  return ReconstructHead(project, SolveCapture(project), options);
}

PersonalHead ReconstructHead(const CaptureProject& project, const CaptureSolution& solution,
                             const ReconstructOptions& options) {
  options.Check();
  FACIES_CHECK(solution.cameras.size() == project.photos.size());
  const bool textured = std::any_of(project.photos.begin(), project.photos.end(),
                                    [](const CapturePhoto& p) { return !p.image.empty(); });
  if (textured && options.texture_file.empty())
    throw Error("texture_file: needed to texture the head (the photos have images)");
  PersonalHead out;
  ReconstructSummary& summary = out.summary;
  summary.solution = solution;
  const MorphableHead model = MorphableHead::Load();
  const std::vector<MeasuredLandmark> landmarks =
      HeadLandmarks(solution, model.neutral(), &summary.warnings);
  if (landmarks.size() < 4) {
    std::string message =
        "a head needs at least 4 of the 68 landmarks (facies info --landmarks) measured in two "
        "photos or more; found " +
        std::to_string(landmarks.size());
    for (const std::string& w : summary.warnings) message += "; " + w;
    throw Error(message);
  }
  summary.landmarks = static_cast<int>(landmarks.size());
  out.mesh = FitPersonalHead(model, landmarks, options.fit, &summary.fit);
  AssignIctRoles(&out.mesh);  // the kit's parts, by the kit's names, where the model gave none
  summary.face_scale = Rig::Build(DefaultRigSpec(), out.mesh).face_scale();  // the rig fits it
  if (!textured) return out;
  // The skin's texture from the photos that have images.
  std::vector<Image> images;
  std::vector<TexturePhoto> photos;
  images.reserve(project.photos.size());  // the photos point into it
  for (size_t c = 0; c < project.photos.size(); ++c) {
    if (project.photos[c].image.empty()) continue;
    try {
      images.push_back(ReadImage(project.folder / project.photos[c].image));
    } catch (const Error& e) {
      throw Error("photo '" + project.photos[c].name + "': " + e.what());
    }
    photos.push_back({&images.back(), solution.cameras[c]});
  }
  const std::vector<int32_t> skin = SkinFaces(out.mesh);
  out.texture = BakeTexture(out.mesh, photos, skin, options.texture, &summary.texture);
  summary.textured_photos = static_cast<int>(photos.size());
  UseTexture(skin, options.texture_file, &out.mesh);
  return out;
}

}  // namespace facies
