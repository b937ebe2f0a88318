// A recording of a transcript, timed: the transcript's synthetic speech is aligned to the
// recording by dynamic time warping (Sakoe and Chiba 1978) over MFCC features, and the
// synthetic phonemes' times are carried across.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "facies/speech/mfcc.h"
#include "facies/speech/utterance.h"

namespace facies {

struct AlignmentOptions {
  MfccOptions mfcc;
  // The warping path stays within this fraction of the longer signal (plus the difference
  // of their lengths) of the diagonal (a Sakoe-Chiba band; it bounds time and memory).
  double band = 0.35;
  // A transcript whose synthetic speech is this many times longer (or shorter) than the
  // recording is refused: it is not the recording's transcript.
  double max_length_ratio = 2.5;
  void Check() const;  // throws facies::Error naming the field
};

// A monotone map from reference (synthetic) time to recording time, piecewise linear.
struct TimeWarp {
  std::vector<std::pair<double, double>> points;  // (reference s, recording s), increasing
  double operator()(double reference_time) const;
};

struct AlignmentSummary {
  double reference_duration = 0.0, recording_duration = 0.0;  // s
  double mean_cost = 0.0;  // mean feature distance along the path (lower is a closer match)
  int path_length = 0;
  double seconds = 0.0;  // time taken
  std::vector<std::string> warnings;
};

// Throws facies::Error when either signal is too short or their lengths differ by more than
// max_length_ratio.
TimeWarp AlignAudio(const Audio& reference, const Audio& recording,
                    const AlignmentOptions& options = {}, AlignmentSummary* summary = nullptr);

// The synthetic utterance retimed onto the recording: its phonemes and words at the warped
// times, with the recording as its audio.
Utterance AlignUtterance(const Utterance& synthetic, const Audio& recording,
                         const AlignmentOptions& options = {}, AlignmentSummary* summary = nullptr);

}  // namespace facies
