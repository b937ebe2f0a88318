// Small meshes and helpers shared by the tests.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "facies/core/mesh.h"

namespace facies::test {

// A unit cube of 6 quads (8 vertices) with per-corner UVs (a cross layout with seams), two
// materials, two overlapping parts, two landmarks, one morph target and cm units.
Mesh MakeCube();
// Two triangles sharing an edge plus one isolated triangle, per-vertex UVs, no materials.
Mesh MakeTriangles();

// A fresh, empty folder under the system's temporary folder, removed with the object.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  // Number of entries in the folder (to check that a failure left nothing behind).
  int CountEntries() const;

 private:
  std::filesystem::path path_;
};

// How a mesh's polygon edges are shared: by one face (boundary), by more than two
// (non-manifold), and its Euler characteristic V - E + F.
struct EdgeTopology {
  int euler = 0;
  int boundary_edges = 0;
  int non_manifold_edges = 0;
  std::vector<std::pair<int, int>> boundary;  // the edges in one face only (vertex pairs)
};
EdgeTopology Topology(const Mesh& mesh);

void WriteText(const std::filesystem::path& path, const std::string& text);
std::string ReadBytes(const std::filesystem::path& path);

// The message of the facies::Error that `body` throws, or "" when it throws none.
template <typename Body>
std::string ErrorOf(Body&& body);

}  // namespace facies::test

#include "facies/core/error.h"

template <typename Body>
std::string facies::test::ErrorOf(Body&& body) {
  try {
    body();
  } catch (const facies::Error& e) {
    return e.what();
  }
  return "";
}
