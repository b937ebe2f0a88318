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
#include <sphinxbase/fsg_model.h>
#include <sphinxbase/ngram_model.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <random>
#include <sstream>
#include <utility>

#include "dialog_lm.h"
#include "facies/core/error.h"
#include "facies/core/limits.h"
#include "facies/speech/audio.h"

namespace facies {
namespace {

constexpr int kRate = 16000;        // the acoustic model's sample rate
constexpr int kFrameSamples = 160;  // 10 ms frames (PocketSphinx's default -frate 100)
constexpr double kFrameSeconds = 0.01;
constexpr double kMinSeconds = 0.1;
// A frame's features describe the 25.6 ms window from its start, so a boundary the decoder puts
// before frame f lies after f's start: 8 ms by the windows' centres, 15 ms by espeak-ng's
// phoneme times (the lag that scored best, 0..22 ms, in tests/speech/lipsync_accuracy_test.cc).
double FrameTime(int frame) { return frame * kFrameSeconds + 0.015; }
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

// A decoder configuration from "-name value" pairs (null when PocketSphinx refuses them).
cmd_ln_t* ParseConfig(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  return cmd_ln_parse_r(nullptr, ps_args(), static_cast<int32>(argv.size()), argv.data(), TRUE);
}

// A file in the temporary folder holding `text`, removed with the object (sphinxbase reads
// models and dictionaries from files only).
class TempFile {
 public:
  TempFile(const std::string& prefix, const std::string& text) {
    std::error_code ec;
    const std::filesystem::path folder = std::filesystem::temp_directory_path(ec);
    if (ec) {
      throw Error("no temporary folder for the recogniser's models (TMPDIR='" +
                  std::string(std::getenv("TMPDIR") != nullptr ? std::getenv("TMPDIR") : "") +
                  "'): " + ec.message());
    }
    path_ = (folder / (prefix + "-XXXXXX")).string();
    const int fd = mkstemp(path_.data());
    if (fd < 0) throw Error("could not create a temporary file " + path_);
    const bool written = write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
    close(fd);
    if (!written) {
      std::filesystem::remove(path_);
      throw Error("could not write the temporary file " + path_);
    }
  }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The language model of the dialog mixed with the general one (weights as Rhubarb's: 0.9 the
// dialog's) as the decoder's "dialog" search, made active. Returns the dialog's words the
// dictionary lacks.
std::vector<std::string> SearchWithDialog(ps_decoder_t* ps, ngram_model_t* general,
                                          std::string_view dialog) {
  std::vector<std::string> unknown;
  const std::vector<std::string> words = DialogWords(
      dialog,
      [&](const std::string& word) {
        char* pronunciation = ps_lookup_word(ps, word.c_str());
        const bool found = pronunciation != nullptr;
        ckd_free(pronunciation);
        return found;
      },
      &unknown);
  if (std::all_of(words.begin(), words.end(), [](const std::string& w) { return w == "</s>"; })) {
    std::string list;
    for (size_t i = 0; i < unknown.size() && i < 8; ++i) list += (i ? ", " : "") + unknown[i];
    throw Error("the dialog has no word the recogniser's dictionary knows" +
                (list.empty() ? std::string(" (it has no words)") : " (" + list + ")"));
  }
  const TempFile arpa("facies-dialog", DialogArpa(words));
  ngram_model_t* models[2] = {general, ngram_model_read(ps_get_config(ps), arpa.path().c_str(),
                                                        NGRAM_ARPA, ps_get_logmath(ps))};
  if (models[1] == nullptr) throw Error("PocketSphinx could not read the dialog's language model");
  const char* names[2] = {"general", "dialog"};
  const float32 weights[2] = {0.1f, 0.9f};
  // The set takes a reference to each model, the search one to the set.
  ngram_model_t* mixed =
      ngram_model_set_init(ps_get_config(ps), models, const_cast<char**>(names), weights, 2);
  ngram_model_free(models[1]);
  if (mixed == nullptr) throw Error("PocketSphinx could not mix the dialog's language model");
  const bool set = ps_set_lm(ps, "dialog", mixed) == 0 && ps_set_search(ps, "dialog") == 0;
  ngram_model_free(mixed);
  if (!set) throw Error("PocketSphinx could not search with the dialog's language model");
  return unknown;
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
  // Word mode: a second decoder that aligns a chunk's recognised words, phone by phone.
  ps_decoder_t* aligner = nullptr;
  std::string general_search;  // the word decoder's own search (its n-gram model)
  ~Impl() {
    if (ps != nullptr) ps_free(ps);
    if (aligner != nullptr) ps_free(aligner);
  }

  // The phones of the words (dictionary entries as decoded: "the(2)") timed on the chunk by
  // forced alignment: a grammar that is the phone sequence itself, each phone a one-phone
  // "word", so that the decoder's segmentation is the phones' (silence may come between any
  // two). Empty when the decoder finds no path through it.
  std::vector<RecognizedSegment> AlignPhones(const int16_t* pcm, size_t samples, double offset,
                                             const std::vector<RecognizedSegment>& words) {
    std::vector<std::string> phones;
    std::vector<double> confidence;
    for (const RecognizedSegment& w : words) {
      char* pronunciation = ps_lookup_word(ps, w.label.c_str());
      if (pronunciation == nullptr) return {};
      std::istringstream in(pronunciation);
      for (std::string p; in >> p;) phones.push_back(p), confidence.push_back(w.confidence);
      ckd_free(pronunciation);
    }
    if (phones.empty()) return {};
    logmath_t* lmath = ps_get_logmath(aligner);
    fsg_model_t* fsg = fsg_model_init("phones", lmath, 1.0f, static_cast<int32>(phones.size() + 1));
    fsg->start_state = 0;
    fsg->final_state = static_cast<int32>(phones.size());
    for (size_t i = 0; i < phones.size(); ++i) {
      const int32 wid = fsg_model_word_add(fsg, ("ph_" + phones[i]).c_str());
      fsg_model_trans_add(fsg, static_cast<int32>(i), static_cast<int32>(i + 1), 0, wid);
    }
    const bool set =
        ps_set_fsg(aligner, "phones", fsg) == 0 && ps_set_search(aligner, "phones") == 0;
    fsg_model_free(fsg);  // the search keeps its own reference
    if (!set) return {};
    std::vector<RecognizedSegment> out;
    ps_start_stream(aligner);
    if (ps_start_utt(aligner) < 0) return {};
    const bool processed = ps_process_raw(aligner, pcm, samples, FALSE, TRUE) >= 0;
    // Ended even when processing failed, so that the next chunk can start its utterance.
    if (ps_end_utt(aligner) < 0 || !processed) return {};
    size_t k = 0;
    for (ps_seg_t* seg = ps_seg_iter(aligner); seg != nullptr; seg = ps_seg_next(seg)) {
      int sf = 0, ef = 0;
      ps_seg_frames(seg, &sf, &ef);
      const std::string label = ps_seg_word(seg);
      RecognizedSegment s{"SIL", offset + FrameTime(sf), offset + FrameTime(ef + 1), 0.0};
      if (label.rfind("ph_", 0) == 0) {
        if (k >= phones.size() || label.substr(3) != phones[k]) {
          ps_seg_free(seg);
          return {};
        }
        s.label = phones[k], s.confidence = confidence[k];
        ++k;
      }
      out.push_back(std::move(s));
    }
    if (k != phones.size()) return {};
    return out;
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
  // -remove_silence no: PocketSphinx's voice activity detector drops silent frames, which
  // would shift every later frame number off the recording's clock.
  std::vector<std::string> args = {"-hmm", hmm,         "-dict", dict, "-remove_silence",
                                   "no",   "-samprate", "16000"};
  if (options.mode == RecognizerMode::kWords) {
    // A language weight of 4 (PocketSphinx's default is 6.5): the acoustics count for more,
    // which recognised synthetic and noisy speech better (bilabials in the lip-sync test 0.47 ->
    // 0.58 without a dialog, 0.89 -> 0.94 with one; 2..5 tried).
    args.insert(args.end(), {"-lm", Require(dir / "en-us.lm.bin").string(), "-lw", "4"});
  } else {
    // The phone-recognition settings CMU recommends: wide beams and a low language weight,
    // since a phone n-gram constrains far less than a word one.
    args.insert(args.end(),
                {"-allphone", Require(dir / "en-us-phone.lm.bin").string(), "-allphone_ci", "yes",
                 "-beam", "1e-20", "-pbeam", "1e-20", "-lw", "2.0"});
  }
  cmd_ln_t* config = ParseConfig(args);
  if (config == nullptr) throw Error("PocketSphinx refused its configuration (model " + hmm + ")");
  impl_->ps = ps_init(config);
  cmd_ln_free_r(config);  // the decoder keeps its own reference
  if (impl_->ps == nullptr)
    throw Error("PocketSphinx could not load its model from " + dir.string() +
                " (is it the en-us model of pocketsphinx-en-us?)");
  if (options.mode == RecognizerMode::kWords) {
    // The decoder's one search so far (its n-gram model). Named through an iterator freed
    // here: ps_get_search leaves its own iterator allocated (24 bytes a decoder).
    ps_search_iter_t* search = ps_search_iter(impl_->ps);
    if (search == nullptr) throw Error("PocketSphinx made no search for its language model");
    impl_->general_search = ps_search_iter_val(search);
    ps_search_iter_free(search);
    // The aligner: the same acoustic model, no language model (a grammar per chunk), and a
    // dictionary of the phones as one-phone words "ph_AA" ... (in a decoder of their own:
    // added to the word decoder, they would become words of its language model).
    std::string phones;
    for (const ArpabetEntry& e : kArpabet)
      phones += "ph_" + std::string(e.arpabet) + " " + std::string(e.arpabet) + "\n";
    const TempFile phone_dict("facies-phones", phones);
    cmd_ln_t* align_config = ParseConfig(
        {"-hmm", hmm, "-dict", phone_dict.path(), "-remove_silence", "no", "-samprate", "16000"});
    if (align_config == nullptr) throw Error("PocketSphinx refused its alignment configuration");
    impl_->aligner = ps_init(align_config);
    cmd_ln_free_r(align_config);
    if (impl_->aligner == nullptr) throw Error("PocketSphinx could not load its aligner");
  }
}

Recognizer::~Recognizer() = default;

Recognition Recognizer::Recognize(const Audio& recording, std::string_view dialog) {
  const auto started = std::chrono::steady_clock::now();
  if (recording.empty()) throw Error("the recording is empty: there is nothing to recognise");
  if (recording.sample_rate <= 0)
    throw Error("the recording's sample rate is " + std::to_string(recording.sample_rate) +
                " Hz: expected a positive rate");
  if (recording.Duration() > limits::kMaxDurationSeconds)
    throw Error("the recording is " + FormatNumber(recording.Duration() / 60.0) +
                " minutes long; facies recognises at most " +
                FormatNumber(limits::kMaxDurationSeconds / 60.0) +
                " minutes at once (split it, at a pause)");
  if (recording.Duration() < kMinSeconds)
    throw Error("the recording is too short to recognise (" + std::to_string(recording.Duration()) +
                " s; at least 0.1 s)");
  const std::vector<int16_t> pcm = ToPcm16k(recording);
  const double duration = recording.Duration();
  const std::vector<size_t> bounds = ChunkBounds(pcm, impl_->options.chunk_seconds);
  ps_decoder_t* ps = impl_->ps;
  logmath_t* lmath = ps_get_logmath(ps);
  const bool words_mode = impl_->options.mode == RecognizerMode::kWords;
  if (dialog.empty()) dialog = impl_->options.dialog;
  if (dialog.size() > limits::kMaxSpeechTextBytes) {
    throw Error("the dialog is " + std::to_string(dialog.size()) + " bytes, more than the " +
                std::to_string(limits::kMaxSpeechTextBytes) +
                " facies takes for one recording (split the recording and its dialog)");
  }
  std::vector<std::string> unknown_dialog_words;
  if (words_mode) {
    if (dialog.empty()) {
      if (ps_set_search(ps, impl_->general_search.c_str()) < 0)
        throw Error("PocketSphinx could not return to its language model");
    } else {
      unknown_dialog_words =
          SearchWithDialog(ps, ps_get_lm(ps, impl_->general_search.c_str()), dialog);
    }
  }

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
    if (ps_process_raw(ps, pcm.data() + bounds[c], bounds[c + 1] - bounds[c], FALSE, TRUE) < 0) {
      ps_end_utt(ps);  // the decoder stays usable for the next recording
      throw Error("PocketSphinx failed on the recording at " + std::to_string(offset) + " s");
    }
    if (ps_end_utt(ps) < 0) throw Error("PocketSphinx could not end an utterance");
    // Word mode: the chunk's words as decoded ("the(2)": the dictionary's second
    // pronunciation of "the") and its silences, to time their phones.
    std::vector<RecognizedSegment> decoded;
    for (ps_seg_t* seg = ps_seg_iter(ps); seg != nullptr; seg = ps_seg_next(seg)) {
      int sf = 0, ef = 0;
      ps_seg_frames(seg, &sf, &ef);
      int32 ascr = 0, lscr = 0, lback = 0;
      const double confidence =
          std::clamp(logmath_exp(lmath, ps_seg_prob(seg, &ascr, &lscr, &lback)), 0.0, 1.0);
      const std::string label = ps_seg_word(seg);
      RecognizedSegment s{IsSilence(label) ? "SIL" : label, offset + FrameTime(sf),
                          offset + FrameTime(ef + 1), confidence};
      if (words_mode) {
        decoded.push_back(std::move(s));
      } else {
        phones.push_back(std::move(s));
      }
    }
    if (words_mode) {
      std::vector<RecognizedSegment> spoken;
      for (const RecognizedSegment& s : decoded) {
        if (s.label != "SIL") spoken.push_back(s);
      }
      std::vector<RecognizedSegment> aligned =
          impl_->AlignPhones(pcm.data() + bounds[c], bounds[c + 1] - bounds[c], offset, spoken);
      for (RecognizedSegment& s : decoded) {
        // Without an alignment (none found), each word's span is split among its phones.
        if (aligned.empty()) {
          if (s.label == "SIL") {
            phones.push_back(s);
          } else {
            impl_->SpreadWord(s.label, s, &phones);
          }
        }
        s.label = s.label.substr(0, s.label.find('('));
        words.push_back(std::move(s));
      }
      phones.insert(phones.end(), aligned.begin(), aligned.end());
    }
    if (impl_->options.progress)
      impl_->options.progress(static_cast<double>(bounds[c + 1]) / kRate, duration);
  }

  Recognition out;
  out.duration = duration;
  out.unknown_dialog_words = std::move(unknown_dialog_words);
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
