// The facies record: what OBJ and PLY have no place for (parts, landmarks, units and, for PLY,
// materials), kept as one line of compact JSON in a comment of the file. GLB keeps the same
// record in mesh.extras. Documented in docs/formats.md.
#pragma once

#include <nlohmann/json.hpp>
#include <string_view>

#include "facies/core/mesh.h"
#include "facies_internal/json_fields.h"

namespace facies::internal {

inline constexpr int kMetadataVersion = 1;

// Sorted, unique indices as inclusive [first, last] runs, and back.
nlohmann::json IndicesToRanges(const std::vector<int32_t>& indices);
// Indices must lie below `limit`; errors name the file and field of `ranges`.
std::vector<int32_t> RangesToIndices(const Field& ranges, int32_t limit);

nlohmann::json MetadataToJson(const Mesh& mesh, bool with_materials);
// Sets mesh's parts, landmarks, units (and materials when the record has them); call it once
// the mesh has its vertices and faces, which bound the indices. Throws
// facies::Error "<source>: facies record: <field>: <what was expected>".
void ApplyMetadata(const nlohmann::json& record, std::string_view source, Mesh* mesh);
// Parses the JSON text of a record; same errors.
nlohmann::json ParseMetadata(std::string_view text, std::string_view source);

}  // namespace facies::internal
