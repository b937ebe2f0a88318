#include "studio/studio_speech.h"

#include <algorithm>
#include <cmath>

#include "facies/anim/timeline_io.h"
#include "facies/anim/timeline_sampler.h"
#include "facies/core/error.h"
#include "facies/core/limits.h"
#include "facies/speech/mouth_cues.h"
#include "facies/speech/speak.h"

namespace facies::studio {

namespace {

template <typename T>
T FieldOr(const nlohmann::json& request, const char* field, T fallback) {
  if (!request.contains(field)) return fallback;
  try {
    return request[field].get<T>();
  } catch (const nlohmann::json::exception&) {
    throw Error(std::string("say.") + field + ": wrong type");
  }
}

void PutLE(std::string* out, uint32_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out->push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

}  // namespace

std::string WavBytes(const Audio& audio) {
  const uint32_t data = static_cast<uint32_t>(audio.samples.size() * 2);
  std::string out = "RIFF";
  PutLE(&out, 36 + data, 4);
  out += "WAVEfmt ";
  PutLE(&out, 16, 4);
  PutLE(&out, 1, 2);  // PCM
  PutLE(&out, 1, 2);  // mono
  PutLE(&out, static_cast<uint32_t>(audio.sample_rate), 4);
  PutLE(&out, static_cast<uint32_t>(audio.sample_rate) * 2, 4);
  PutLE(&out, 2, 2);
  PutLE(&out, 16, 2);
  out += "data";
  PutLE(&out, data, 4);
  for (float sample : audio.samples) {
    const float clamped = std::clamp(std::isfinite(sample) ? sample : 0.0f, -1.0f, 1.0f);
    PutLE(&out, static_cast<uint16_t>(static_cast<int16_t>(std::lround(clamped * 32767.0f))), 2);
  }
  return out;
}

std::string Base64(const std::string& bytes) {
  static const char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t chunk = static_cast<uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) chunk |= static_cast<uint8_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) chunk |= static_cast<uint8_t>(bytes[i + 2]);
    out += kDigits[(chunk >> 18) & 63];
    out += kDigits[(chunk >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(chunk >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[chunk & 63] : '=';
  }
  return out;
}

nlohmann::json StudioSpeech::Say(const nlohmann::json& request, const Rig& rig) {
  if (!request.is_object()) throw Error("say: expected a JSON object");
  const std::string text = FieldOr<std::string>(request, "text", "");
  if (text.size() > limits::kMaxSpeechTextBytes) {
    throw Error("say.text: longer than " + std::to_string(limits::kMaxSpeechTextBytes) + " bytes");
  }
  SpeakOptions options;
  options.synthesis.voice = FieldOr<std::string>(request, "voice", "en-us");
  // espeak-ng takes a voice name with a '/' as a file under its voices folder: a name from
  // the page is a name (letters, digits, - _ + and '/' as in gmw/de), never a path that climbs.
  const std::string& voice = options.synthesis.voice;
  if (voice.size() > 64 || voice.find("..") != std::string::npos ||
      (!voice.empty() && voice.front() == '/') ||
      voice.find_first_not_of(
          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_+/") !=
          std::string::npos) {
    throw Error("say.voice: '" + Excerpt(voice) + "' is not a voice name (see facies voices)");
  }
  options.synthesis.rate = FieldOr<int>(request, "rate", 175);
  options.synthesis.pitch = FieldOr<int>(request, "pitch", 50);
  const std::string emotion = FieldOr<std::string>(request, "emotion", "");
  const float intensity = FieldOr<float>(request, "intensity", 0.6f);
  if (!emotion.empty() && emotion != "neutral") options.emotions.emplace_back(emotion, intensity);
  if (FieldOr<bool>(request, "still", false)) options.life = LifeOptions::Still();
  options.fps = 30.0;
  options.Check();

  const SpokenAnimation spoken = Speak(text, rig, options);
  auto animation = std::make_shared<const Animation>(spoken.ToAnimation());

  const TimelineSampler sampler(spoken.timeline, rig);
  const std::vector<RigParams> frames = sampler.SampleFrames(options.fps);
  nlohmann::json values = nlohmann::json::array();
  for (const RigParams& frame : frames) {
    for (float v : frame.values) values.push_back(std::round(v * 1e4f) / 1e4f);
  }
  nlohmann::json visemes = nlohmann::json::array();
  for (const VisemeSegment& segment : spoken.visemes.segments) {
    visemes.push_back(
        {{"start", segment.start}, {"end", segment.end}, {"name", ToString(segment.viseme)}});
  }
  nlohmann::json cues = nlohmann::json::array();
  const double audio_duration = spoken.utterance.audio.Duration();
  for (const MouthCue& cue : MouthCues(spoken.visemes, spoken.utterance.phonemes, audio_duration)) {
    cues.push_back({{"start", cue.start}, {"end", cue.end}, {"shape", std::string(1, cue.shape)}});
  }
  {
    std::lock_guard lock(mutex_);
    last_ = animation;
  }
  return {{"duration", spoken.timeline.duration},
          {"fps", options.fps},
          {"frame_count", frames.size()},
          {"frames", values},
          {"audio_duration", audio_duration},
          {"sample_rate", spoken.utterance.audio.sample_rate},
          {"wav", Base64(WavBytes(spoken.utterance.audio))},
          {"visemes", visemes},
          {"cues", cues},
          {"timeline", nlohmann::json::parse(TimelineToJson(spoken.timeline))},
          {"notes", spoken.notes}};
}

std::shared_ptr<const Animation> StudioSpeech::Last() const {
  std::lock_guard lock(mutex_);
  return last_;
}

}  // namespace facies::studio
