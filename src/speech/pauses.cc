#include "facies/speech/pauses.h"

#include <algorithm>
#include <cmath>

#include "facies/core/error.h"

namespace facies {

void PauseOptions::Check() const {
  if (!(min_seconds >= 0.05 && min_seconds <= 10.0))
    throw Error("min_seconds: must be in 0.05..10");
  if (!(above_floor_db >= 1.0 && above_floor_db <= 60.0))
    throw Error("above_floor_db: must be in 1..60");
  if (!(below_loud_db >= 10.0 && below_loud_db <= 120.0))
    throw Error("below_loud_db: must be in 10..120");
  if (!(margin_seconds >= 0.0 && margin_seconds < 0.5 * min_seconds))
    throw Error("margin_seconds: must be at least 0 and under half of min_seconds");
}

std::vector<std::pair<double, double>> FindPauses(const Audio& recording,
                                                  const PauseOptions& options) {
  options.Check();
  std::vector<std::pair<double, double>> pauses;
  if (recording.sample_rate <= 0 || recording.samples.empty()) return pauses;
  // 10 ms frames, each's energy over a 25 ms window around it, in dB.
  const int hop = std::max(1, recording.sample_rate / 100);
  const int window = std::max(hop, recording.sample_rate / 40);
  const size_t frames = recording.samples.size() / hop;
  if (frames < 3) return pauses;
  std::vector<double> db(frames);
  for (size_t f = 0; f < frames; ++f) {
    const size_t begin =
        f * hop + hop / 2 >= static_cast<size_t>(window / 2) ? f * hop + hop / 2 - window / 2 : 0;
    const size_t end = std::min(recording.samples.size(), begin + window);
    double sum = 0.0;
    for (size_t i = begin; i < end; ++i) sum += double(recording.samples[i]) * recording.samples[i];
    db[f] = 10.0 * std::log10(sum / std::max<size_t>(end - begin, 1) + 1e-12);
  }
  std::vector<double> sorted = db;
  std::sort(sorted.begin(), sorted.end());
  const double floor = sorted[sorted.size() / 10], loud = sorted[sorted.size() * 95 / 100];
  const double threshold = std::max({floor + options.above_floor_db, floor + 0.25 * (loud - floor),
                                     loud - options.below_loud_db});
  const size_t min_frames = static_cast<size_t>(std::ceil(options.min_seconds * 100.0));
  for (size_t f = 0; f < frames;) {
    if (db[f] >= threshold) {
      ++f;
      continue;
    }
    size_t end = f;
    while (end < frames && db[end] < threshold) ++end;
    if (end - f >= min_frames) {
      // The recording's ends need no margin: nothing is spoken beyond them.
      const double start = f == 0 ? 0.0 : f * 0.01 + options.margin_seconds;
      const double stop =
          end == frames ? recording.Duration() : end * 0.01 - options.margin_seconds;
      if (stop > start) pauses.emplace_back(start, stop);
    }
    f = end;
  }
  return pauses;
}

int CarvePauses(const std::vector<std::pair<double, double>>& pauses, Utterance* utterance) {
  if (pauses.empty()) return 0;
  constexpr double kShortest = 0.02;
  std::vector<Phoneme> out;
  auto add = [&](Phoneme p) {
    if (p.end - p.start <= 0.0) return;
    if (!out.empty() && out.back().IsPause() && p.IsPause()) {
      out.back().end = p.end;  // pauses merge
      return;
    }
    out.push_back(std::move(p));
  };
  for (const Phoneme& phoneme : utterance->phonemes) {
    double at = phoneme.start;
    for (const auto& [start, end] : pauses) {
      if (end <= at || start >= phoneme.end) continue;
      if (start > at) {
        Phoneme piece = phoneme;
        piece.start = at, piece.end = start;
        // A sliver of a phoneme before a pause is silence too.
        if (piece.end - piece.start < kShortest && !piece.IsPause())
          piece.ipa.clear(), piece.word = -1;
        add(piece);
      }
      Phoneme pause;
      pause.start = std::max(start, at), pause.end = std::min(end, phoneme.end);
      add(pause);
      at = pause.end;
    }
    if (at < phoneme.end) {
      Phoneme piece = phoneme;
      piece.start = at;
      if (piece.end - piece.start < kShortest && !piece.IsPause() && at > phoneme.start)
        piece.ipa.clear(), piece.word = -1;
      add(piece);
    }
  }
  // Tiled again: each phoneme ends where the next starts.
  for (size_t k = 1; k < out.size(); ++k) out[k - 1].end = out[k].start;
  if (!out.empty()) out.back().end = utterance->phonemes.back().end;
  utterance->phonemes = std::move(out);
  return static_cast<int>(pauses.size());
}

}  // namespace facies
