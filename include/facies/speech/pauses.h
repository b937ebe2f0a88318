// The pauses of a recording, found by its energy, made rest in its timed phonemes: an aligned
// transcript otherwise stretches its first and last phonemes over the silence before and after
// the speech and holds a shape through a pause between phrases.
#pragma once

#include <utility>
#include <vector>

#include "facies/speech/utterance.h"

namespace facies {

struct PauseOptions {
  // A stretch quieter than the threshold for at least this long is a pause. Longer than a stop
  // consonant's closure (50-150 ms), which is silent too and must keep its shape (a bilabial's
  // sealed lips).
  double min_seconds = 0.25;
  // The threshold: this many dB above the recording's noise floor (its 10th-percentile frame
  // energy), at least a quarter of the way from the floor to its loud frames (95th), and no
  // lower than `below_loud_db` under the loud frames (quieter frames are silence): in a clean
  // recording the floor is digital silence, far below a phrase's fading tail, which is not
  // speech (the lip-sync test's silences at rest 0.88 -> 0.98 with transcripts).
  double above_floor_db = 8.0;
  double below_loud_db = 35.0;
  // Kept as speech at each end of a pause (a soft onset, a trailing breath).
  double margin_seconds = 0.04;
  void Check() const;  // throws facies::Error naming the field
};

// The pauses of the recording, [start, end) in seconds, in time order (10 ms frames).
std::vector<std::pair<double, double>> FindPauses(const Audio& recording,
                                                  const PauseOptions& options = {});

// The utterance's phonemes with every pause made a pause (phonemes cut where they overlap it,
// pieces shorter than 20 ms dropped): the phonemes still tile the utterance in time order.
// Returns the number of pauses carved.
int CarvePauses(const std::vector<std::pair<double, double>>& pauses, Utterance* utterance);

}  // namespace facies
