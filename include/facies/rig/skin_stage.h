// The place after a rig's geometric stages where a producer refines the posed skin: tissue
// physics (Y. Lee, D. Terzopoulos, K. Waters, "Realistic Modeling for Facial Animation",
// SIGGRAPH 1995: a layered spring mesh under muscle forces with volume and skull constraints)
// takes the positions the muscles, jaw, lids, eyes and head left and returns them moved.
//
// Ordering: Rig::Deform runs every geometric stage over every vertex (muscles, direct
// parameters, tongue, jaw, lids and eyes, head), then the rig's skin stages in the order they
// were added (Rig::AddSkinStage), each on what the one before left.
// Threading: Apply runs on the thread that called Deform, after the geometric stages' ranges
// have all finished, and gets Deform's pool (or null) to split its own work over. One Deform
// never calls a stage twice at once; but Deform is const and copies of a rig share their
// stages, so a stage with state (a simulation that steps from frame to frame) wants its frames
// from one thread, in order, and says so.
// Lifetime: the rig holds its stages by shared_ptr; a stage must not hold the rig (a cycle) and
// takes the rig it serves as Apply's argument instead.
#pragma once

#include "facies/core/thread_pool.h"
#include "facies/core/types.h"
#include "facies/rig/rig_params.h"

namespace facies {

class Rig;

class SkinStage {
 public:
  virtual ~SkinStage() = default;
  // Refines `positions` (#V by 3, mesh units) in place: the posed skin of `params` on `rig`
  // (whose rest mesh, rest normals and regions it may read). It must keep the size and, to keep
  // Deform's promise, allocate nothing once warmed up. It may throw facies::Error, which
  // Deform passes on.
  virtual void Apply(const Rig& rig, const RigParams& params, Positions* positions,
                     ThreadPool* pool) = 0;
  // Between BeginSequence(fps) and EndSequence() the calls to Apply are the frames of one
  // sequence, 1 / fps apart and in order (a simulation steps in time); outside, each Apply is
  // a pose of its own (a simulation solves for its rest under the pose). Rig::BeginSequence
  // calls these on every stage (SkinSequence in rig.h brackets a sequence).
  virtual void BeginSequence(double /*fps*/) {}
  virtual void EndSequence() {}
};

}  // namespace facies
