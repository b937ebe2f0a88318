// Scene scripts that speak: their "say" lines (docs/formats.md, "Scene scripts") synthesised,
// coarticulated and laid on the scene's timeline, with one sound track for the whole scene.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "facies/anim/timeline.h"
#include "facies/rig/rig.h"
#include "facies/speech/coarticulation.h"
#include "facies/speech/synthesizer.h"

namespace facies {

// "say": [{"text": "Hello.", "start": 0.5, "voice": "en-us", "rate": 175, "pitch": 50}]
struct SceneLine {
  std::string text;
  double start = 0.0;  // seconds into the scene
  SynthesisOptions synthesis;
};

// The lines of a scene file's "say" array (none when it has none). Throws facies::Error
// naming the file and field ("scene.json: say[1].start: ...").
std::vector<SceneLine> ParseSceneLines(std::string_view json_text, std::string_view source);

// Speaks the lines onto `timeline`: a "speech" override layer (on top) that owns the mouth
// only while a line is spoken (its weight keys ramp in and out over 80 ms around each line),
// the duration extended to the end of the last line. Returns the lines' voices mixed into one
// track of the timeline's length. Throws facies::Error when lines overlap.
Audio SpeakLines(const std::vector<SceneLine>& lines, const Rig& rig, Timeline* timeline,
                 const CoarticulationOptions& options = {});

}  // namespace facies
