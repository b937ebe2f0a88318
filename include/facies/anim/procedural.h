// Procedural life: blinks and gaze saccades, seeded so that every run gives the same motion.
#pragma once

#include <cstdint>
#include <vector>

#include "facies/anim/track.h"

namespace facies {

// Spontaneous blinks: people blink about 15-20 times a minute (Bentivoglio et al., "Analysis
// of blink rate patterns in normal subjects", Movement Disorders 1997), at irregular
// intervals: here a minimum gap plus an exponential wait (a shifted exponential with the
// given mean). Each blink closes in 70 ms, stays shut 40 ms and reopens in 190 ms.
struct BlinkOptions {
  uint64_t seed = 1;
  double mean_interval = 3.5;  // seconds between blinks, on average
  double min_interval = 1.0;   // never sooner than this after the previous one
  float intensity = 1.0f;
};
// An "au:45" track (blink) over [0, duration].
Track MakeBlinkTrack(double duration, const BlinkOptions& options);

// Small gaze shifts: both eyes jump to a new target (within +-amplitude of the rig's eye
// range) every so often, in 40 ms, and hold.
struct SaccadeOptions {
  uint64_t seed = 2;
  double mean_interval = 1.5;
  float amplitude = 0.15f;
};
// eye_yaw_left, eye_yaw_right, eye_pitch_left, eye_pitch_right tracks over [0, duration].
std::vector<Track> MakeSaccadeTracks(double duration, const SaccadeOptions& options);

// A slow idle sway of the head: for each of head_yaw, head_pitch and head_roll, a sum of three
// sinusoids of 0.05-0.3 Hz with seeded phases, up to `amplitude` of the rig's range, sampled
// into cubic keys every 0.25 s.
struct IdleOptions {
  uint64_t seed = 3;
  float amplitude = 0.08f;
};
std::vector<Track> MakeIdleHeadTracks(double duration, const IdleOptions& options);

}  // namespace facies
