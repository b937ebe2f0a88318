// Connectivity of a polygon mesh: vertex -> faces, vertex -> vertices, edges, components.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "facies/core/mesh.h"

namespace facies {

// A compressed-row list of lists: the entries of item i are
// indices[offsets[i] .. offsets[i + 1]), sorted ascending.
struct Adjacency {
  std::vector<int32_t> offsets;  // #items + 1
  std::vector<int32_t> indices;

  int NumItems() const { return static_cast<int>(offsets.size()) - 1; }
  std::span<const int32_t> operator[](int item) const {
    return {indices.data() + offsets[item], indices.data() + offsets[item + 1]};
  }
};

// The faces around each vertex.
Adjacency VertexFaces(const Mesh& mesh);
// The vertices joined to each vertex by a polygon edge (not by a triangulation diagonal).
Adjacency VertexNeighbors(const Mesh& mesh);
// Each undirected polygon edge once, as (smaller, larger) vertex index, sorted.
std::vector<std::pair<int32_t, int32_t>> EdgeList(const Mesh& mesh);

// Connected components over shared vertices. `component_of_vertex` gets #V labels numbered
// 0.. in order of each component's lowest vertex; vertices in no face are components of
// their own. Returns the number of components.
int ConnectedComponents(const Mesh& mesh, std::vector<int32_t>* component_of_vertex);

}  // namespace facies
