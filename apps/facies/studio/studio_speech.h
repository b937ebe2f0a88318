// The Say panel's call: a line spoken through Speak (speech/speak.h), returned as what the page
// plays (a WAV) and what it draws (the timeline sampled into rig parameters, the visemes and
// Rhubarb's mouth cues), and kept so that an export can carry its sound and timing.
#pragma once

#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>

#include "facies/anim/animation.h"
#include "facies/rig/rig.h"

namespace facies::studio {

class StudioSpeech {
 public:
  // {"text", "voice", "rate", "pitch", "emotion", "intensity", "still"} -> {"duration", "fps",
  // "frames" (frames * params, row by row), "audio_duration", "sample_rate", "wav" (base64,
  // 16-bit PCM), "visemes": [{start, end, name}], "cues": [{start, end, shape}],
  // "timeline" (the spoken timeline's JSON), "notes"}. Throws facies::Error for bad options or
  // text (Speak's messages).
  nlohmann::json Say(const nlohmann::json& request, const Rig& rig);
  // The last line said (its sound and speech timing), or null.
  std::shared_ptr<const Animation> Last() const;

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const Animation> last_;
};

// 16-bit PCM WAV bytes of a mono sound (what the page's decodeAudioData reads).
std::string WavBytes(const Audio& audio);
std::string Base64(const std::string& bytes);

}  // namespace facies::studio
