#include "facies/speech/alignment.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "facies/core/error.h"

namespace facies {

void AlignmentOptions::Check() const {
  mfcc.Check();
  if (!(band > 0 && band <= 1)) throw Error("band: expected (0, 1]");
  if (!(max_length_ratio > 1)) throw Error("max_length_ratio: must be above 1");
}

double TimeWarp::operator()(double t) const {
  if (points.empty()) return t;
  if (t <= points.front().first) return points.front().second + (t - points.front().first);
  if (t >= points.back().first) return points.back().second + (t - points.back().first);
  const auto it = std::upper_bound(points.begin(), points.end(), t,
                                   [](double value, const auto& p) { return value < p.first; });
  const auto& [t1, r1] = *it;
  const auto& [t0, r0] = *(it - 1);
  return t1 > t0 ? r0 + (t - t0) / (t1 - t0) * (r1 - r0) : r0;
}

TimeWarp AlignAudio(const Audio& reference, const Audio& recording, const AlignmentOptions& options,
                    AlignmentSummary* summary) {
  options.Check();
  const auto started = std::chrono::steady_clock::now();
  const double ref_seconds = reference.Duration(), rec_seconds = recording.Duration();
  if (rec_seconds < 0.1) throw Error("the recording is too short to align (under 0.1 s)");
  if (ref_seconds < 0.1) throw Error("the transcript is too short to align");
  const double ratio = ref_seconds / rec_seconds;
  char text[256];
  if (ratio > options.max_length_ratio || ratio < 1.0 / options.max_length_ratio) {
    std::snprintf(text, sizeof text,
                  "the transcript takes %.1f s to say but the recording is %.1f s long: is it "
                  "the recording's transcript?",
                  ref_seconds, rec_seconds);
    throw Error(text);
  }
  const Eigen::MatrixXf a = Mfcc(reference, options.mfcc);
  const Eigen::MatrixXf b = Mfcc(recording, options.mfcc);
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(b.rows());

  // DTW in a band around the diagonal j = i * m / n, with the symmetric step pattern
  // (diagonal steps cost twice the local distance, so that paths of any shape compare).
  const int radius = static_cast<int>(options.band * std::max(n, m)) + std::abs(n - m) / 2 + 2;
  auto centre = [&](int i) {
    return static_cast<int>(std::lround(static_cast<double>(i) * (m - 1) / std::max(1, n - 1)));
  };
  const int width = 2 * radius + 1;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  std::vector<float> cost(static_cast<size_t>(n) * width, kInf);
  std::vector<uint8_t> step(static_cast<size_t>(n) * width,
                            0);  // 0 diagonal, 1 from i-1, 2 from j-1
  auto at = [&](int i, int j) -> long {
    const int offset = j - centre(i) + radius;
    return offset >= 0 && offset < width ? static_cast<long>(i) * width + offset : -1;
  };
  auto distance = [&](int i, int j) { return (a.row(i) - b.row(j)).norm(); };
  for (int i = 0; i < n; ++i) {
    const int from = std::max(0, centre(i) - radius), to = std::min(m - 1, centre(i) + radius);
    for (int j = from; j <= to; ++j) {
      const long here = at(i, j);
      if (here < 0) continue;
      const float d = distance(i, j);
      float best = i == 0 && j == 0 ? 0.0f : kInf;
      uint8_t how = 0;
      if (i > 0 && j > 0) {
        if (const long k = at(i - 1, j - 1); k >= 0 && cost[k] + 2 * d < best)
          best = cost[k] + 2 * d, how = 0;
      }
      if (i > 0) {
        if (const long k = at(i - 1, j); k >= 0 && cost[k] + d < best) best = cost[k] + d, how = 1;
      }
      if (j > 0) {
        if (const long k = at(i, j - 1); k >= 0 && cost[k] + d < best) best = cost[k] + d, how = 2;
      }
      if (i == 0 && j == 0) best = 2 * d;
      cost[here] = best;
      step[here] = how;
    }
  }
  const long end = at(n - 1, m - 1);
  if (end < 0 || !std::isfinite(cost[end]))
    throw Error("the recording and the transcript could not be aligned");

  // Back-track; each reference frame maps to the middle of the recording frames it matched.
  std::vector<int> low(n, m), high(n, -1);
  int i = n - 1, j = m - 1, length = 0;
  while (true) {
    low[i] = std::min(low[i], j);
    high[i] = std::max(high[i], j);
    ++length;
    if (i == 0 && j == 0) break;
    const uint8_t how = step[at(i, j)];
    if (how == 0) {
      --i, --j;
    } else if (how == 1) {
      --i;
    } else {
      --j;
    }
  }
  const double hop = options.mfcc.hop;
  const double half_frame = 0.5 * options.mfcc.frame_length;
  // The path is a staircase (runs of horizontal and vertical steps): each reference frame's
  // middle match, smoothed over +-5 frames (50 ms), then made increasing.
  std::vector<double> middle(n);
  for (int k = 0; k < n; ++k) middle[k] = 0.5 * (low[k] + high[k]);
  constexpr int kSmooth = 5;
  TimeWarp warp;
  double last = -1.0;
  for (int k = 0; k < n; ++k) {
    double sum = 0.0;
    int count = 0;
    for (int q = std::max(0, k - kSmooth); q <= std::min(n - 1, k + kSmooth); ++q, ++count)
      sum += middle[q];
    const double target = sum / count * hop + half_frame;
    const double mapped = std::max(last + 1e-4, target);
    warp.points.emplace_back(k * hop + half_frame, mapped);
    last = mapped;
  }
  // The ends: the start of one is the start of the other, and so for the ends.
  warp.points.insert(warp.points.begin(), {0.0, 0.0});
  warp.points.emplace_back(ref_seconds, std::max(last, rec_seconds));
  if (summary != nullptr) {
    summary->reference_duration = ref_seconds;
    summary->recording_duration = rec_seconds;
    summary->mean_cost = cost[end] / (n + m);
    summary->path_length = length;
    summary->seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (ratio > 1.6 || ratio < 1 / 1.6) {
      std::snprintf(text, sizeof text,
                    "the transcript's speech (%.1f s) and the recording (%.1f s) differ much in "
                    "length: check that the transcript is complete and matches",
                    ref_seconds, rec_seconds);
      summary->warnings.push_back(text);
    }
  }
  return warp;
}

Utterance AlignUtterance(const Utterance& synthetic, const Audio& recording,
                         const AlignmentOptions& options, AlignmentSummary* summary) {
  const TimeWarp warp = AlignAudio(synthetic.audio, recording, options, summary);
  Utterance out;
  out.audio = recording;
  const double duration = recording.Duration();
  for (const Phoneme& p : synthetic.phonemes) {
    Phoneme q = p;
    q.start = std::clamp(warp(p.start), 0.0, duration);
    out.phonemes.push_back(q);
  }
  for (size_t k = 0; k < out.phonemes.size(); ++k) {
    out.phonemes[k].end = k + 1 < out.phonemes.size() ? out.phonemes[k + 1].start : duration;
  }
  // The warp is increasing, so each phoneme keeps a length; guard the clamped ends.
  if (!out.phonemes.empty()) out.phonemes.front().start = 0.0;
  for (size_t k = 1; k < out.phonemes.size(); ++k) {
    out.phonemes[k].start = std::max(out.phonemes[k].start, out.phonemes[k - 1].start);
    out.phonemes[k - 1].end = out.phonemes[k].start;
  }
  for (const Word& w : synthetic.words)
    out.words.push_back({w.text, std::clamp(warp(w.start), 0.0, duration)});
  return out;
}

}  // namespace facies
