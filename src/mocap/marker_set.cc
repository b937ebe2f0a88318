#include "facies/mocap/marker_set.h"

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "facies/core/data_dir.h"
#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/json_text.h"
#include "facies/core/limits.h"
#include "facies/core/names.h"
#include "facies_internal/json_fields.h"

namespace facies {

namespace {

constexpr int kMarkerSetVersion = 1;
constexpr double kMaxHeightMm = 20.0;  // a facial marker is 1.5 to 6 mm; a head band's, 14 mm
constexpr double kWeightSumTolerance = 1e-3;

}  // namespace

const MarkerPlacement* MarkerSet::Find(std::string_view name) const {
  for (const MarkerPlacement& marker : markers) {
    if (marker.name == name) return &marker;
  }
  return nullptr;
}

MarkerSet MarkerSetFromJson(std::string_view text, std::string_view source_view, const Mesh& mesh) {
  using internal::Field;
  using internal::Range;
  const std::string source(source_view);
  CheckJsonNesting(text, source);
  const nlohmann::json document = internal::ParseJson(text, source);
  const Field root(document, source);
  if (!root.Has("facies_markers")) {
    throw Error(source +
                ": expected a facies marker set ({\"facies_markers\": 1, \"markers\": "
                "[...]}, docs/formats.md)");
  }
  root.Get("facies_markers").AsVersion(kMarkerSetVersion);
  const Field markers = root.Get("markers", "an array of markers");
  if (!markers.IsArray()) markers.Expected("an array of markers");
  if (markers.Size() == 0) markers.Fail("no markers (expected at least one)");

  std::vector<std::string> landmark_names;
  for (const Landmark& landmark : mesh.landmarks) landmark_names.push_back(landmark.name);
  // A marker's height is given in millimetres whatever the mesh's unit (centimetres when the
  // mesh does not say, as the built-in head).
  const double meters_per_unit = mesh.MetersPerUnitOrCm();

  MarkerSet set;
  std::map<std::string, size_t, std::less<>> seen;
  for (size_t m = 0; m < markers.Size(); ++m) {
    const Field entry = markers.At(m);
    entry.Object("an object with \"name\"");
    MarkerPlacement marker;
    const Field name_field = entry.Get("name", "a string");
    marker.name = name_field.AsString("a marker name");
    if (marker.name.empty() || marker.name.size() > limits::kMaxIdLength) {
      name_field.Expected("a marker name of 1 to " + std::to_string(limits::kMaxIdLength) +
                          " characters");
    }
    if (const auto [it, added] = seen.emplace(marker.name, m); !added) {
      name_field.Fail("'" + Excerpt(marker.name) + "' is also markers[" +
                      std::to_string(it->second) + "]'s name (names must be unique)");
    }
    const Field noted = entry.Noted("marker '" + Excerpt(marker.name) + "'");
    marker.rigid = noted.Bool("rigid", false);
    marker.height = static_cast<float>(
        noted.Number("height_mm", Range::Closed(0.0, kMaxHeightMm), 0.0, "millimetres") * 1e-3 /
        meters_per_unit);

    int kinds = 0;
    for (const char* key : {"landmark", "vertex", "face", "point"}) kinds += noted.Has(key);
    if (kinds != 1) {
      noted.Fail(kinds == 0 ? "expected one of \"landmark\", \"vertex\", \"face\" (with "
                              "\"weights\") or \"point\""
                            : "has more than one of \"landmark\", \"vertex\", \"face\" and "
                              "\"point\" (expected exactly one)");
    }
    if (noted.Has("weights") && !noted.Has("face"))
      noted.FailAt("weights", "only a \"face\" marker has weights");
    if (const auto field = noted.Find("landmark")) {
      const std::string landmark = field->AsString("a landmark name");
      const Landmark* found = mesh.FindLandmark(landmark);
      if (!found) field->Fail(UnknownNameMessage("landmark", landmark, landmark_names));
      if (found->vertex < 0 || found->vertex >= mesh.NumVertices())
        field->Fail("landmark '" + landmark + "' has no vertex on this mesh");
      marker.vertices = {found->vertex};
      marker.weights = {1.0f};
    } else if (const auto field = noted.Find("vertex")) {
      if (mesh.NumVertices() == 0) field->Fail("the mesh has no vertices");
      marker.vertices = {static_cast<int32_t>(field->AsInteger(0, mesh.NumVertices() - 1))};
      marker.weights = {1.0f};
    } else if (const auto field = noted.Find("face")) {
      if (mesh.NumFaces() == 0) field->Fail("the mesh has no faces");
      const int face = static_cast<int>(field->AsInteger(0, mesh.NumFaces() - 1));
      const std::span<const int32_t> corners = mesh.Face(face);
      const Field weights = noted.Get("weights", "one weight per corner of the face");
      const std::string what = "an array of " + std::to_string(corners.size()) + " weights (face " +
                               std::to_string(face) + " has " + std::to_string(corners.size()) +
                               " corners)";
      if (!weights.IsArray() || weights.Size() != corners.size()) weights.Expected(what);
      const std::vector<double> w = weights.AsNumbers(Range::Closed(0.0, 1.0), "weights");
      double sum = 0.0;
      for (const double x : w) sum += x;
      if (!(std::abs(sum - 1.0) <= kWeightSumTolerance)) {
        weights.Fail("the weights sum to " + FormatNumber(sum) + ", expected 1 (within " +
                     FormatNumber(kWeightSumTolerance) + ")");
      }
      for (size_t c = 0; c < corners.size(); ++c) {
        marker.vertices.push_back(corners[c]);
        marker.weights.push_back(static_cast<float>(w[c] / sum));
      }
    } else {
      const Field point = noted.Get("point");
      if (!marker.rigid)
        point.Fail("a \"point\" marker must be \"rigid\": true (it moves with the skull only)");
      marker.point =
          point.AsVector<3>("[x, y, z]", Range::Within(limits::kMaxCoordinate), "coordinates")
              .cast<float>();
    }
    set.markers.push_back(std::move(marker));
  }
  return set;
}

MarkerSet ReadMarkerSet(const std::filesystem::path& path, const Mesh& mesh) {
  return MarkerSetFromJson(ReadFileToString(path), path.string(), mesh);
}

std::filesystem::path DefaultMarkerSetPath() { return DataDir() / "mocap" / "face30.json"; }

MarkerSet DefaultMarkerSet(const Mesh& mesh) { return ReadMarkerSet(DefaultMarkerSetPath(), mesh); }

}  // namespace facies
