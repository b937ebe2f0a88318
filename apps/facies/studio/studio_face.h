// The face the studio page draws and poses: the rig, its mesh as triangles grouped by material,
// and the deformations the page asks for (positions as little-endian Float32, the layout
// WebGL buffers take). Poses go through Rig::Deform only; nothing of the rig is redone here.
#pragma once

#include <mutex>
#include <nlohmann/json.hpp>
#include <string>

#include "facies/core/thread_pool.h"
#include "facies/rig/rig.h"

namespace facies::studio {

class StudioFace {
 public:
  explicit StudioFace(Rig rig);

  const Rig& rig() const { return rig_; }
  // The page's description of the rig and mesh: parameters (name, min, max, group), the
  // groups (the rig file's, then the stages'), action units, emotions, ARKit names, visemes,
  // the mesh's materials (sRGB colour, alpha), triangle groups, landmarks (name, vertex), vertex
  // and index counts.
  nlohmann::json Info() const;
  // The triangles (quads and polygons fanned; those the renderer cuts left out), sorted by
  // material: Uint32 vertex indices.
  const std::string& Indices() const { return indices_; }
  // The renderer's colours (render/vertex_paint.h), #V * 3 Uint8 sRGB.
  const std::string& Colors() const { return colors_; }
  // The rest positions, #V * 3 Float32.
  std::string RestPositions() const;
  // The muscles at rest as line segments: [{name, segments: [x0, y0, z0, x1, y1, z1, ...]}].
  nlohmann::json Muscles() const;

  // Rig parameters from the page's expression: {"params": {name: value}, "aus": {"12": 0.5,
  // "L12": ...}, "emotions": {name: intensity}, "arkit": {name: weight}}, added up and
  // clamped (ExpressionBuilder). Throws facies::Error naming the unknown name.
  RigParams Expression(const nlohmann::json& request) const;
  // All values as Float32, in params() order (the binary form of a pose); throws facies::Error
  // when the count is wrong or a value is not finite. Values are clamped to their ranges.
  RigParams FromBinary(const std::string& bytes) const;
  // The posed positions as Float32 bytes; *ms is the time Deform took.
  std::string Deform(const RigParams& params, double* ms) const;
  // The page's morph targets, for posing on the client: per parameter, the displacement at its
  // max and (when its min is below 0) at its min, sparse: for each parameter in order, twice
  // (max, then min): uint32 count, count uint32 vertex indices, count * 3 Float32 offsets.
  // Computed once, on first use (each a Deform). A linear stand-in for the rig: the jaw's turn,
  // the lids and the sequential muscles are not linear, so it is measured against the server.
  const std::string& MorphTargets() const;

 private:
  Rig rig_;
  std::string indices_;
  std::string colors_;
  nlohmann::json mesh_info_;
  mutable std::mutex mutex_;  // one Deform at a time on the pool
  mutable ThreadPool pool_;
  mutable std::string morphs_;
};

}  // namespace facies::studio
