// Speech recognition of a recording alone, to words and ARPAbet phones with times, through
// PocketSphinx (Huggins-Daines et al. 2006) and its US English model (Debian's
// pocketsphinx-en-us). The first stage of lip-sync without a transcript.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "facies/core/audio.h"

namespace facies {

enum class RecognizerMode {
  kWords,     // words through the n-gram language model; phones from their pronunciations
  kPhonetic,  // phones directly, through the phone language model (PocketSphinx's allphone)
};

struct RecognizerOptions {
  RecognizerMode mode = RecognizerMode::kWords;
  // A folder holding en-us/ (the acoustic model), cmudict-en-us.dict, en-us.lm.bin and
  // en-us-phone.lm.bin; empty: the Debian package's, /usr/share/pocketsphinx/model/en-us.
  std::filesystem::path model_dir;
  // Word mode: an approximate transcript, which may be wrong or partial. Its words, in its
  // order, are preferred (an n-gram model of the dialog mixed with the general one) but not
  // imposed: words it lacks can still be recognised. Ignored in phonetic mode.
  std::string dialog;
  // Long recordings are decoded as utterances of about this length (cut at the quietest
  // 10 ms near each boundary), which bounds the decoder's memory. 1..600 s.
  double chunk_seconds = 30.0;
  // Called after each chunk with the seconds of the recording done and in all.
  std::function<void(double done, double total)> progress;
  void Check() const;  // throws facies::Error naming the field
};

struct RecognizedSegment {
  std::string label;  // a word (lower case, as in the dictionary), an ARPAbet phone, or "SIL"
  double start = 0.0, end = 0.0;  // seconds from the start of the recording
  // 0..1: the word's posterior probability in word mode (its phones share it); 1 in phonetic
  // mode, whose search computes none; 0 for silence filled in where nothing was decoded.
  double confidence = 0.0;
};

struct Recognition {
  // Word mode: the words and silences (noise is "SIL") in time order.
  std::vector<RecognizedSegment> words;
  // ARPAbet phones (no stress digits) and "SIL", in time order, tiling the recording. In word
  // mode each word's span is split among its dictionary pronunciation's phones in proportion
  // to typical phone durations.
  std::vector<RecognizedSegment> phones;
  double duration = 0.0;  // of the recording, s
  double seconds = 0.0;   // time taken, s
  // The dialog's words the recogniser's dictionary does not know (left out of its model).
  std::vector<std::string> unknown_dialog_words;
};

// The decoder loaded once (the models take a second or two), for recognising many
// recordings. Not thread-safe: one per thread.
class Recognizer {
 public:
  // Throws facies::Error naming a missing model file, or a bad option.
  explicit Recognizer(const RecognizerOptions& options = {});
  ~Recognizer();
  Recognizer(const Recognizer&) = delete;
  Recognizer& operator=(const Recognizer&) = delete;

  // Any sample rate (resampled to the model's 16 kHz). `dialog`, when given, replaces the
  // options' for this recording. Throws facies::Error when the recording is empty or shorter
  // than 0.1 s, or when a dialog has no word the dictionary knows. Silence gives only "SIL".
  Recognition Recognize(const Audio& recording, std::string_view dialog = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One recording, loading the models for it.
Recognition Recognize(const Audio& recording, const RecognizerOptions& options = {});

// An ARPAbet phone (any case, stress digit optional: "AH0", "ay") in IPA as espeak-ng writes
// it and facies' viseme table knows (visemes.h): "ə" for AH0, "aɪ" for AY, "ɹ" for R. "SIL"
// and the model's noise units (+NSN+, +SPN+, ...) give "" (a pause, as Phoneme::ipa).
// Throws facies::Error for anything else.
std::string ArpabetToIpa(std::string_view phone);

}  // namespace facies
