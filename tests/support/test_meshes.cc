#include "support/test_meshes.h"

#include <stdlib.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace facies::test {
namespace fs = std::filesystem;

Mesh MakeCube() {
  Mesh mesh;
  mesh.positions.resize(8, 3);
  for (int v = 0; v < 8; ++v) {
    mesh.positions.row(v) << ((v & 1) ? 0.5f : -0.5f), ((v & 2) ? 0.5f : -0.5f),
        ((v & 4) ? 0.5f : -0.5f);
  }
  // Outward-facing quads (counter-clockwise seen from outside).
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  mesh.uvs.resize(14, 2);
  for (int t = 0; t < 14; ++t) mesh.uvs.row(t) << 0.1f * t, 1.0f - 0.07f * t;
  // Values whose glTF flip (1 - v) loses bits, so the exact-UV attribute is exercised.
  mesh.uvs.row(13) << 1e-9f, 0.3f;
  mesh.uvs.row(12) << 0.25f, 1e-9f;
  int uv = 0;
  for (const auto& face : faces) {
    mesh.AddFace({face[0], face[1], face[2], face[3]});
    for (int k = 0; k < 4; ++k) mesh.corner_uvs.push_back((uv + k) % 14);
    uv += 2;
  }
  mesh.materials = {{"red", Vec3f(0.8f, 0.1f, 0.1f), Vec3f(0.5f, 0.5f, 0.5f), 32.0f, 1.0f, ""},
                    {"glass", Vec3f(0.2f, 0.3f, 0.9f), Vec3f(1, 1, 1), 96.0f, 0.25f, ""}};
  mesh.face_materials = {0, 0, 1, 1, 0, 0};
  mesh.parts = {{"bottom_half", {0, 1, 2, 3}, {0}},
                {"sides", {0, 1, 2, 3, 4, 5, 6, 7}, {2, 3, 4, 5}}};
  mesh.landmarks = {{"corner_min", 0}, {"corner_max", 7}};
  MorphTarget grow{"grow", Positions::Zero(8, 3)};
  for (int v = 0; v < 8; ++v) grow.deltas.row(v) = 0.125f * mesh.positions.row(v);
  mesh.morph_targets.push_back(grow);
  mesh.meters_per_unit = 0.01;
  return mesh;
}

Mesh MakeTriangles() {
  Mesh mesh;
  mesh.positions.resize(7, 3);
  mesh.positions << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 5, 5, 5, 6, 5, 5, 5, 6, 5;
  mesh.AddFace({0, 1, 2});
  mesh.AddFace({1, 3, 2});
  mesh.AddFace({4, 5, 6});
  mesh.uvs.resize(7, 2);
  for (int v = 0; v < 7; ++v) mesh.uvs.row(v) << 0.125f * v, 0.5f;
  return mesh;
}

TempDir::TempDir() {
  std::string pattern = (fs::temp_directory_path() / "facies_test_XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  path_ = pattern;
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

int TempDir::CountEntries() const {
  int count = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(path_)) ++count;
  return count;
}

EdgeTopology Topology(const Mesh& mesh) {
  std::map<std::pair<int, int>, int> edges;
  for (int f = 0; f < mesh.NumFaces(); ++f) {
    const auto face = mesh.Face(f);
    for (size_t k = 0; k < face.size(); ++k) {
      const int a = face[k], b = face[(k + 1) % face.size()];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  }
  EdgeTopology t;
  for (const auto& [edge, count] : edges) {
    t.boundary_edges += count == 1;
    if (count == 1) t.boundary.push_back(edge);
    t.non_manifold_edges += count > 2;
  }
  t.euler = mesh.NumVertices() - static_cast<int>(edges.size()) + mesh.NumFaces();
  return t;
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

}  // namespace facies::test
