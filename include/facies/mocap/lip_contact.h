// Lips that touch in a take touch on every head it drives. A solve from noisy markers leaves
// closed lips a fraction of a millimetre apart, and the same parameters on another face need
// not close its lips at all (its lips are shaped differently), so that a bilabial would show
// light between the lips. Where the lips touch, they are sealed: the parameters move as little
// as possible (the solve's own prior, in face motion) until the inner lips' gap is at most
// their rest gap.
#pragma once

#include <array>
#include <memory>

#include "facies/anim/timeline.h"
#include "facies/rig/rig.h"

namespace facies {

// The mean vertical gap of the three inner-lip landmark pairs (61-67, 62-66, 63-65) of a
// rig's head with the head's turn left out, mm (positive: open).
class LipGap {
 public:
  // Needs the 68 landmarks (Multi-PIE order); throws facies::Error otherwise. Keeps a
  // reference to the rig.
  explicit LipGap(const Rig& rig);
  ~LipGap();
  // Not thread-safe (the solver keeps scratch).
  double Mm(const RigParams& params) const;
  double rest_mm() const { return rest_mm_; }
  // Moves `params` as little as possible so that each pair's gap is at most `fraction` of its
  // rest gap (1: touching as at rest; less: pressed).
  void Seal(RigParams* params, double fraction = 1.0) const;

 private:
  const Rig& rig_;
  // The six inner-lip points on a rig restricted to them (marker_solver.h), built once.
  std::unique_ptr<class PointSolver> solver_;
  double mm_per_unit_ = 10.0;
  double rest_mm_ = 0.0;
};

// The timeline sampled at `fps` on `source`, with the lips sealed on `target` (it may be the
// same rig) at every frame where they touch on `source` (a gap within `tolerance_mm` of its
// rest gap): as pressed as on the source, relative to each head's rest gap (a source gap of
// 80% of its rest is 80% of the target's). Tracks of the target's parameters, a key per frame.
Timeline KeepLipContacts(const Timeline& timeline, double fps, const Rig& source, const Rig& target,
                         double tolerance_mm = 0.5);

}  // namespace facies
