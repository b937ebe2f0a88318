// Mouth cues in the layout of Rhubarb Lip Sync (shapes A-F, extended G, H, X), so that 2D
// lip-sync pipelines built on Rhubarb can take facies' timing as a drop-in.
#pragma once

#include <string>
#include <vector>

#include "facies/speech/utterance.h"
#include "facies/speech/visemes.h"

namespace facies {

struct MouthCue {
  double start = 0.0, end = 0.0;  // seconds
  char shape = 'X';               // 'A'..'H' or 'X'
};

struct MouthCueOptions {
  // Use the extended shapes G (f, v), H (long l) and X (rest); without them G becomes B, H
  // becomes C and X becomes A, as Rhubarb does.
  bool extended = true;
  double min_duration = 0.03;  // s: shorter cues merge into the one before (closures stay)
};

// One cue per run of the same shape, covering [0, duration] without gaps; the last cue is the
// closed shape (X, or A without extended shapes), from the end of the last sound.
std::vector<MouthCue> MouthCues(const VisemeSequence& visemes, const std::vector<Phoneme>& phonemes,
                                double duration, const MouthCueOptions& options = {});

// Rhubarb's TSV: "seconds<TAB>shape" per cue (two decimals), a last line at the end.
std::string MouthCuesTsv(const std::vector<MouthCue>& cues, double duration);
// Rhubarb's JSON: {"metadata": {"soundFile", "duration"}, "mouthCues": [{start, end, value}]}.
std::string MouthCuesJson(const std::vector<MouthCue>& cues, double duration,
                          const std::string& sound_file);

}  // namespace facies
