// Speech recognition through PocketSphinx: D. Huggins-Daines, M. Kumar, A. Chan, A. W. Black,
// M. Ravishankar and A. I. Rudnicky, "PocketSphinx: A free, real-time continuous speech
// recognition system for hand-held devices", ICASSP 2006. Debian 12's 0.8+5prealpha API:
// cmd_ln_init + ps_init, ps_start_utt / ps_process_raw / ps_end_utt, ps_seg_* for the timed
// best path. Word mode uses the n-gram model and the CMU dictionary; phonetic mode the
// "allphone" search over the phone n-gram model.
#include "facies/speech/recognizer.h"

#include <pocketsphinx.h>
#include <sphinxbase/ckd_alloc.h>
#include <sphinxbase/err.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <random>
#include <sstream>
#include <utility>

#include "facies/core/error.h"
#include "facies/speech/audio.h"

namespace facies {
namespace {

constexpr int kRate = 16000;        // the acoustic model's sample rate
constexpr int kFrameSamples = 160;  // 10 ms frames (PocketSphinx's default -frate 100)
constexpr double kFrameSeconds = 0.01;
constexpr double kMinSeconds = 0.1;
const char* const kDefaultModelDir = "/usr/share/pocketsphinx/model/en-us";

// ARPAbet (CMU dictionary, 39 phones) to IPA as espeak-ng writes it. A bare AH is the
// unstressed schwa, by far the commoner in running speech (the CMU model's phones carry no
// stress); AH1/AH2 are the stressed wedge.
struct ArpabetEntry {
  std::string_view arpabet, ipa;
  double typical_ms;  // mean duration in read American English (TIMIT-like), for word mode
};
constexpr std::array kArpabet = {
    ArpabetEntry{"AA", "ɑ", 110},  ArpabetEntry{"AE", "æ", 120},  ArpabetEntry{"AH", "ə", 70},
    ArpabetEntry{"AO", "ɔ", 110},  ArpabetEntry{"AW", "aʊ", 150}, ArpabetEntry{"AY", "aɪ", 150},
    ArpabetEntry{"B", "b", 60},    ArpabetEntry{"CH", "tʃ", 90},  ArpabetEntry{"D", "d", 50},
    ArpabetEntry{"DH", "ð", 40},   ArpabetEntry{"EH", "ɛ", 90},   ArpabetEntry{"ER", "ɚ", 100},
    ArpabetEntry{"EY", "eɪ", 130}, ArpabetEntry{"F", "f", 90},    ArpabetEntry{"G", "ɡ", 60},
    ArpabetEntry{"HH", "h", 60},   ArpabetEntry{"IH", "ɪ", 70},   ArpabetEntry{"IY", "i", 100},
    ArpabetEntry{"JH", "dʒ", 80},  ArpabetEntry{"K", "k", 70},    ArpabetEntry{"L", "l", 60},
    ArpabetEntry{"M", "m", 65},    ArpabetEntry{"N", "n", 55},    ArpabetEntry{"NG", "ŋ", 70},
    ArpabetEntry{"OW", "oʊ", 130}, ArpabetEntry{"OY", "ɔɪ", 160}, ArpabetEntry{"P", "p", 70},
    ArpabetEntry{"R", "ɹ", 60},    ArpabetEntry{"S", "s", 100},   ArpabetEntry{"SH", "ʃ", 110},
    ArpabetEntry{"T", "t", 60},    ArpabetEntry{"TH", "θ", 90},   ArpabetEntry{"UH", "ʊ", 70},
    ArpabetEntry{"UW", "u", 100},  ArpabetEntry{"V", "v", 50},    ArpabetEntry{"W", "w", 55},
    ArpabetEntry{"Y", "j", 50},    ArpabetEntry{"Z", "z", 80},    ArpabetEntry{"ZH", "ʒ", 80},
};

const ArpabetEntry* FindArpabet(std::string_view upper) {
  for (const ArpabetEntry& e : kArpabet) {
    if (e.arpabet == upper) return &e;
  }
  return nullptr;
}

// Silence and the model's fillers: <s>, </s>, <sil>, [NOISE], +NSN+, SIL, ...
bool IsSilence(std::string_view label) {
  return label.empty() || label == "SIL" || label.front() == '<' || label.front() == '[' ||
         label.front() == '+';
}

// sphinxbase logs to stderr by default, and the library never prints (DESIGN.md).
void SilenceSphinxLog() {
  static std::once_flag once;
  std::call_once(once, [] { err_set_logfp(nullptr); });
}

std::filesystem::path Require(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error("the PocketSphinx model file " + path.string() +
                " is missing (install pocketsphinx-en-us, or set RecognizerOptions::model_dir)");
  return path;
}

// The 16 kHz int16 samples PocketSphinx reads, dithered (+-1 LSB, triangular, a fixed seed so
// that results are deterministic): digital silence has a log energy of minus infinity (floored),
// which drags the utterance's cepstral mean far from speech and turns words into silence.
std::vector<int16_t> ToPcm16k(const Audio& recording) {
  const Audio audio = recording.sample_rate == kRate ? recording : Resample(recording, kRate);
  std::vector<int16_t> pcm(audio.samples.size());
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> lsb(-0.5f, 0.5f);
  for (size_t i = 0; i < pcm.size(); ++i) {
    const float s = std::isfinite(audio.samples[i]) ? audio.samples[i] : 0.0f;
    const float dither = lsb(rng) + lsb(rng);
    pcm[i] = static_cast<int16_t>(
        std::clamp(std::lround(s * 32767.0f + dither), long{-32768}, long{32767}));
  }
  return pcm;
}

// Chunk boundaries (in samples) near multiples of `chunk` samples, each moved to the start of
// the quietest 10 ms frame in the second before it, so that a cut rarely splits a word.
std::vector<size_t> ChunkBounds(const std::vector<int16_t>& pcm, double chunk_seconds) {
  const size_t chunk = static_cast<size_t>(chunk_seconds * kRate);
  const size_t search = std::min<size_t>(kRate, chunk / 2);
  std::vector<size_t> bounds = {0};
  while (pcm.size() - bounds.back() > chunk + chunk / 4) {
    const size_t target = bounds.back() + chunk;
    size_t best = target;
    double best_energy = INFINITY;
    for (size_t f = target - search; f + kFrameSamples <= target; f += kFrameSamples) {
      double energy = 0.0;
      for (size_t i = f; i < f + kFrameSamples; ++i) energy += double(pcm[i]) * pcm[i];
      if (energy < best_energy) best_energy = energy, best = f;
    }
    bounds.push_back(best);
  }
  bounds.push_back(pcm.size());
  return bounds;
}

// The segments clipped to [0, duration], gaps filled with "SIL" (confidence 0: nothing was
// decoded there) and neighbouring silences merged, so that they tile the recording.
std::vector<RecognizedSegment> Tile(std::vector<RecognizedSegment> segments, double duration) {
  std::vector<RecognizedSegment> out;
  double t = 0.0;
  auto add = [&](RecognizedSegment s) {
    if (s.end <= s.start) return;
    if (s.label == "SIL" && !out.empty() && out.back().label == "SIL") {
      out.back().confidence = std::max(out.back().confidence, s.confidence);
      out.back().end = s.end;
    } else {
      out.push_back(std::move(s));
    }
  };
  for (RecognizedSegment& s : segments) {
    s.start = std::clamp(std::max(s.start, t), 0.0, duration);
    s.end = std::clamp(s.end, 0.0, duration);
    if (s.start > t) add({"SIL", t, s.start, 0.0});
    t = std::max(t, s.end);
    add(std::move(s));
  }
  if (t < duration) add({"SIL", t, duration, 0.0});
  return out;
}

}  // namespace

void RecognizerOptions::Check() const {
  if (mode != RecognizerMode::kWords && mode != RecognizerMode::kPhonetic)
    throw Error("RecognizerOptions::mode is not kWords or kPhonetic");
  if (!(chunk_seconds >= 1.0 && chunk_seconds <= 600.0))
    throw Error("RecognizerOptions::chunk_seconds must be in 1..600 s, not " +
                std::to_string(chunk_seconds));
}

std::string ArpabetToIpa(std::string_view phone) {
  std::string upper;
  for (char c : phone) upper += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (IsSilence(upper)) return "";
  char stress = 0;
  if (!upper.empty() && upper.back() >= '0' && upper.back() <= '2') {
    stress = upper.back();
    upper.pop_back();
  }
  const ArpabetEntry* entry = FindArpabet(upper);
  if (entry == nullptr) throw Error("'" + std::string(phone) + "' is not an ARPAbet phone");
  if (upper == "AH" && (stress == '1' || stress == '2')) return "ʌ";
  if (upper == "ER" && (stress == '1' || stress == '2')) return "ɝ";
  return std::string(entry->ipa);
}

struct Recognizer::Impl {
  RecognizerOptions options;
  ps_decoder_t* ps = nullptr;
  ~Impl() {
    if (ps != nullptr) ps_free(ps);
  }

  // A word's span split among its pronunciation's phones by their typical durations.
  void SpreadWord(const std::string& word, const RecognizedSegment& span,
                  std::vector<RecognizedSegment>* phones) const {
    char* pronunciation = ps_lookup_word(ps, word.c_str());
    std::vector<const ArpabetEntry*> entries;
    if (pronunciation != nullptr) {
      std::istringstream in(pronunciation);
      for (std::string p; in >> p;) {
        while (!p.empty() && p.back() >= '0' && p.back() <= '2') p.pop_back();
        if (const ArpabetEntry* e = FindArpabet(p)) entries.push_back(e);
      }
      ckd_free(pronunciation);
    }
    if (entries.empty()) {  // not in the dictionary (cannot happen for a decoded word)
      phones->push_back({"SIL", span.start, span.end, span.confidence});
      return;
    }
    double total = 0.0;
    for (const ArpabetEntry* e : entries) total += e->typical_ms;
    double t = span.start;
    for (size_t i = 0; i < entries.size(); ++i) {
      const double end = i + 1 == entries.size()
                             ? span.end
                             : t + (span.end - span.start) * entries[i]->typical_ms / total;
      phones->push_back({std::string(entries[i]->arpabet), t, end, span.confidence});
      t = end;
    }
  }
};

Recognizer::Recognizer(const RecognizerOptions& options) : impl_(std::make_unique<Impl>()) {
  options.Check();
  impl_->options = options;
  SilenceSphinxLog();
  const std::filesystem::path dir =
      options.model_dir.empty() ? std::filesystem::path(kDefaultModelDir) : options.model_dir;
  const std::string hmm = Require(dir / "en-us" / "mdef").parent_path().string();
  for (const char* file : {"means", "variances", "transition_matrices", "feat.params"})
    Require(dir / "en-us" / file);
  const std::string dict = Require(dir / "cmudict-en-us.dict").string();
  cmd_ln_t* config = nullptr;
  // -remove_silence no: PocketSphinx's voice activity detector drops silent frames, which
  // would shift every later frame number off the recording's clock.
  if (options.mode == RecognizerMode::kWords) {
    const std::string lm = Require(dir / "en-us.lm.bin").string();
    config = cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", hmm.c_str(), "-dict", dict.c_str(),
                         "-lm", lm.c_str(), "-remove_silence", "no", "-samprate", "16000", nullptr);
  } else {
    // The phone-recognition settings CMU recommends: wide beams and a low language weight,
    // since a phone n-gram constrains far less than a word one.
    const std::string lm = Require(dir / "en-us-phone.lm.bin").string();
    config =
        cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", hmm.c_str(), "-dict", dict.c_str(),
                    "-allphone", lm.c_str(), "-allphone_ci", "yes", "-beam", "1e-20", "-pbeam",
                    "1e-20", "-lw", "2.0", "-remove_silence", "no", "-samprate", "16000", nullptr);
  }
  if (config == nullptr) throw Error("PocketSphinx refused its configuration (model " + hmm + ")");
  impl_->ps = ps_init(config);
  cmd_ln_free_r(config);  // the decoder keeps its own reference
  if (impl_->ps == nullptr)
    throw Error("PocketSphinx could not load its model from " + dir.string() +
                " (is it the en-us model of pocketsphinx-en-us?)");
}

Recognizer::~Recognizer() = default;

Recognition Recognizer::Recognize(const Audio& recording) {
  const auto started = std::chrono::steady_clock::now();
  if (recording.empty()) throw Error("the recording is empty: there is nothing to recognise");
  if (recording.sample_rate <= 0)
    throw Error("the recording's sample rate is " + std::to_string(recording.sample_rate) +
                " Hz: expected a positive rate");
  if (recording.Duration() < kMinSeconds)
    throw Error("the recording is too short to recognise (" + std::to_string(recording.Duration()) +
                " s; at least 0.1 s)");
  const std::vector<int16_t> pcm = ToPcm16k(recording);
  const double duration = recording.Duration();
  const std::vector<size_t> bounds = ChunkBounds(pcm, impl_->options.chunk_seconds);
  ps_decoder_t* ps = impl_->ps;
  logmath_t* lmath = ps_get_logmath(ps);
  const bool words_mode = impl_->options.mode == RecognizerMode::kWords;

  std::vector<RecognizedSegment> words, phones;
  for (size_t c = 0; c + 1 < bounds.size(); ++c) {
    const double offset = static_cast<double>(bounds[c]) / kRate;
    // A stream per chunk: PocketSphinx counts frames from the stream's start, and would count
    // them on across recordings; our own offsets are exact.
    ps_start_stream(ps);
    if (ps_start_utt(ps) < 0) throw Error("PocketSphinx could not start an utterance");
    // The chunk in one call, as a full utterance: the model normalises cepstra by the
    // utterance's mean (-cmn batch in its feat.params), which needs all of it; fed in blocks,
    // each block would be normalised alone (the first of three identical sentences was
    // misrecognised that way).
    if (ps_process_raw(ps, pcm.data() + bounds[c], bounds[c + 1] - bounds[c], FALSE, TRUE) < 0)
      throw Error("PocketSphinx failed on the recording at " + std::to_string(offset) + " s");
    if (ps_end_utt(ps) < 0) throw Error("PocketSphinx could not end an utterance");
    for (ps_seg_t* seg = ps_seg_iter(ps); seg != nullptr; seg = ps_seg_next(seg)) {
      int sf = 0, ef = 0;
      ps_seg_frames(seg, &sf, &ef);
      int32 ascr = 0, lscr = 0, lback = 0;
      const double confidence =
          std::clamp(logmath_exp(lmath, ps_seg_prob(seg, &ascr, &lscr, &lback)), 0.0, 1.0);
      std::string label = ps_seg_word(seg);
      RecognizedSegment s{"", offset + sf * kFrameSeconds, offset + (ef + 1) * kFrameSeconds,
                          confidence};
      if (IsSilence(label)) {
        s.label = "SIL";
        if (words_mode) words.push_back(s);
        phones.push_back(std::move(s));
        continue;
      }
      if (words_mode) {
        // "the(2)": the dictionary's second pronunciation of "the".
        s.label = label.substr(0, label.find('('));
        impl_->SpreadWord(label, s, &phones);
        words.push_back(std::move(s));
      } else {
        s.label = label;
        phones.push_back(std::move(s));
      }
    }
    if (impl_->options.progress)
      impl_->options.progress(static_cast<double>(bounds[c + 1]) / kRate, duration);
  }

  Recognition out;
  out.duration = duration;
  if (words_mode) out.words = Tile(std::move(words), duration);
  out.phones = Tile(std::move(phones), duration);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return out;
}

Recognition Recognize(const Audio& recording, const RecognizerOptions& options) {
  options.Check();
  // Refuse bad recordings before the models take their second or two to load.
  if (recording.empty()) throw Error("the recording is empty: there is nothing to recognise");
  Recognizer recognizer(options);
  return recognizer.Recognize(recording);
}

}  // namespace facies
