#include "facies/rig/landmark_fit.h"

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/kd_tree.h"
#include "facies/core/limits.h"
#include "facies/core/names.h"
#include "facies/model/ict_head.h"
#include "facies_internal/json_fields.h"

namespace facies {

void ApplyLandmarkJson(std::string_view text, std::string_view source_view, Mesh* mesh) {
  using internal::Field;
  const std::string source(source_view);
  const nlohmann::json document = internal::ParseJson(text, source);
  const Field root(document, source);
  if (!root.Has("landmarks"))
    throw Error(source + ": expected {\"landmarks\": ...} (see docs/formats.md)");
  const Field landmarks = root.Get("landmarks");
  std::vector<std::string> names;
  for (int i = 0; i < kIctLandmarkCount; ++i)
    names.emplace_back(IctLandmarkName(static_cast<IctLandmark>(i)));
  std::vector<std::pair<std::string, Field>> entries;
  if (landmarks.IsArray()) {
    if (landmarks.Size() != kIctLandmarkCount) {
      landmarks.Fail("expected 68 entries in Multi-PIE order, got " +
                     std::to_string(landmarks.Size()));
    }
    for (int i = 0; i < kIctLandmarkCount; ++i)
      entries.emplace_back(names[i], landmarks.At(i).Noted(names[i]));
  } else if (landmarks.IsObject()) {
    for (const auto& [name, value] : landmarks.Members()) {
      if (std::find(names.begin(), names.end(), name) == names.end())
        landmarks.Fail(UnknownNameMessage("landmark", name, names));
      entries.emplace_back(name, value);
    }
    for (const std::string& name : names) {
      if (!landmarks.Has(name)) landmarks.Fail("'" + name + "' is missing (all 68 are needed)");
    }
  } else {
    landmarks.Expected("an object by name or an array of 68");
  }
  const KdTree tree(mesh->positions);
  mesh->landmarks.clear();
  for (const auto& [name, value] : entries) {
    int vertex = -1;
    if (value.json().is_number_integer()) {
      const nlohmann::json& index = value.json();
      // As written: an unsigned above 2^63 would wrap as a signed read.
      if (index.is_number_unsigned()
              ? index.get<uint64_t>() >= static_cast<uint64_t>(mesh->NumVertices())
              : (index.get<int64_t>() < 0 || index.get<int64_t>() >= mesh->NumVertices())) {
        value.Fail("vertex " + index.dump() + " is out of range (the mesh has " +
                   std::to_string(mesh->NumVertices()) + ")");
      }
      vertex = static_cast<int>(index.get<int64_t>());
    } else if (value.IsArray()) {
      const Eigen::Vector3d point =
          value.AsVector<3>("a vertex index or [x, y, z]",
                            internal::Range::Within(limits::kMaxCoordinate), "coordinates");
      vertex = tree.Nearest(point.cast<float>()).index;
    } else {
      value.Expected("a vertex index or [x, y, z]");
    }
    mesh->landmarks.push_back({name, vertex});
  }
  // Keep the landmarks in Multi-PIE order whatever the file's order.
  std::sort(mesh->landmarks.begin(), mesh->landmarks.end(),
            [&](const Landmark& a, const Landmark& b) {
              return std::find(names.begin(), names.end(), a.name) <
                     std::find(names.begin(), names.end(), b.name);
            });
}

void ApplyLandmarkFile(const std::filesystem::path& path, Mesh* mesh) {
  ApplyLandmarkJson(ReadFileToString(path), path.string(), mesh);
}

}  // namespace facies
