#include "facies/rig/landmark_fit.h"

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/json_text.h"
#include "facies/core/kd_tree.h"
#include "facies/core/limits.h"
#include "facies/core/names.h"
#include "facies/model/ict_head.h"

namespace facies {

void ApplyLandmarkJson(std::string_view text, std::string_view source_view, Mesh* mesh) {
  const std::string source(source_view);
  CheckJsonNesting(text, source);
  const nlohmann::json root = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  if (root.is_discarded() || !root.is_object() || !root.contains("landmarks")) {
    throw Error(source + ": expected {\"landmarks\": ...} (see docs/formats.md)");
  }
  const nlohmann::json& landmarks = root["landmarks"];
  std::vector<std::string> names;
  for (int i = 0; i < kIctLandmarkCount; ++i)
    names.emplace_back(IctLandmarkName(static_cast<IctLandmark>(i)));
  std::vector<std::pair<std::string, const nlohmann::json*>> entries;
  if (landmarks.is_array()) {
    if (landmarks.size() != kIctLandmarkCount) {
      throw Error(source + ": landmarks: expected 68 entries in Multi-PIE order, got " +
                  std::to_string(landmarks.size()));
    }
    for (int i = 0; i < kIctLandmarkCount; ++i) entries.emplace_back(names[i], &landmarks[i]);
  } else if (landmarks.is_object()) {
    for (const auto& [name, value] : landmarks.items()) {
      if (std::find(names.begin(), names.end(), name) == names.end()) {
        throw Error(source + ": landmarks: " + UnknownNameMessage("landmark", name, names));
      }
      entries.emplace_back(name, &value);
    }
    for (const std::string& name : names) {
      if (!landmarks.contains(name))
        throw Error(source + ": landmarks: '" + name + "' is missing (all 68 are needed)");
    }
  } else {
    throw Error(source + ": landmarks: expected an object by name or an array of 68");
  }
  const KdTree tree(mesh->positions);
  mesh->landmarks.clear();
  for (const auto& [name, value] : entries) {
    const std::string where = source + ": landmarks: " + name;
    int vertex = -1;
    if (value->is_number_integer()) {
      // As written: an unsigned above 2^63 would wrap as a signed read.
      if (value->is_number_unsigned()
              ? value->get<uint64_t>() >= static_cast<uint64_t>(mesh->NumVertices())
              : (value->get<int64_t>() < 0 || value->get<int64_t>() >= mesh->NumVertices())) {
        throw Error(where + ": vertex " + value->dump() + " is out of range (the mesh has " +
                    std::to_string(mesh->NumVertices()) + ")");
      }
      vertex = static_cast<int>(value->get<int64_t>());
    } else if (value->is_array() && value->size() == 3 && (*value)[0].is_number() &&
               (*value)[1].is_number() && (*value)[2].is_number()) {
      Vec3f point;
      for (int i = 0; i < 3; ++i) {
        const double x = (*value)[i].get<double>();
        if (!(std::abs(x) <= limits::kMaxCoordinate)) {
          throw Error(where + ": expected coordinates within +-" +
                      FormatNumber(limits::kMaxCoordinate) + ", got " + Excerpt(value->dump()));
        }
        point[i] = static_cast<float>(x);
      }
      vertex = tree.Nearest(point).index;
    } else {
      throw Error(where + ": expected a vertex index or [x, y, z]");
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
