#include "facies/speech/synthesizer.h"

#include <espeak-ng/speak_lib.h>

#include <algorithm>
#include <cstring>
#include <mutex>

#include "facies/core/error.h"
#include "facies/core/limits.h"
#include "facies/core/names.h"
#include "facies/speech/ssml.h"

namespace facies {
namespace {

// espeak-ng keeps one engine per process: every call into it holds this lock.
std::mutex& EngineMutex() {
  static std::mutex mutex;
  return mutex;
}

int EngineSampleRate() {  // call with the lock held
  static const int rate = [] {
    const int result =
        espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 200, nullptr,
                          espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_PHONEME_IPA |
                              espeakINITIALIZE_DONT_EXIT);
    if (result <= 0) throw Error("espeak-ng: cannot initialise (is espeak-ng-data installed?)");
    return result;
  }();
  return rate;
}

struct RawEvent {
  espeak_EVENT_TYPE type;
  int ms;
  int text_position;
  int length;
  std::string phoneme;
};

struct Capture {
  std::vector<float> samples;
  std::vector<RawEvent> events;
};

// Where OnSynth puts what it gets: set, used and cleared with the engine lock held.
Capture* g_capture = nullptr;

int OnSynth(short* wav, int count, espeak_EVENT* events) {
  Capture* capture = g_capture;
  if (capture == nullptr) return 0;
  for (espeak_EVENT* e = events; e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    if (e->type == espeakEVENT_PHONEME) {
      capture->events.push_back(
          {e->type, e->audio_position, 0, 0, std::string(e->id.string, strnlen(e->id.string, 8))});
    } else if (e->type == espeakEVENT_WORD) {
      capture->events.push_back({e->type, e->audio_position, e->text_position, e->length, {}});
    }
  }
  if (wav != nullptr && count > 0) {
    const size_t at = capture->samples.size();
    capture->samples.resize(at + count);
    for (int i = 0; i < count; ++i) capture->samples[at + i] = wav[i] / 32768.0f;
  }
  return 0;
}

// The code point at text[*i], advancing *i (invalid bytes count as one code point each).
char32_t NextCodePoint(std::string_view text, size_t* i) {
  const auto byte = static_cast<unsigned char>(text[*i]);
  int extra = byte >= 0xF0 ? 3 : byte >= 0xE0 ? 2 : byte >= 0xC0 ? 1 : 0;
  char32_t code = extra == 3   ? byte & 0x07
                  : extra == 2 ? byte & 0x0F
                  : extra == 1 ? byte & 0x1F
                               : byte;
  ++*i;
  for (; extra > 0 && *i < text.size(); --extra, ++*i) {
    code = (code << 6) | (static_cast<unsigned char>(text[*i]) & 0x3F);
  }
  return code;
}

// Code points that are not words: emoji and pictographs, their joiners and selectors,
// arrows, dingbats and other symbols, general punctuation.
bool IsSymbol(char32_t c) {
  return (c >= 0x2000 && c <= 0x2BFF) || (c >= 0x3000 && c <= 0x303F) ||
         (c >= 0xFE00 && c <= 0xFE0F) || (c >= 0x1F000 && c <= 0x1FAFF) ||
         (c >= 0xE0000 && c <= 0xE007F) || c == 0x00A0 || (c >= 0x00A1 && c <= 0x00BF) ||
         c == 0x00D7 || c == 0x00F7;
}

std::vector<VoiceInfo> ListVoicesLocked();
std::vector<std::string> ListVoiceVariantsLocked();

std::vector<std::string> VoiceCandidates() {  // call with the lock held
  std::vector<std::string> names;
  for (const VoiceInfo& voice : ListVoicesLocked()) {
    names.push_back(voice.name);
    for (const std::string& language : voice.languages) names.push_back(language);
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

void SelectVoice(const std::string& voice) {  // call with the lock held
  const size_t plus = voice.find('+');
  // espeak-ng ignores a variant it does not know: refuse it here instead.
  if (plus != std::string::npos) {
    const std::vector<std::string> variants = ListVoiceVariantsLocked();
    if (std::find(variants.begin(), variants.end(), voice.substr(plus + 1)) == variants.end()) {
      throw Error(UnknownNameMessage("voice variant", voice.substr(plus + 1), variants) +
                  " (see 'facies voices --variants')");
    }
  }
  if (espeak_SetVoiceByName(voice.c_str()) == EE_OK) return;
  // A language espeak-ng's voice files are not named after ("en-gb" is the file gmw/en): the
  // first voice that speaks it, by its file's name.
  std::string base = voice.substr(0, plus);
  std::transform(base.begin(), base.end(), base.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const VoiceInfo& info : ListVoicesLocked()) {
    if (std::find(info.languages.begin(), info.languages.end(), base) == info.languages.end())
      continue;
    const std::string file = info.identifier.substr(info.identifier.rfind('/') + 1);
    const std::string variant = plus == std::string::npos ? "" : voice.substr(plus);
    if (espeak_SetVoiceByName((file + variant).c_str()) == EE_OK) return;
  }
  if (plus != std::string::npos && espeak_SetVoiceByName(voice.substr(0, plus).c_str()) == EE_OK) {
    throw Error(
        UnknownNameMessage("voice variant", voice.substr(plus + 1), ListVoiceVariantsLocked()) +
        " (see 'facies voices --variants')");
  }
  throw Error(UnknownNameMessage("voice", voice.substr(0, plus), VoiceCandidates()) +
              " (see 'facies voices')");
}

}  // namespace

void SynthesisOptions::Check() const {
  if (voice.empty()) throw Error("voice: empty (for example en-us)");
  if (rate < espeakRATE_MINIMUM || rate > espeakRATE_MAXIMUM)
    throw Error("rate: " + std::to_string(rate) + " words per minute is outside 80..450");
  if (pitch < 0 || pitch > 100)
    throw Error("pitch: " + std::to_string(pitch) + " is outside 0..100");
}

bool HasSpeakableText(std::string_view text) {
  for (size_t i = 0; i < text.size();) {
    const char32_t c = NextCodePoint(text, &i);
    if (c < 0x80) {
      if (std::isalnum(static_cast<int>(c))) return true;
    } else if (!IsSymbol(c)) {
      return true;
    }
  }
  return false;
}

Utterance Synthesize(std::string_view text, const SynthesisOptions& options) {
  options.Check();
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos)
    throw Error("the text is empty: nothing to say");
  if (text.size() > limits::kMaxSpeechTextBytes) {
    throw Error("the text is " + std::to_string(text.size()) + " bytes, more than the " +
                std::to_string(limits::kMaxSpeechTextBytes) +
                " facies speaks at once (split it into lines)");
  }
  if (options.ssml) CheckSsml(text, "the text");
  if (!HasSpeakableText(text)) {
    throw Error("the text has nothing to say: '" + Excerpt(text) +
                "' is only punctuation, symbols or emoji");
  }
  Capture capture;
  int sample_rate = 0;
  {
    const std::lock_guard<std::mutex> lock(EngineMutex());
    sample_rate = EngineSampleRate();
    SelectVoice(options.voice);
    espeak_SetParameter(espeakRATE, options.rate, 0);
    espeak_SetParameter(espeakPITCH, options.pitch, 0);
    espeak_SetSynthCallback(OnSynth);
    g_capture = &capture;
    const std::string copy(text);
    const unsigned flags = espeakCHARS_UTF8 | (options.ssml ? espeakSSML : 0);
    const espeak_ERROR status =
        espeak_Synth(copy.c_str(), copy.size() + 1, 0, POS_CHARACTER, 0, flags, nullptr, nullptr);
    espeak_Synchronize();
    g_capture = nullptr;
    if (status != EE_OK)
      throw Error("espeak-ng: synthesis failed (error " + std::to_string(status) + ")");
  }

  Utterance out;
  out.audio.sample_rate = sample_rate;
  out.audio.samples = std::move(capture.samples);
  const double duration = out.audio.Duration();
  // Code point offsets of the text, for the words espeak reports by character position.
  std::vector<size_t> offsets;
  for (size_t i = 0; i < text.size();) {
    offsets.push_back(i);
    NextCodePoint(text, &i);
  }
  offsets.push_back(text.size());
  auto add = [&](const std::string& ipa, double start, int word) {
    start = std::clamp(start, 0.0, duration);
    if (!out.phonemes.empty()) {
      Phoneme& last = out.phonemes.back();
      if (start <= last.start) {  // a zero-length phoneme: the later one wins
        if (ipa.empty()) return;
        if (last.IsPause()) out.phonemes.pop_back();
      } else if (ipa.empty() && last.IsPause()) {
        return;  // pauses merge
      }
    }
    out.phonemes.push_back({ipa, start, duration, ipa.empty() ? -1 : word});
  };
  add("", 0.0, -1);
  for (const RawEvent& e : capture.events) {
    const double t = e.ms / 1000.0;
    if (e.type == espeakEVENT_WORD) {
      std::string word;
      if (e.text_position >= 1 && e.length > 0 &&
          static_cast<size_t>(e.text_position) < offsets.size()) {
        const size_t from = offsets[e.text_position - 1];
        const size_t to = offsets[std::min(offsets.size() - 1,
                                           static_cast<size_t>(e.text_position - 1 + e.length))];
        word = std::string(text.substr(from, to - from));
      }
      out.words.push_back({word, t});
    } else {
      add(e.phoneme, t, static_cast<int>(out.words.size()) - 1);
    }
  }
  for (size_t i = 0; i + 1 < out.phonemes.size(); ++i)
    out.phonemes[i].end = out.phonemes[i + 1].start;
  if (!out.phonemes.empty() && out.phonemes.front().end <= 0.0 && out.phonemes.size() > 1)
    out.phonemes.erase(out.phonemes.begin());
  const bool spoke = std::any_of(out.phonemes.begin(), out.phonemes.end(),
                                 [](const Phoneme& p) { return !p.IsPause(); });
  if (!spoke || out.audio.samples.empty())
    throw Error("the text has nothing to say: espeak-ng found no words in '" +
                std::string(text.substr(0, 60)) + "'");
  return out;
}

std::vector<VoiceInfo> ListVoices() {
  const std::lock_guard<std::mutex> lock(EngineMutex());
  return ListVoicesLocked();
}

std::vector<std::string> ListVoiceVariants() {
  const std::lock_guard<std::mutex> lock(EngineMutex());
  return ListVoiceVariantsLocked();
}

namespace {

std::vector<VoiceInfo> ListVoicesLocked() {
  EngineSampleRate();
  std::vector<VoiceInfo> out;
  for (const espeak_VOICE** v = espeak_ListVoices(nullptr); *v != nullptr; ++v) {
    VoiceInfo info{
        (*v)->name ? (*v)->name : "", (*v)->identifier ? (*v)->identifier : "", {}, (*v)->gender};
    // languages: (priority byte, name, NUL) pairs ending with an empty name.
    for (const char* l = (*v)->languages; l != nullptr && l[0] != 0 && l[1] != 0;
         l += std::strlen(l + 1) + 2) {
      info.languages.emplace_back(l + 1);
    }
    out.push_back(std::move(info));
  }
  std::sort(out.begin(), out.end(),
            [](const VoiceInfo& a, const VoiceInfo& b) { return a.name < b.name; });
  return out;
}

std::vector<std::string> ListVoiceVariantsLocked() {
  EngineSampleRate();
  espeak_VOICE spec{};
  spec.languages = "variant";
  std::vector<std::string> out;
  for (const espeak_VOICE** v = espeak_ListVoices(&spec); *v != nullptr; ++v) {
    std::string id = (*v)->identifier ? (*v)->identifier : "";
    const size_t slash = id.rfind('/');
    out.push_back(slash == std::string::npos ? id : id.substr(slash + 1));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

}  // namespace facies
