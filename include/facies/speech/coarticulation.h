// Visemes to motion: Cohen and Massaro's (1993) coarticulation model in the rig's muscle
// space, with hard articulatory constraints on top, into a timeline layer.
#pragma once

#include <string>
#include <vector>

#include "facies/anim/timeline.h"
#include "facies/rig/rig.h"
#include "facies/speech/utterance.h"
#include "facies/speech/visemes.h"

namespace facies {

struct CoarticulationOptions {
  // Dominance of a segment s over time (Cohen and Massaro 1993):
  //   D_s(t) = alpha_s * exp(-theta * tau^c),
  // tau the time from the segment's core (its centre, widened for segments longer than
  // 2 * hold, so that a long vowel or pause holds its shape), theta the anticipation rate
  // before the core and the carry-over rate after it. Each parameter is the
  // dominance-weighted mean of the segments' targets.
  double anticipation_rate = 18.0;  // 1/s: a sound is anticipated ~150 ms ahead
  double carryover_rate = 28.0;     // 1/s: and carried ~100 ms after
  double exponent = 1.0;            // c
  double hold = 0.04;               // s: half the width of a segment's core at most
  // Hard constraints: bilabials (PP) close the lips at their centre, labiodentals (FF) bring
  // the lower lip to the upper teeth, and no lip parameter moves faster than these speeds
  // (units of the parameter per second) near them; the jaw never moves faster than
  // max_jaw_speed anywhere (6 /s = 120 degrees per second for the default 20-degree jaw).
  bool constraints = true;
  // A bilabial's seal is held this long each side of its centre (lips closed for 70 ms: at
  // least two frames at 30 fps, so that a video shows it), then opens at those speeds.
  double seal_hold = 0.035;
  float max_jaw_speed = 6.0f;
  float max_lip_speed = 12.0f;
  // Rig parameters that part the lips, held at the bilabial's value at its centre.
  std::vector<std::string> lip_opening = {"jaw_open",
                                          "tongue_out",
                                          "depressor_labii_inferioris_left",
                                          "depressor_labii_inferioris_right",
                                          "levator_labii_superioris_left",
                                          "levator_labii_superioris_right"};
  // Emphasis: a vowel louder than the utterance's median vowel opens the jaw more, by this
  // fraction of its relative loudness (0 turns it off), within [0.75, 1.3] times its target.
  float emphasis = 0.5f;
  double sample_rate = 100.0;    // Hz: the curves are computed at this rate, then simplified
  float key_tolerance = 0.002f;  // keys that linear interpolation reproduces this closely go
  void Check() const;            // throws facies::Error naming the field
};

// The speech layer: tracks for the rig parameters the visemes move (an override layer, so
// that speech owns the mouth while expressions below keep the rest of the face). Throws
// facies::Error when the rig lacks a viseme (its "visemes" table, docs/formats.md).
Layer Coarticulate(const VisemeSequence& visemes, const Audio& audio, const Rig& rig,
                   const CoarticulationOptions& options = {});

// A timeline of the utterance's length (30 fps) whose one layer is Coarticulate()'s.
Timeline SpeechTimeline(const Utterance& utterance, const VisemeSequence& visemes, const Rig& rig,
                        const CoarticulationOptions& options = {});

// The viseme targets of a rig as rig parameters (its visemes table), indexed by Viseme.
std::vector<RigParams> VisemeTargets(const Rig& rig);

}  // namespace facies
