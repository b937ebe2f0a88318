// Low-pass filtering of measured trajectories before the solve, as capture pipelines do
// (Winter, "Biomechanics and Motor Control of Human Movement", 2009, ch. 3): a second-order
// Butterworth filter run forward and backward (zero phase, fourth order in effect) over each
// unbroken run of valid samples; gaps stay gaps and are never filled with zeros.
#pragma once

#include "facies/mocap/landmark_take.h"
#include "facies/mocap/marker_take.h"

namespace facies {

// Fills each gap of at most `max_seconds` in a marker's trajectory (an occlusion of a few
// frames) by a cubic (Catmull-Rom) through the two valid samples on either side; longer gaps,
// and gaps at the take's ends, stay missing. Returns the number of samples filled.
int FillShortGaps(double max_seconds, MarkerTake* take);
int FillShortGaps(double max_seconds, LandmarkTake* take);

// Filters every coordinate of every marker at `cutoff_hz` (0: unchanged). Throws
// facies::Error unless 0 <= cutoff_hz < rate / 2.
void LowPassFilter(double cutoff_hz, MarkerTake* take);
void LowPassFilter(double cutoff_hz, LandmarkTake* take);

}  // namespace facies
