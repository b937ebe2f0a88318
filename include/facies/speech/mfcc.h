// Mel-frequency cepstral coefficients (Davis and Mermelstein 1980): the short-time spectral
// envelope of speech, the feature the recording aligner compares.
#pragma once

#include <Eigen/Core>

#include "facies/speech/audio.h"

namespace facies {

struct MfccOptions {
  int sample_rate = 16000;      // Hz: the audio is resampled to this first
  double frame_length = 0.025;  // s (Hamming window)
  double hop = 0.01;            // s between frames
  int num_filters = 26;         // triangular mel filters
  // Cepstral coefficients kept, c0 (energy) first. 8, not the recognisers' usual 13: the
  // aligner compares different voices, and the higher coefficients carry the speaker more
  // than the sound (docs/speech.md has the measurements).
  int num_coefficients = 8;
  float low_hz = 80.0f, high_hz = 7600.0f;
  // Cepstral mean and variance normalisation over the utterance: removes the channel (a
  // microphone, a room) and the speaker's overall level.
  bool normalize = true;
  bool deltas = true;  // append first differences (regression over +-2 frames)
  void Check() const;  // throws facies::Error naming the field
};

// #frames by num_coefficients (x2 with deltas); frame i covers [i * hop, i * hop + length).
Eigen::MatrixXf Mfcc(const Audio& audio, const MfccOptions& options = {});

}  // namespace facies
