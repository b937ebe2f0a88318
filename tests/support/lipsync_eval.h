// Lip-sync accuracy against a recording's known phone timing: the measure of lip-sync from a
// recording (docs/speech.md, "Accuracy"), shared by the tests and the Rhubarb comparison.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "facies/rig/rig.h"
#include "facies/speech/mouth_cues.h"
#include "facies/speech/speak.h"

namespace facies::test {

// A "recording": espeak-ng's speech in some voice, with silence around it and optionally noise,
// a room's echo and another sample rate. Its true phoneme times come with it.
struct RecordingConditions {
  double lead_seconds = 0.5, tail_seconds = 0.5;  // silence before and after
  float snr_db = 0.0f;                            // white noise at this SNR; 0: none
  bool echo = false;                              // early reflections and a ~0.3 s tail
  int sample_rate = 0;                            // resampled to this; 0: as synthesised
};

struct TimedRecording {
  std::string text;
  Audio audio;
  std::vector<Phoneme> truth;  // tiling the recording; pauses where it is silent
};

// A room's echo (12 early reflections of random sign and an exponential tail, ~0.3 s), and
// white noise at `snr_db` below the signal's power, in place; seeded.
void AddEcho(std::vector<float>* samples, int sample_rate, uint64_t seed);
void AddNoise(std::vector<float>* samples, float snr_db, uint64_t seed);

TimedRecording MakeRecording(const std::string& text, const SynthesisOptions& voice,
                             const RecordingConditions& conditions = {}, uint64_t seed = 1);

// The text with every fifth word replaced by another plausible one (its punctuation kept): a
// dialog 20% wrong.
std::string TwentyPercentWrong(const std::string& text);

struct LipSyncScore {
  int frames = 0, frames_right = 0;           // 10 ms frames with the true Rhubarb shape class
  int bilabials = 0, bilabials_sealed = 0;    // p, b, m: lips sealed within 40 ms of the centre
  int open_vowels = 0, open_vowels_open = 0;  // the aa viseme's vowels: the mouth open
  int silent_frames = 0, silent_rest = 0;     // frames inside pauses of 0.2 s or more: rest
  double FrameAccuracy() const { return frames ? double(frames_right) / frames : 0.0; }
  double Bilabials() const { return bilabials ? double(bilabials_sealed) / bilabials : 0.0; }
  double OpenVowels() const { return open_vowels ? double(open_vowels_open) / open_vowels : 0.0; }
  double Silences() const { return silent_frames ? double(silent_rest) / silent_frames : 0.0; }
  void Add(const LipSyncScore& other);
  std::string Summary() const;  // "frames 0.83 bilabials 0.95 (19/20) open 0.9 ..."
};

// Mouth cues (facies' or another tool's, extended shapes) against the truth: the shape of each
// frame, an A within 40 ms of each bilabial's centre, a C or D at open vowels, X in pauses.
LipSyncScore ScoreCues(const std::vector<MouthCue>& cues, const std::vector<Phoneme>& truth,
                       double duration);

// A spoken animation: its frames and silences by its mouth cues (as `facies say -o x.tsv`
// writes them), its bilabials and open vowels by the rig's inner lips (LipGap): sealed is at
// most the rest gap, open is 3 mm past it.
LipSyncScore ScoreAnimation(const SpokenAnimation& spoken, const std::vector<Phoneme>& truth,
                            const Rig& rig);

// The mouth cues a spoken animation gives (extended shapes).
std::vector<MouthCue> CuesOf(const SpokenAnimation& spoken);

// Rhubarb's TSV ("seconds<TAB>shape" lines) as cues; throws facies::Error when malformed.
std::vector<MouthCue> ParseCuesTsv(const std::string& tsv);

}  // namespace facies::test
