#include "facies/core/io/ply.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_map>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/limits.h"
#include "io/metadata.h"
#include "io/text_lines.h"

namespace facies {
namespace fs = std::filesystem;
namespace {

enum class Format { kAscii, kLittle, kBig };
enum class Type { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct Property {
  std::string name;
  Type type = Type::kFloat32;
  bool is_list = false;
  Type count_type = Type::kUint8;
};

struct Element {
  std::string name;
  int64_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  Format format = Format::kAscii;
  std::vector<Element> elements;
  std::string record;  // facies' own comment, if any
  size_t body = 0;     // byte offset of the data
  int body_line = 0;   // line number where ASCII data starts
};

int SizeOf(Type type) {
  switch (type) {
    case Type::kInt8:
    case Type::kUint8:
      return 1;
    case Type::kInt16:
    case Type::kUint16:
      return 2;
    case Type::kInt32:
    case Type::kUint32:
    case Type::kFloat32:
      return 4;
    case Type::kFloat64:
      return 8;
  }
  return 4;
}

bool ParseType(std::string_view name, Type* type) {
  static const std::pair<const char*, Type> kNames[] = {
      {"char", Type::kInt8},      {"int8", Type::kInt8},       {"uchar", Type::kUint8},
      {"uint8", Type::kUint8},    {"short", Type::kInt16},     {"int16", Type::kInt16},
      {"ushort", Type::kUint16},  {"uint16", Type::kUint16},   {"int", Type::kInt32},
      {"int32", Type::kInt32},    {"uint", Type::kUint32},     {"uint32", Type::kUint32},
      {"float", Type::kFloat32},  {"float32", Type::kFloat32}, {"double", Type::kFloat64},
      {"float64", Type::kFloat64}};
  for (const auto& [text, value] : kNames) {
    if (name == text) {
      *type = value;
      return true;
    }
  }
  return false;
}

std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

Header ParseHeader(std::string_view bytes, std::string_view source) {
  auto fail = [&](int line, const std::string& what) -> void {
    throw Error(std::string(source) + ":" + std::to_string(line) + ": " + what);
  };
  if (!bytes.starts_with("ply\n") && !bytes.starts_with("ply\r\n")) {
    throw Error(std::string(source) + ": not a PLY file (expected 'ply' on the first line)");
  }
  if (bytes.find("\nend_header") == std::string_view::npos) {
    throw Error(std::string(source) + ": the header has no 'end_header' line (truncated?)");
  }
  Header header;
  bool has_format = false, ended = false;
  internal::ForEachLine(bytes, [&](std::string_view line, int number) {
    const std::vector<std::string_view> words = Split(line);
    if (number == 1 || words.empty()) return true;
    const std::string_view keyword = words[0];
    if (keyword == "format") {
      if (words.size() != 3) fail(number, "expected 'format <encoding> 1.0'");
      if (words[1] == "ascii") {
        header.format = Format::kAscii;
      } else if (words[1] == "binary_little_endian") {
        header.format = Format::kLittle;
      } else if (words[1] == "binary_big_endian") {
        header.format = Format::kBig;
      } else {
        fail(number, "unknown encoding '" + Excerpt(words[1]) +
                         "' (expected ascii, binary_little_endian or binary_big_endian)");
      }
      has_format = true;
    } else if (keyword == "comment" || keyword == "obj_info") {
      const std::string_view rest = internal::TrimLeft(line.substr(keyword.size()));
      if (rest.starts_with("facies ")) header.record = rest.substr(7);
    } else if (keyword == "element") {
      int64_t count = -1;
      bool ok = words.size() == 3;
      if (ok) {
        const auto parsed =
            std::from_chars(words[2].data(), words[2].data() + words[2].size(), count);
        ok = parsed.ec == std::errc() && parsed.ptr == words[2].data() + words[2].size() &&
             count >= 0;
      }
      if (!ok) {
        fail(number, "expected 'element <name> <count>', got '" + Excerpt(line) + "'");
      }
      header.elements.push_back({std::string(words[1]), count, {}});
    } else if (keyword == "property") {
      if (header.elements.empty()) fail(number, "a property before any element");
      Property property;
      if (words.size() == 5 && words[1] == "list") {
        property.is_list = true;
        if (!ParseType(words[2], &property.count_type) || !ParseType(words[3], &property.type)) {
          fail(number, "unknown type in '" + Excerpt(line) + "'");
        }
        if (property.count_type == Type::kFloat32 || property.count_type == Type::kFloat64) {
          fail(number, "a list count must be an integer type");
        }
        property.name = words[4];
      } else if (words.size() == 3) {
        if (!ParseType(words[1], &property.type)) {
          fail(number, "unknown type '" + Excerpt(words[1]) + "'");
        }
        property.name = words[2];
      } else {
        fail(number, "expected 'property <type> <name>' or 'property list <type> <type> <name>'");
      }
      header.elements.back().properties.push_back(property);
    } else if (keyword == "end_header") {
      header.body = static_cast<size_t>(line.data() - bytes.data()) + line.size();
      while (header.body < bytes.size() && bytes[header.body] != '\n') ++header.body;
      ++header.body;  // past "\n"
      header.body_line = number + 1;
      ended = true;
      return false;
    } else {
      fail(number, "unknown header line '" + Excerpt(line) + "'");
    }
    return true;
  });
  if (!ended) throw Error(std::string(source) + ": the header has no 'end_header' line");
  if (!has_format) throw Error(std::string(source) + ": the header has no 'format' line");
  header.body = std::min(header.body, bytes.size());
  return header;
}

// Reads values of the body one at a time, in any encoding, never past its end.
class BodyReader {
 public:
  BodyReader(std::string_view bytes, const Header& header, std::string_view source)
      : bytes_(bytes),
        format_(header.format),
        pos_(header.body),
        line_(header.body_line - 1),
        source_(source) {}

  void BeginItem(const std::string& element, int64_t index) {
    element_ = &element;
    index_ = index;
    if (format_ == Format::kAscii) NextLine();
  }
  void EndItem() {
    if (format_ == Format::kAscii && !Rest().empty()) {
      Fail("more values than the header declares");
    }
  }

  double Read(Type type, const std::string& property) {
    property_ = &property;
    return format_ == Format::kAscii ? ReadAscii(type) : ReadBinary(type);
  }

  // Bytes not yet read: a cheap bound on how many values can follow.
  size_t remaining() const {
    return bytes_.size() - pos_ + (format_ == Format::kAscii ? Rest().size() : 0);
  }

  [[noreturn]] void Fail(const std::string& what) const {
    std::string where = std::string(source_);
    if (format_ == Format::kAscii) where += ":" + std::to_string(line_);
    throw Error(where + ": " + *element_ + " " + std::to_string(index_) +
                (property_ ? " (" + *property_ + ")" : std::string()) + ": " + what);
  }

 private:
  std::string_view Rest() const { return internal::TrimLeft(line_text_.substr(line_pos_)); }

  void NextLine() {
    property_ = nullptr;
    do {
      if (pos_ >= bytes_.size()) Fail("the file ends early (truncated?)");
      ++line_;
      size_t end = bytes_.find('\n', pos_);
      if (end == std::string_view::npos) end = bytes_.size();
      line_text_ = bytes_.substr(pos_, end - pos_);
      if (!line_text_.empty() && line_text_.back() == '\r') line_text_.remove_suffix(1);
      pos_ = std::min(end + 1, bytes_.size());
      line_pos_ = 0;
    } while (internal::TrimLeft(line_text_).empty());
  }

  double ReadAscii(Type type) {
    const std::string_view rest = Rest();
    line_pos_ = static_cast<size_t>(rest.data() - line_text_.data());
    if (rest.empty()) Fail("fewer values than the header declares");
    const char* begin = rest.data();
    const char* end = rest.data() + rest.size();
    double value = 0;
    std::from_chars_result result{};
    if (type == Type::kFloat32) {
      float f = 0;
      result = std::from_chars(begin, end, f);
      value = f;
    } else if (type == Type::kFloat64) {
      result = std::from_chars(begin, end, value);
    } else {
      int64_t i = 0;
      result = std::from_chars(begin, end, i);
      value = static_cast<double>(i);
    }
    if (result.ec != std::errc() ||
        (result.ptr != end && *result.ptr != ' ' && *result.ptr != '\t')) {
      const std::string_view word = rest.substr(0, rest.find_first_of(" \t"));
      Fail("expected a number, got '" + Excerpt(word) + "'");
    }
    line_pos_ += static_cast<size_t>(result.ptr - begin);
    return value;
  }

  double ReadBinary(Type type) {
    const int size = SizeOf(type);
    if (pos_ + size > bytes_.size()) Fail("the file ends early (truncated?)");
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + pos_, size);
    pos_ += size;
    if ((format_ == Format::kBig) == (std::endian::native == std::endian::little)) {
      std::reverse(raw, raw + size);
    }
    switch (type) {
      case Type::kInt8:
        return static_cast<double>(std::bit_cast<int8_t>(raw[0]));
      case Type::kUint8:
        return raw[0];
      case Type::kInt16: {
        int16_t v;
        std::memcpy(&v, raw, 2);
        return v;
      }
      case Type::kUint16: {
        uint16_t v;
        std::memcpy(&v, raw, 2);
        return v;
      }
      case Type::kInt32: {
        int32_t v;
        std::memcpy(&v, raw, 4);
        return v;
      }
      case Type::kUint32: {
        uint32_t v;
        std::memcpy(&v, raw, 4);
        return v;
      }
      case Type::kFloat32: {
        float v;
        std::memcpy(&v, raw, 4);
        return v;
      }
      case Type::kFloat64: {
        double v;
        std::memcpy(&v, raw, 8);
        return v;
      }
    }
    return 0;
  }

  std::string_view bytes_;
  Format format_;
  size_t pos_;
  int line_;
  std::string_view source_;
  std::string_view line_text_;
  size_t line_pos_ = 0;
  const std::string* element_ = nullptr;
  const std::string* property_ = nullptr;
  int64_t index_ = 0;
};

int FindProperty(const Element& element, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    for (size_t i = 0; i < element.properties.size(); ++i) {
      if (element.properties[i].name == name) return static_cast<int>(i);
    }
  }
  return -1;
}

int32_t ToIndex(BodyReader& reader, double value) {
  if (!(value >= 0 && value <= std::numeric_limits<int32_t>::max()) || value != std::floor(value)) {
    reader.Fail("expected a vertex index, got " + std::to_string(value));
  }
  return static_cast<int32_t>(value);
}

}  // namespace

Mesh ReadPlyFromString(std::string_view bytes, std::string_view source) {
  if (bytes.empty()) throw Error(std::string(source) + ": the file is empty");
  const Header header = ParseHeader(bytes, source);
  BodyReader reader(bytes, header, source);
  Mesh mesh;
  std::unordered_map<uint64_t, int32_t> uv_rows;  // per-corner UVs, shared when equal
  std::vector<float> uv_values;
  bool has_vertices = false;

  for (const Element& element : header.elements) {
    // Every item takes at least one byte: a count beyond that is a corrupt header, refused
    // before anything is allocated for it.
    if (static_cast<uint64_t>(element.count) > reader.remaining()) {
      throw Error(std::string(source) + ": element '" + element.name + "' declares " +
                  std::to_string(element.count) +
                  " items, more than the file can hold (truncated?)");
    }
    const bool is_vertex = element.name == "vertex";
    const bool is_face = element.name == "face";
    const int x = FindProperty(element, {"x"}), y = FindProperty(element, {"y"}),
              z = FindProperty(element, {"z"});
    const int u = FindProperty(element, {"s", "u", "texture_u", "texture_s"});
    const int v = FindProperty(element, {"t", "v", "texture_v", "texture_t"});
    const int indices = FindProperty(element, {"vertex_indices", "vertex_index"});
    const int texcoord = FindProperty(element, {"texcoord"});
    const int material = FindProperty(element, {"material_index"});
    if ((is_vertex && element.count > limits::kMaxMeshVertices) ||
        (is_face && element.count > limits::kMaxMeshFaces)) {
      throw Error(std::string(source) + ": element '" + element.name + "' declares " +
                  std::to_string(element.count) + " items, more than the " +
                  std::to_string(is_vertex ? limits::kMaxMeshVertices : limits::kMaxMeshFaces) +
                  " facies reads");
    }
    if (is_vertex && has_vertices) {
      throw Error(std::string(source) + ": a second 'vertex' element (expected one)");
    }
    if (is_vertex) {
      if (x < 0 || y < 0 || z < 0) {
        throw Error(std::string(source) + ": element 'vertex' has no x, y and z properties");
      }
      has_vertices = true;
      mesh.positions.resize(element.count, 3);
      if (u >= 0 && v >= 0) mesh.uvs.resize(element.count, 2);
    }
    if (is_face && indices < 0) {
      throw Error(std::string(source) + ": element 'face' has no vertex_indices list");
    }
    if (is_face && texcoord >= 0 && indices > texcoord) {
      throw Error(std::string(source) + ": face texcoord must come after vertex_indices");
    }
    std::vector<double> values;
    for (int64_t item = 0; item < element.count; ++item) {
      reader.BeginItem(element.name, item);
      int32_t face_material = -1;
      for (int p = 0; p < static_cast<int>(element.properties.size()); ++p) {
        const Property& property = element.properties[p];
        values.clear();
        if (property.is_list) {
          const double count = reader.Read(property.count_type, property.name);
          if (count < 0 || count > static_cast<double>(reader.remaining())) {
            reader.Fail("a list of " + std::to_string(static_cast<int64_t>(count)) +
                        " values runs past the end of the file (truncated?)");
          }
          for (int64_t k = 0; k < static_cast<int64_t>(count); ++k) {
            values.push_back(reader.Read(property.type, property.name));
          }
        } else {
          values.push_back(reader.Read(property.type, property.name));
        }
        // A property used as one number must be one: a list there may hold none.
        auto scalar = [&] {
          if (values.size() != 1) {
            reader.Fail("expected one value, got a list of " + std::to_string(values.size()));
          }
          return values[0];
        };
        const bool vertex_scalar = p == x || p == y || p == z || p == u || p == v;
        if (is_vertex && vertex_scalar) {
          const float value = static_cast<float>(scalar());
          if (p == x) mesh.positions(item, 0) = value;
          if (p == y) mesh.positions(item, 1) = value;
          if (p == z) mesh.positions(item, 2) = value;
          if (mesh.uvs.rows() > 0 && p == u) mesh.uvs(item, 0) = value;
          if (mesh.uvs.rows() > 0 && p == v) mesh.uvs(item, 1) = value;
        } else if (is_face && p == indices) {
          if (values.size() < 3) reader.Fail("a face needs at least 3 vertices");
          for (double index : values) mesh.corner_vertices.push_back(ToIndex(reader, index));
          mesh.face_offsets.push_back(static_cast<int32_t>(mesh.corner_vertices.size()));
        } else if (is_face && p == texcoord) {
          const size_t corners =
              mesh.corner_vertices.size() - mesh.face_offsets[mesh.face_offsets.size() - 2];
          if (values.size() != 2 * corners) {
            reader.Fail("texcoord has " + std::to_string(values.size()) + " values, expected " +
                        std::to_string(2 * corners) + " (two per corner)");
          }
          for (size_t k = 0; k < corners; ++k) {
            const float uv[2] = {static_cast<float>(values[2 * k]),
                                 static_cast<float>(values[2 * k + 1])};
            uint64_t key;
            std::memcpy(&key, uv, sizeof(key));
            const auto [it, inserted] =
                uv_rows.emplace(key, static_cast<int32_t>(uv_values.size() / 2));
            if (inserted) uv_values.insert(uv_values.end(), uv, uv + 2);
            mesh.corner_uvs.push_back(it->second);
          }
        } else if (is_face && p == material) {
          const double m = scalar();
          if (!(m >= -1 && m <= std::numeric_limits<int32_t>::max()) || m != std::floor(m))
            reader.Fail("expected a material index, got " + FormatNumber(m));
          face_material = static_cast<int32_t>(m);
        }
      }
      reader.EndItem();
      if (is_face && material >= 0) mesh.face_materials.push_back(face_material);
    }
  }
  if (!has_vertices) throw Error(std::string(source) + ": no 'vertex' element");
  if (!uv_values.empty()) {
    mesh.uvs = Eigen::Map<const Uvs>(uv_values.data(), uv_values.size() / 2, 2);
  }
  if (!header.record.empty()) {
    internal::ApplyMetadata(internal::ParseMetadata(header.record, source), source, &mesh);
  }
  mesh.Validate(source);
  return mesh;
}

Mesh ReadPly(const fs::path& path) {
  return ReadPlyFromString(ReadFileToString(path), path.string());
}

namespace {

template <typename T>
void AppendBinary(std::string* out, T value) {
  static_assert(std::endian::native == std::endian::little,
                "facies writes PLY on little-endian hosts");
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  out->append(raw, sizeof(T));
}

template <typename T>
void AppendAscii(std::string* out, T value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr);
}

}  // namespace

std::vector<std::string> WritePly(const Mesh& mesh, const fs::path& path, PlyEncoding encoding) {
  mesh.Validate(path.string());
  std::vector<std::string> notes;
  if (!mesh.morph_targets.empty()) {
    notes.push_back("PLY has no morph targets: " + std::to_string(mesh.morph_targets.size()) +
                    " were not written (use .glb to keep them)");
  }
  const bool ascii = encoding == PlyEncoding::kAscii;
  const UvLayout layout = mesh.uv_layout();
  int max_face = 0;
  for (int f = 0; f < mesh.NumFaces(); ++f) max_face = std::max(max_face, mesh.FaceSize(f));
  // The corner count of a texcoord list is twice the face's.
  const bool wide = 2 * max_face > 255;
  std::string out = "ply\nformat ";
  out += ascii ? "ascii 1.0\n" : "binary_little_endian 1.0\n";
  out += "comment written by facies\n";
  out += "comment facies " + internal::MetadataToJson(mesh, true).dump() + "\n";
  out += "element vertex " + std::to_string(mesh.NumVertices()) + "\n";
  out += "property float x\nproperty float y\nproperty float z\n";
  if (layout == UvLayout::kPerVertex) out += "property float s\nproperty float t\n";
  out += "element face " + std::to_string(mesh.NumFaces()) + "\n";
  const std::string count_type = wide ? "uint" : "uchar";
  out += "property list " + count_type + " int vertex_indices\n";
  if (layout == UvLayout::kPerCorner) out += "property list " + count_type + " float texcoord\n";
  if (!mesh.face_materials.empty()) out += "property int material_index\n";
  out += "end_header\n";

  auto put_float = [&](float value, char separator) {
    if (ascii) {
      AppendAscii(&out, value);
      out += separator;
    } else {
      AppendBinary(&out, value);
    }
  };
  auto put_int = [&](int32_t value, char separator) {
    if (ascii) {
      AppendAscii(&out, value);
      out += separator;
    } else {
      AppendBinary(&out, value);
    }
  };
  auto put_count = [&](int value) {
    if (ascii) {
      AppendAscii(&out, value);
      out += ' ';
    } else if (wide) {
      AppendBinary(&out, static_cast<uint32_t>(value));
    } else {
      AppendBinary(&out, static_cast<uint8_t>(value));
    }
  };
  for (int v = 0; v < mesh.NumVertices(); ++v) {
    const bool last = layout != UvLayout::kPerVertex;
    put_float(mesh.positions(v, 0), ' ');
    put_float(mesh.positions(v, 1), ' ');
    put_float(mesh.positions(v, 2), last ? '\n' : ' ');
    if (!last) {
      put_float(mesh.uvs(v, 0), ' ');
      put_float(mesh.uvs(v, 1), '\n');
    }
  }
  for (int f = 0; f < mesh.NumFaces(); ++f) {
    const int size = mesh.FaceSize(f);
    const bool more = layout == UvLayout::kPerCorner || !mesh.face_materials.empty();
    put_count(size);
    for (int c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) {
      const bool last_value = c + 1 == mesh.face_offsets[f + 1] && !more;
      put_int(mesh.corner_vertices[c], last_value ? '\n' : ' ');
    }
    if (layout == UvLayout::kPerCorner) {
      put_count(2 * size);
      for (int c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) {
        const bool last_value = c + 1 == mesh.face_offsets[f + 1] && mesh.face_materials.empty();
        put_float(mesh.uvs(mesh.corner_uvs[c], 0), ' ');
        put_float(mesh.uvs(mesh.corner_uvs[c], 1), last_value ? '\n' : ' ');
      }
    }
    if (!mesh.face_materials.empty()) put_int(mesh.face_materials[f], '\n');
  }
  WriteFileAtomically(path, out);
  return notes;
}

}  // namespace facies
