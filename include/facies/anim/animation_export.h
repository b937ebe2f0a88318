// Turning a sampled timeline into what engines and DCC tools play: glTF morph-target
// animations (the rig's shapes or ARKit's 52), baked per-frame shapes, and point caches.
#pragma once

#include <array>
#include <filesystem>
#include <vector>

#include "facies/anim/key_states.h"
#include "facies/anim/timeline_sampler.h"
#include "facies/core/io/gltf.h"
#include "facies/rig/blendshapes.h"

namespace facies {

// The head with a morph target per rig parameter the animation moves (of BlendshapeSet::
// kParams) and an animation of their weights (LINEAR, one key per frame): weight = value /
// max (or value / min for the "_min" targets). Exact for the muscles in independent mode, which are
// linear in their contraction; the jaw's, lids' and eyes' rotations become straight-line blends.
// Key states, when given, become targets "state_<i>" (state - rest) weighted by their blend.
GltfScene MakeParamsAnimation(const Rig& rig, const TimelineSampler& sampler, double fps,
                              const KeyStates* states = nullptr);
// The head with ARKit's 52 targets, animated by a timeline of "arkit:" tracks (as read from a
// Live Link CSV). Throws facies::Error naming the first track that is not an ARKit shape.
GltfScene MakeArkitAnimation(const Rig& rig, const Timeline& timeline, double fps);
// Exact shapes: one morph target per frame (posed - rest) and a STEP animation that shows
// each in turn. Costs up to #frames x #glTF vertices x 12 bytes (each frame is sparse where
// that is smaller; docs/formats.md).
GltfScene MakeBakedAnimation(const Rig& rig, const TimelineSampler& sampler, double fps,
                             const KeyStates* states = nullptr);

// Drops the morph targets that no animation of the scene moves (every weight and tangent 0),
// with their weight columns; an animation left with no target is dropped too. Returns how
// many were dropped. A target whose weight stays 0 still costs the vertices it moves in the
// file, so this is what `--targets used` saves.
int KeepMovedTargets(GltfScene* scene);

// The posed positions at t: the key states' blend (the rest mesh without them) plus the rig's
// deformation. `params` and `positions` are scratch reused across calls.
void PoseAt(const Rig& rig, const TimelineSampler& sampler, const KeyStates* states, double t,
            RigParams* params, Positions* positions);

// The ARKit weights of each frame from a timeline of "arkit:" tracks, in ARKit's order.
std::vector<std::array<float, 52>> SampleArkitWeights(const Timeline& timeline, double fps);

// Blender's point cache (PC2): "POINTCACHE2\0", version 1, #points, start frame, sample rate,
// #samples, then #samples x #points x 3 float32 (little-endian), written atomically. The
// points are the mesh's vertices in order, so the cache plays on the same head's OBJ.
void WritePointCache(const std::vector<Positions>& frames, double fps,
                     const std::filesystem::path& path);
// Reads one back (for tests and tools); throws facies::Error for a bad or truncated file.
std::vector<Positions> ReadPointCache(const std::filesystem::path& path, double* fps = nullptr);

}  // namespace facies
