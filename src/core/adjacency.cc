#include "facies/core/adjacency.h"

#include <algorithm>
#include <numeric>

namespace facies {
namespace {

// Builds a compressed-row list from (item, entry) pairs; entries are sorted and unique.
Adjacency FromPairs(int num_items, std::vector<std::pair<int32_t, int32_t>> pairs) {
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  Adjacency adjacency;
  adjacency.offsets.assign(num_items + 1, 0);
  adjacency.indices.reserve(pairs.size());
  for (const auto& [item, entry] : pairs) {
    ++adjacency.offsets[item + 1];
    adjacency.indices.push_back(entry);
  }
  std::partial_sum(adjacency.offsets.begin(), adjacency.offsets.end(), adjacency.offsets.begin());
  return adjacency;
}

}  // namespace

Adjacency VertexFaces(const Mesh& mesh) {
  std::vector<std::pair<int32_t, int32_t>> pairs;
  pairs.reserve(mesh.corner_vertices.size());
  for (int f = 0; f < mesh.NumFaces(); ++f) {
    for (int32_t v : mesh.Face(f)) pairs.emplace_back(v, f);
  }
  return FromPairs(mesh.NumVertices(), std::move(pairs));
}

Adjacency VertexNeighbors(const Mesh& mesh) {
  std::vector<std::pair<int32_t, int32_t>> pairs;
  pairs.reserve(2 * mesh.corner_vertices.size());
  for (const auto& [a, b] : EdgeList(mesh)) {
    pairs.emplace_back(a, b);
    pairs.emplace_back(b, a);
  }
  return FromPairs(mesh.NumVertices(), std::move(pairs));
}

std::vector<std::pair<int32_t, int32_t>> EdgeList(const Mesh& mesh) {
  std::vector<std::pair<int32_t, int32_t>> edges;
  edges.reserve(mesh.corner_vertices.size());
  for (int f = 0; f < mesh.NumFaces(); ++f) {
    const auto face = mesh.Face(f);
    for (size_t i = 0; i < face.size(); ++i) {
      const int32_t a = face[i], b = face[(i + 1) % face.size()];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

int ConnectedComponents(const Mesh& mesh, std::vector<int32_t>* component_of_vertex) {
  // Union-find with path halving; each root is kept at the component's lowest vertex.
  std::vector<int32_t> parent(mesh.NumVertices());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&parent](int32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (int f = 0; f < mesh.NumFaces(); ++f) {
    const auto face = mesh.Face(f);
    for (size_t i = 1; i < face.size(); ++i) {
      const int32_t a = find(face[0]), b = find(face[i]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  component_of_vertex->assign(mesh.NumVertices(), -1);
  int count = 0;
  for (int v = 0; v < mesh.NumVertices(); ++v) {
    const int32_t root = find(v);
    if ((*component_of_vertex)[root] < 0) (*component_of_vertex)[root] = count++;
    (*component_of_vertex)[v] = (*component_of_vertex)[root];
  }
  return count;
}

}  // namespace facies
