// An animation as facies reads and writes it, whatever made it (a scene script, a timeline file,
// a Live Link take, speech): the motion, the key-state meshes it blends, its sound, and for
// speech the phonemes and visemes behind the motion.
#pragma once

#include <filesystem>
#include <memory>

#include "facies/anim/key_states.h"
#include "facies/anim/timeline.h"
#include "facies/core/audio.h"

namespace facies {

// Defined by the speech module (speech/speak.h); the formats that need it (mouth cues) come
// with that module, so anim only carries it.
struct SpeechTiming;

struct Animation {
  Timeline timeline;
  KeyStates states;  // the timeline's key-state meshes, loaded; empty when it has none
  Audio sound;       // what is heard with it; empty when silent
  // The file `sound` came from when it is a recording: muxed into videos and named in mouth cues
  // as it is. Empty for synthetic speech.
  std::filesystem::path sound_file;
  std::shared_ptr<const SpeechTiming> speech;  // set by speech::Speak; null otherwise
};

}  // namespace facies
