// Sampling a timeline against a rig: each track resolved once to the rig parameters it moves,
// then evaluated per frame without allocating.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "facies/anim/timeline.h"
#include "facies/rig/rig.h"

namespace facies {

// What a sampler samples into: named values with ranges, and how a track name maps onto them.
struct ParamSpace {
  std::vector<RigParam> params;
  // (parameter index, weight at value 1) for a track name; throws facies::Error when unknown.
  std::function<std::vector<std::pair<int, float>>(std::string_view)> resolve;
  std::vector<std::pair<std::string, std::vector<std::string>>> groups;

  // A rig's parameters; tracks may name parameters, action units, emotions, ARKit shapes.
  // `resolve` refers to `rig`: the rig must outlive the space (a TimelineSampler resolves only
  // while it is constructed, so it does not need the rig afterwards).
  static ParamSpace ForRig(const Rig& rig);
  // ARKit's 52 weights in ARKit's order; tracks must be "arkit:<name>".
  static ParamSpace Arkit();
};

// Keeps its own copy of the timeline (it may be copied and moved freely; the timeline and the
// rig it was given need not outlive it).
class TimelineSampler {
 public:
  // Resolves every track name. Throws facies::Error naming the layer and track (with close
  // matches) when a name is unknown, or the layer when a group is.
  TimelineSampler(const Timeline& timeline, const Rig& rig);
  TimelineSampler(const Timeline& timeline, ParamSpace space);

  // The values at time t (seconds), clamped to each parameter's range. `params` is resized
  // once; later calls allocate nothing. Not thread-safe (it keeps scratch buffers).
  void Sample(double t, RigParams* params) const;
  // Frames at `fps` from 0 to the duration, inclusive of both ends.
  std::vector<RigParams> SampleFrames(double fps) const;
  int NumFrames(double fps) const;

  const Timeline& timeline() const { return timeline_; }
  const ParamSpace& space() const { return space_; }

 private:
  // Indices into timeline_ rather than pointers, so that a copy samples its own timeline.
  struct ResolvedTrack {
    size_t track;                               // in its layer's tracks
    std::vector<std::pair<int, float>> params;  // (rig parameter, weight at value 1)
    mutable size_t segment = 0;                 // where the last sample's key was found
  };
  struct ResolvedLayer {
    size_t layer;  // in timeline_.layers
    std::vector<ResolvedTrack> tracks;
    std::vector<uint8_t> allowed;       // per rig parameter: in the layer's groups
    std::vector<int> touched;           // parameters its tracks move (and that are allowed)
    mutable size_t weight_segment = 0;  // the weight keys' last segment
  };
  Timeline timeline_;
  ParamSpace space_;
  std::vector<ResolvedLayer> layers_;
  mutable std::vector<float> scratch_;
};

}  // namespace facies
