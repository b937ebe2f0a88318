// Mono audio as float samples: what speech synthesis makes, what recordings are read into, what
// an animation carries as its sound and what the video writer muxes. Plain data, so that every
// module can hold a sound; reading and writing sound files is the speech module's
// (speech/audio.h, libsndfile).
#pragma once

#include <vector>

namespace facies {

struct Audio {
  std::vector<float> samples;  // mono, nominally in [-1, 1]
  int sample_rate = 22050;     // Hz
  double Duration() const {
    return sample_rate > 0 ? static_cast<double>(samples.size()) / sample_rate : 0.0;
  }
  bool empty() const { return samples.empty(); }
};

}  // namespace facies
