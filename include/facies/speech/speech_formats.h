// The animation formats that come with the speech module (see anim/animation_io.h): the sound
// as WAV, Rhubarb Lip Sync's mouth cues (TSV and JSON), and scene scripts whose "say" lines are
// spoken when read.
#pragma once

#include "facies/anim/animation_io.h"

namespace facies {

// Adds "wav" (.wav: the sound; 16-bit PCM), "tsv" (alias "rhubarb"; .tsv: Rhubarb's mouth cues)
// and "rhubarb-json" (by name only: .json is the timeline's) to `formats`, and makes its "json"
// reader speak a scene's "say" lines (the lines' voices become the animation's sound).
void AddSpeechFormats(AnimationFormats* formats);

// AnimationFormats::Builtin() with AddSpeechFormats().
AnimationFormats SpeechAnimationFormats();

}  // namespace facies
