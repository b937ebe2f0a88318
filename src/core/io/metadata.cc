#include "io/metadata.h"

#include <cstdint>
#include <optional>

#include "facies/core/error.h"
#include "facies/core/json_text.h"
#include "facies/core/limits.h"

namespace facies::internal {
namespace {

using nlohmann::json;

int32_t Index(const Field& value) { return static_cast<int32_t>(value.AsInteger(0, INT32_MAX)); }

// An optional name from one of the roles' vocabularies (core/roles.h): absent is kNone, which
// model/ict_head.h's AssignIctRoles fills from the kit's names.
template <typename Enum>
Enum ReadRole(const Field& object, const char* key,
              std::optional<Enum> (*from_string)(std::string_view), std::string (*names)()) {
  const std::optional<Field> field = object.Find(key);
  if (!field) return Enum{};
  const std::optional<Enum> value =
      field->IsString() ? from_string(field->json().get_ref<const std::string&>()) : std::nullopt;
  if (!value) field->Expected("one of " + names());
  return *value;
}

}  // namespace

json IndicesToRanges(const std::vector<int32_t>& indices) {
  json ranges = json::array();
  for (size_t i = 0; i < indices.size();) {
    size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    ranges.push_back({indices[i], indices[j]});
    i = j + 1;
  }
  return ranges;
}

std::vector<int32_t> RangesToIndices(const Field& ranges, int32_t limit) {
  // Read from the JSON directly (a part may have thousands of runs); a Field names the bad one.
  if (!ranges.IsArray()) ranges.Expected("an array of [first, last] pairs");
  const json& list = ranges.json();
  std::vector<int32_t> indices;
  for (size_t i = 0; i < list.size(); ++i) {
    const json& range = list[i];
    if (!range.is_array() || range.size() != 2) ranges.At(i).Expected("[first, last]");
    auto index = [&](size_t k) {
      const json& value = range[k];
      if (value.is_number_unsigned() && value.get<uint64_t>() <= INT32_MAX)
        return static_cast<int32_t>(value.get<uint64_t>());
      return Index(ranges.At(i).At(k));  // throws
    };
    const int32_t first = index(0), last = index(1);
    if (last < first || (!indices.empty() && first <= indices.back()))
      ranges.At(i).Expected("ascending, non-overlapping [first, last] pairs");
    if (last >= limit) ranges.At(i).Expected("indices below " + std::to_string(limit));
    for (int32_t v = first; v <= last; ++v) indices.push_back(v);
  }
  return indices;
}

json MetadataToJson(const Mesh& mesh, bool with_materials) {
  json record = {{"facies", kMetadataVersion}};
  record["meters_per_unit"] = mesh.meters_per_unit;  // 0: unknown
  json parts = json::array();
  for (const Part& part : mesh.parts) {
    parts.push_back({{"name", part.name},
                     {"vertices", IndicesToRanges(part.vertices)},
                     {"faces", IndicesToRanges(part.faces)}});
    if (part.role != PartRole::kNone) parts.back()["role"] = ToString(part.role);
    if (part.side != Side::kNone) parts.back()["side"] = ToString(part.side);
  }
  // Empty lists are left out: tinygltf writes an empty array in extras as null.
  if (!parts.empty()) record["parts"] = std::move(parts);
  json landmarks = json::array();
  for (const Landmark& landmark : mesh.landmarks) {
    landmarks.push_back({{"name", landmark.name}, {"vertex", landmark.vertex}});
  }
  if (!landmarks.empty()) record["landmarks"] = std::move(landmarks);
  json looks = json::object();  // by material name, for every format (OBJ has its MTL)
  for (const Material& m : mesh.materials) {
    if (m.look != Look::kNone) looks[m.name] = ToString(m.look);
  }
  if (!looks.empty()) record["looks"] = std::move(looks);
  if (with_materials) {
    json materials = json::array();
    for (const Material& m : mesh.materials) {
      materials.push_back({{"name", m.name},
                           {"diffuse", {m.diffuse.x(), m.diffuse.y(), m.diffuse.z()}},
                           {"specular", {m.specular.x(), m.specular.y(), m.specular.z()}},
                           {"shininess", m.shininess},
                           {"opacity", m.opacity}});
    }
    if (!materials.empty()) record["materials"] = std::move(materials);
  }
  return record;
}

json ParseMetadata(std::string_view text, std::string_view source) {
  CheckJsonNesting(text, source);
  json record = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (record.is_discarded() || !record.is_object()) {
    throw Error(std::string(source) + ": facies record: expected a JSON object");
  }
  return record;
}

void ApplyMetadata(const json& record, std::string_view source, Mesh* mesh) {
  const Field root(record, std::string(source) + ": facies record");
  root.Object();
  root.Get("facies", "the record's version number").AsVersion(kMetadataVersion);
  if (root.Has("meters_per_unit")) mesh->meters_per_unit = root.Number("meters_per_unit");
  // An empty list may come back as null (tinygltf writes an empty array in extras as null).
  auto list = [&](const char* key) {
    std::optional<Field> value = root.Find(key);
    return value && !value->IsNull() ? value : std::nullopt;
  };
  static const json kNoRanges = json::array();
  auto ranges = [&](const Field& object, const char* key, int32_t limit) {
    const std::optional<Field> value = object.Find(key);
    return RangesToIndices(value ? *value : Field(kNoRanges, object.source()), limit);
  };
  if (const auto parts = list("parts")) {
    mesh->parts.clear();
    for (const Field& part : parts->Elements()) {
      part.Object();
      Part out;
      out.name = part.String("name");
      out.vertices = ranges(part, "vertices", mesh->NumVertices());
      out.faces = ranges(part, "faces", mesh->NumFaces());
      out.role = ReadRole(part, "role", PartRoleFromString, PartRoleNames);
      out.side = ReadRole(part, "side", SideFromString, SideNames);
      mesh->parts.push_back(std::move(out));
    }
  }
  if (const auto landmarks = list("landmarks")) {
    mesh->landmarks.clear();
    for (const Field& landmark : landmarks->Elements()) {
      landmark.Object("{name, vertex}");
      const std::string name = landmark.String("name");
      mesh->landmarks.push_back({name, Index(landmark.Get("vertex", "a vertex index"))});
    }
  }
  if (const auto materials = list("materials")) {
    mesh->materials.clear();
    for (const Field& m : materials->Elements()) {
      m.Object();
      Material out;
      out.name = m.String("name");
      out.diffuse = m.Get("diffuse", "[r, g, b]").AsVector<3>("[r, g, b]").cast<float>();
      out.specular = m.Get("specular", "[r, g, b]").AsVector<3>("[r, g, b]").cast<float>();
      out.shininess = static_cast<float>(m.Number("shininess"));
      out.opacity = static_cast<float>(m.Number("opacity"));
      mesh->materials.push_back(std::move(out));
    }
  }
  if (const auto looks = list("looks")) {
    for (const auto& [name, look] : looks->Members("an object of material names and looks")) {
      const std::optional<Look> value =
          look.IsString() ? LookFromString(look.json().get_ref<const std::string&>())
                          : std::nullopt;
      if (!value) look.Expected("one of " + LookNames());
      bool found = false;
      for (Material& m : mesh->materials) {
        if (m.name == name) m.look = *value, found = true;
      }
      if (!found) look.Fail("expected the name of one of the mesh's materials");
    }
  }
}

}  // namespace facies::internal
