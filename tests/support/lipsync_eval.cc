#include "support/lipsync_eval.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <random>
#include <sstream>

#include "facies/anim/timeline_sampler.h"
#include "facies/core/error.h"
#include "facies/mocap/lip_contact.h"
#include "facies/speech/audio.h"

namespace facies::test {
namespace {

constexpr double kFrame = 0.01;         // s: the frames scored
constexpr double kWindow = 0.04;        // s: a bilabial is sealed within this of its centre
constexpr double kShortestPause = 0.2;  // s: a pause scored as silence
constexpr double kPauseEdge = 0.05;     // s: left out at each end of a pause (onsets, breaths)

char ShapeAt(const std::vector<MouthCue>& cues, double t) {
  for (const MouthCue& c : cues) {
    if (t >= c.start && t < c.end) return c.shape;
  }
  return 'X';
}

bool AnyShapeIn(const std::vector<MouthCue>& cues, double from, double to,
                std::string_view shapes) {
  for (const MouthCue& c : cues) {
    if (c.end > from && c.start < to && shapes.find(c.shape) != std::string_view::npos) return true;
  }
  return false;
}

bool IsBilabial(const Phoneme& p) { return p.ipa == "p" || p.ipa == "b" || p.ipa == "m"; }

bool IsOpenVowel(const Phoneme& p) {
  if (p.IsPause()) return false;
  const std::vector<VisemePart> parts = VisemesOfPhoneme(p.ipa);
  return !parts.empty() && parts.front().viseme == Viseme::kAa;
}

// The centre of an open vowel's open part (a diphthong's first).
double OpenCentre(const Phoneme& p) {
  const std::vector<VisemePart> parts = VisemesOfPhoneme(p.ipa);
  return p.start + 0.5 * parts.front().fraction * (p.end - p.start);
}

// The frames, with the cues standing for the mouth's shape and its rest.
LipSyncScore ScoreFrames(const std::vector<MouthCue>& cues, const std::vector<Phoneme>& truth,
                         double duration) {
  const std::vector<MouthCue> expected =
      MouthCues(ToVisemes(truth), truth, duration, {.extended = true, .min_duration = 0.0});
  LipSyncScore score;
  for (double t = 0.5 * kFrame; t < duration; t += kFrame) {
    ++score.frames;
    score.frames_right += ShapeAt(cues, t) == ShapeAt(expected, t);
  }
  for (const Phoneme& p : truth) {
    if (!p.IsPause() || p.end - p.start < kShortestPause) continue;
    // Left out next to speech (an onset or a breath is not silence); the recording's own ends
    // have no speech beyond them.
    const double from = p.start <= 0.0 ? 0.0 : p.start + kPauseEdge;
    const double to = p.end >= duration ? duration : p.end - kPauseEdge;
    for (double t = std::ceil(from / kFrame) * kFrame + 0.5 * kFrame; t < to; t += kFrame) {
      ++score.silent_frames;
      score.silent_rest += ShapeAt(cues, t) == 'X';
    }
  }
  return score;
}

}  // namespace

void AddEcho(std::vector<float>* samples, int sample_rate, uint64_t seed) {
  std::vector<float> wet = *samples;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> sign(-1.0f, 1.0f);
  for (int r = 1; r <= 12; ++r) {
    const size_t delay = static_cast<size_t>(0.011 * r * sample_rate);
    const float gain = 0.5f * std::exp(-0.25f * r) * sign(rng);
    for (size_t i = delay; i < wet.size(); ++i) wet[i] += gain * (*samples)[i - delay];
  }
  *samples = std::move(wet);
}

void AddNoise(std::vector<float>* samples, float snr_db, uint64_t seed) {
  double power = 0.0;
  for (float s : *samples) power += double(s) * s;
  power /= std::max<size_t>(samples->size(), 1);
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, std::sqrt(power / std::pow(10.0f, snr_db / 10)));
  for (float& s : *samples) s += noise(rng);
}

TimedRecording MakeRecording(const std::string& text, const SynthesisOptions& voice,
                             const RecordingConditions& conditions, uint64_t seed) {
  const Utterance u = Synthesize(text, voice);
  TimedRecording out;
  out.text = text;
  const int rate = u.audio.sample_rate;
  const size_t lead = static_cast<size_t>(conditions.lead_seconds * rate);
  const size_t tail = static_cast<size_t>(conditions.tail_seconds * rate);
  out.audio.sample_rate = rate;
  out.audio.samples.assign(lead, 0.0f);
  out.audio.samples.insert(out.audio.samples.end(), u.audio.samples.begin(), u.audio.samples.end());
  out.audio.samples.resize(out.audio.samples.size() + tail, 0.0f);
  if (conditions.echo) AddEcho(&out.audio.samples, rate, seed);
  if (conditions.snr_db > 0.0f) AddNoise(&out.audio.samples, conditions.snr_db, seed + 1);
  if (conditions.sample_rate > 0 && conditions.sample_rate != rate)
    out.audio = Resample(out.audio, conditions.sample_rate);
  const double offset = static_cast<double>(lead) / rate;
  const double duration = out.audio.Duration();
  auto add = [&](Phoneme p) {
    if (p.end <= p.start) return;
    if (!out.truth.empty() && out.truth.back().IsPause() && p.IsPause()) {
      out.truth.back().end = p.end;
    } else {
      out.truth.push_back(std::move(p));
    }
  };
  add({"", 0.0, offset, -1});
  for (const Phoneme& p : u.phonemes) add({p.ipa, p.start + offset, p.end + offset, p.word});
  add({"", out.truth.empty() ? 0.0 : out.truth.back().end, duration, -1});
  out.truth.back().end = duration;
  return out;
}

// Every fifth word replaced by another plausible one (its punctuation kept): a dialog 20% wrong.
std::string TwentyPercentWrong(const std::string& text) {
  static constexpr const char* kOthers[] = {"table",  "garden", "window", "seven", "paper",
                                            "friend", "music",  "little", "water", "doctor"};
  std::istringstream in(text);
  std::string word, out;
  int n = 0, next = 0;
  while (in >> word) {
    ++n;
    if (n % 5 == 0) {
      size_t end = word.size();
      while (end > 0 && std::ispunct(static_cast<unsigned char>(word[end - 1]))) --end;
      std::string other = kOthers[next++ % std::size(kOthers)];
      if (other == word.substr(0, end)) other = kOthers[next++ % std::size(kOthers)];
      word = other + word.substr(end);
    }
    out += (out.empty() ? "" : " ") + word;
  }
  return out;
}

void LipSyncScore::Add(const LipSyncScore& o) {
  frames += o.frames, frames_right += o.frames_right;
  bilabials += o.bilabials, bilabials_sealed += o.bilabials_sealed;
  open_vowels += o.open_vowels, open_vowels_open += o.open_vowels_open;
  silent_frames += o.silent_frames, silent_rest += o.silent_rest;
}

std::string LipSyncScore::Summary() const {
  char line[200];
  std::snprintf(line, sizeof line,
                "frames %.3f, bilabials %.3f (%d/%d), open vowels %.3f (%d/%d), silences %.3f",
                FrameAccuracy(), Bilabials(), bilabials_sealed, bilabials, OpenVowels(),
                open_vowels_open, open_vowels, Silences());
  return line;
}

LipSyncScore ScoreCues(const std::vector<MouthCue>& cues, const std::vector<Phoneme>& truth,
                       double duration) {
  LipSyncScore score = ScoreFrames(cues, truth, duration);
  for (const Phoneme& p : truth) {
    const double centre = 0.5 * (p.start + p.end);
    if (IsBilabial(p)) {
      ++score.bilabials;
      score.bilabials_sealed += AnyShapeIn(cues, centre - kWindow, centre + kWindow, "A");
    } else if (IsOpenVowel(p)) {
      ++score.open_vowels;
      const double c = OpenCentre(p);
      score.open_vowels_open += AnyShapeIn(cues, c - kWindow, c + kWindow, "CD");
    }
  }
  return score;
}

std::vector<MouthCue> CuesOf(const SpokenAnimation& spoken) {
  return MouthCues(spoken.visemes, spoken.utterance.phonemes, spoken.utterance.Duration());
}

LipSyncScore ScoreAnimation(const SpokenAnimation& spoken, const std::vector<Phoneme>& truth,
                            const Rig& rig) {
  const double duration = spoken.utterance.Duration();
  LipSyncScore score = ScoreFrames(CuesOf(spoken), truth, duration);
  const TimelineSampler sampler(spoken.timeline, rig);
  const LipGap gap(rig);
  RigParams params;
  auto gaps = [&](double centre) {  // the narrowest and widest gap within the window, mm
    double narrowest = 1e9, widest = -1e9;
    for (double t = centre - kWindow; t <= centre + kWindow + 1e-9; t += 0.005) {
      sampler.Sample(std::clamp(t, 0.0, duration), &params);
      const double mm = gap.Mm(params);
      narrowest = std::min(narrowest, mm), widest = std::max(widest, mm);
    }
    return std::pair{narrowest, widest};
  };
  for (const Phoneme& p : truth) {
    if (IsBilabial(p)) {
      ++score.bilabials;
      score.bilabials_sealed += gaps(0.5 * (p.start + p.end)).first <= gap.rest_mm() + 0.05;
    } else if (IsOpenVowel(p)) {
      ++score.open_vowels;
      score.open_vowels_open += gaps(OpenCentre(p)).second >= gap.rest_mm() + 3.0;
    }
  }
  return score;
}

std::vector<MouthCue> ParseCuesTsv(const std::string& tsv) {
  std::vector<MouthCue> cues;
  std::istringstream in(tsv);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    double t = 0.0;
    char shape = 0;
    if (std::sscanf(line.c_str(), "%lf\t%c", &t, &shape) != 2 ||
        (std::string_view("ABCDEFGHX").find(shape) == std::string_view::npos)) {
      throw Error("line " + std::to_string(number) + ": expected 'seconds<TAB>shape'");
    }
    if (!cues.empty()) cues.back().end = t;
    cues.push_back({t, t, shape});
  }
  if (!cues.empty()) cues.back().end = 1e9;  // the last shape holds to the end
  return cues;
}

}  // namespace facies::test
