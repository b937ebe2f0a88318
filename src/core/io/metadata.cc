#include "io/metadata.h"

#include "facies/core/error.h"
#include "facies/core/json_text.h"
#include "facies/core/limits.h"

namespace facies::internal {
namespace {

using nlohmann::json;

// Reads record fields with errors that name the field.
class FieldReader {
 public:
  explicit FieldReader(std::string_view source) : source_(source) {}

  [[noreturn]] void Fail(std::string_view field, std::string_view expected) const {
    throw Error(std::string(source_) + ": facies record: " + std::string(field) + ": expected " +
                std::string(expected));
  }
  const json& Array(const json& value, std::string_view field) const {
    if (!value.is_array()) Fail(field, "an array");
    return value;
  }
  std::string String(const json& object, const char* key, std::string_view field) const {
    const auto it = object.find(key);
    if (it == object.end() || !it->is_string()) Fail(std::string(field) + "." + key, "a string");
    return it->get<std::string>();
  }
  double Number(const json& value, std::string_view field) const {
    if (!value.is_number()) Fail(field, "a number");
    return value.get<double>();
  }
  int32_t Index(const json& value, std::string_view field) const {
    if (!value.is_number_integer() || value.get<int64_t>() < 0 ||
        value.get<int64_t>() > INT32_MAX) {
      Fail(field, "a non-negative integer index");
    }
    return static_cast<int32_t>(value.get<int64_t>());
  }
  Vec3f Color(const json& value, std::string_view field) const {
    if (!value.is_array() || value.size() != 3) Fail(field, "an array of 3 numbers");
    return Vec3f(static_cast<float>(Number(value[0], field)),
                 static_cast<float>(Number(value[1], field)),
                 static_cast<float>(Number(value[2], field)));
  }

 private:
  std::string_view source_;
};

// An optional name from one of the roles' vocabularies (core/roles.h): absent is kNone, which
// model/ict_head.h's AssignIctRoles fills from the kit's names.
template <typename Enum>
Enum ReadRole(const FieldReader& reader, const json& object, const char* key,
              std::string_view field, std::optional<Enum> (*from_string)(std::string_view),
              std::string (*names)()) {
  const auto it = object.find(key);
  if (it == object.end()) return Enum{};
  const std::string where = std::string(field) + "." + key;
  const std::optional<Enum> value =
      it->is_string() ? from_string(it->get<std::string>()) : std::nullopt;
  if (!value) reader.Fail(where, "one of " + names());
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

std::vector<int32_t> RangesToIndices(const json& ranges, std::string_view source,
                                     std::string_view field, int32_t limit) {
  FieldReader reader(source);
  std::vector<int32_t> indices;
  reader.Array(ranges, field);
  for (const json& range : ranges) {
    if (!range.is_array() || range.size() != 2) reader.Fail(field, "[first, last] pairs");
    const int32_t first = reader.Index(range[0], field), last = reader.Index(range[1], field);
    if (last < first || (!indices.empty() && first <= indices.back())) {
      reader.Fail(field, "ascending, non-overlapping [first, last] pairs");
    }
    if (last >= limit) reader.Fail(field, "indices below " + std::to_string(limit));
    for (int32_t i = first; i <= last; ++i) indices.push_back(i);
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
  FieldReader reader(source);
  const auto version = record.find("facies");
  if (version == record.end() || !version->is_number_integer()) {
    reader.Fail("facies", "the record's version number");
  }
  if (version->get<int>() > kMetadataVersion) {
    throw Error(std::string(source) + ": facies record version " +
                std::to_string(version->get<int>()) + " is newer than this facies reads (" +
                std::to_string(kMetadataVersion) + ")");
  }
  if (const auto units = record.find("meters_per_unit"); units != record.end()) {
    mesh->meters_per_unit = reader.Number(*units, "meters_per_unit");
  }
  if (const auto parts = record.find("parts"); parts != record.end() && !parts->is_null()) {
    mesh->parts.clear();
    reader.Array(*parts, "parts");
    for (size_t i = 0; i < parts->size(); ++i) {
      const json& part = (*parts)[i];
      const std::string field = "parts[" + std::to_string(i) + "]";
      if (!part.is_object()) reader.Fail(field, "an object");
      Part out;
      out.name = reader.String(part, "name", field);
      out.vertices = RangesToIndices(part.value("vertices", json::array()), source,
                                     field + ".vertices", mesh->NumVertices());
      out.faces = RangesToIndices(part.value("faces", json::array()), source, field + ".faces",
                                  mesh->NumFaces());
      out.role = ReadRole(reader, part, "role", field, PartRoleFromString, PartRoleNames);
      out.side = ReadRole(reader, part, "side", field, SideFromString, SideNames);
      mesh->parts.push_back(std::move(out));
    }
  }
  if (const auto landmarks = record.find("landmarks");
      landmarks != record.end() && !landmarks->is_null()) {
    mesh->landmarks.clear();
    reader.Array(*landmarks, "landmarks");
    for (size_t i = 0; i < landmarks->size(); ++i) {
      const json& landmark = (*landmarks)[i];
      const std::string field = "landmarks[" + std::to_string(i) + "]";
      if (!landmark.is_object() || !landmark.contains("vertex"))
        reader.Fail(field, "{name, vertex}");
      mesh->landmarks.push_back({reader.String(landmark, "name", field),
                                 reader.Index(landmark["vertex"], field + ".vertex")});
    }
  }
  if (const auto materials = record.find("materials");
      materials != record.end() && !materials->is_null()) {
    mesh->materials.clear();
    reader.Array(*materials, "materials");
    for (size_t i = 0; i < materials->size(); ++i) {
      const json& m = (*materials)[i];
      const std::string field = "materials[" + std::to_string(i) + "]";
      if (!m.is_object()) reader.Fail(field, "an object");
      Material out;
      out.name = reader.String(m, "name", field);
      out.diffuse = reader.Color(m.value("diffuse", json()), field + ".diffuse");
      out.specular = reader.Color(m.value("specular", json()), field + ".specular");
      out.shininess =
          static_cast<float>(reader.Number(m.value("shininess", json()), field + ".shininess"));
      out.opacity =
          static_cast<float>(reader.Number(m.value("opacity", json()), field + ".opacity"));
      mesh->materials.push_back(std::move(out));
    }
  }
  if (const auto looks = record.find("looks"); looks != record.end() && !looks->is_null()) {
    if (!looks->is_object()) reader.Fail("looks", "an object of material names and looks");
    for (const auto& [name, look] : looks->items()) {
      const std::string field = "looks." + Excerpt(name);
      const std::optional<Look> value =
          look.is_string() ? LookFromString(look.get<std::string>()) : std::nullopt;
      if (!value) reader.Fail(field, "one of " + LookNames());
      bool found = false;
      for (Material& m : mesh->materials) {
        if (m.name == name) m.look = *value, found = true;
      }
      if (!found) reader.Fail(field, "the name of one of the mesh's materials");
    }
  }
}

}  // namespace facies::internal
