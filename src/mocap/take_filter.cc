#include "facies/mocap/take_filter.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "facies/core/error.h"
#include "facies/core/limits.h"

namespace facies {
namespace {

// A biquad: y[n] = b0 x[n] + b1 x[n-1] + b2 x[n-2] - a1 y[n-1] - a2 y[n-2].
struct Biquad {
  double b0, b1, b2, a1, a2;
};

// The second-order Butterworth low-pass by the bilinear transform, the cutoff pre-warped. Run
// forward and backward its gain is squared, so the cutoff is raised by Winter's correction
// (1 / 0.802 for two passes of a second-order filter) to put the -3 dB point at `cutoff_hz`.
Biquad Butterworth(double cutoff_hz, double rate) {
  const double k = std::tan(M_PI * std::min(cutoff_hz / 0.802, 0.49 * rate) / rate);
  const double q = std::sqrt(2.0);
  const double norm = 1.0 / (1.0 + q * k + k * k);
  Biquad f;
  f.b0 = k * k * norm;
  f.b1 = 2.0 * f.b0;
  f.b2 = f.b0;
  f.a1 = 2.0 * (k * k - 1.0) * norm;
  f.a2 = (1.0 - q * k + k * k) * norm;
  return f;
}

// One pass, started at rest on the first sample (no step at the start).
void Pass(const Biquad& f, std::vector<double>* x) {
  if (x->empty()) return;
  double x1 = (*x)[0], x2 = x1, y1 = x1, y2 = x1;
  for (double& v : *x) {
    const double y = f.b0 * v + f.b1 * x1 + f.b2 * x2 - f.a1 * y1 - f.a2 * y2;
    x2 = x1, x1 = v, y2 = y1, y1 = y;
    v = y;
  }
}

// Zero-phase filtering of one run, padded at both ends by its odd reflection so that the
// ends follow the signal instead of the filter's start-up.
void FilterRun(const Biquad& f, std::vector<double>* run) {
  const size_t n = run->size();
  if (n < 4) return;
  const size_t pad = std::min<size_t>(n - 1, 30);
  std::vector<double> x;
  x.reserve(n + 2 * pad);
  for (size_t i = pad; i >= 1; --i) x.push_back(2.0 * (*run)[0] - (*run)[i]);
  x.insert(x.end(), run->begin(), run->end());
  for (size_t i = 1; i <= pad; ++i) x.push_back(2.0 * (*run)[n - 1] - (*run)[n - 1 - i]);
  Pass(f, &x);
  std::reverse(x.begin(), x.end());
  Pass(f, &x);
  std::reverse(x.begin(), x.end());
  std::copy(x.begin() + pad, x.begin() + pad + n, run->begin());
}

void CheckCutoff(double cutoff_hz, double rate) {
  if (!(cutoff_hz >= 0) || !(cutoff_hz < 0.5 * rate))
    throw Error("filter: the cutoff (" + FormatNumber(cutoff_hz) +
                " Hz) must be at least 0 and below half the take's rate (" +
                FormatNumber(0.5 * rate) + " Hz)");
}

// Filters a trajectory of `frames` samples read and written through `value(frame)` (a
// reference, NaN where missing), run by run.
template <typename Get>
void FilterTrajectory(const Biquad& f, int frames, Get value) {
  std::vector<double> run;
  for (int start = 0; start < frames;) {
    if (!std::isfinite(value(start))) {
      ++start;
      continue;
    }
    int end = start;
    run.clear();
    while (end < frames && std::isfinite(value(end))) run.push_back(value(end++));
    FilterRun(f, &run);
    for (int i = start; i < end; ++i) value(i) = static_cast<float>(run[i - start]);
    start = end;
  }
}

// Fills the gaps of at most `max_gap` frames of one trajectory; returns how many samples.
template <typename Get>
int FillTrajectory(int frames, int max_gap, Get value) {
  int filled = 0;
  for (int f = 1; f < frames; ++f) {
    if (std::isfinite(value(f)) || !std::isfinite(value(f - 1))) continue;
    int end = f;  // the first valid sample after the gap
    while (end < frames && !std::isfinite(value(end))) ++end;
    if (end == frames || end - f > max_gap) {
      f = end;
      continue;
    }
    // A cubic Hermite from frame a = f - 1 to b = end with Catmull-Rom slopes (per frame)
    // from one more sample on each side where there is one.
    const int a = f - 1, b = end;
    const double span = b - a;
    const double p1 = value(a), p2 = value(b);
    const bool before = a >= 1 && std::isfinite(value(a - 1));
    const bool after = b + 1 < frames && std::isfinite(value(b + 1));
    const double m1 = span * (before ? (p2 - value(a - 1)) / (span + 1) : (p2 - p1) / span);
    const double m2 = span * (after ? (value(b + 1) - p1) / (span + 1) : (p2 - p1) / span);
    for (int i = f; i < end; ++i) {
      const double t = (i - a) / span, t2 = t * t, t3 = t2 * t;
      value(i) = static_cast<float>((2 * t3 - 3 * t2 + 1) * p1 + (t3 - 2 * t2 + t) * m1 +
                                    (-2 * t3 + 3 * t2) * p2 + (t3 - t2) * m2);
      ++filled;
    }
    f = end;
  }
  return filled;
}

int MaxGapFrames(double max_seconds, double rate) {
  if (!(max_seconds >= 0) || !std::isfinite(max_seconds))
    throw Error("gap fill: the longest gap to fill must be at least 0 seconds");
  return static_cast<int>(std::floor(max_seconds * rate + 1e-9));
}

}  // namespace

int FillShortGaps(double max_seconds, MarkerTake* take) {
  const int max_gap = MaxGapFrames(max_seconds, take->rate);
  if (max_gap == 0) return 0;
  const int markers = take->NumMarkers();
  int filled = 0;
  for (int m = 0; m < markers; ++m) {
    // A sample is missing in all three coordinates or none: fill them together.
    for (int k = 0; k < 3; ++k) {
      const int n = FillTrajectory(take->NumFrames(), max_gap, [&](int frame) -> float& {
        return take->positions[static_cast<size_t>(frame) * markers + m](k);
      });
      if (k == 0) filled += n;
    }
  }
  for (size_t i = 0; i < take->positions.size(); ++i) {
    if (take->positions[i].allFinite() && take->residuals[i] < 0) take->residuals[i] = 0.0f;
  }
  return filled;
}

int FillShortGaps(double max_seconds, LandmarkTake* take) {
  const int max_gap = MaxGapFrames(max_seconds, take->rate);
  if (max_gap == 0) return 0;
  int filled = 0;
  for (int p = 0; p < kTrackedLandmarks; ++p) {
    for (int k = 0; k < 2; ++k) {
      const int n = FillTrajectory(take->NumFrames(), max_gap, [&](int frame) -> float& {
        return take->points[static_cast<size_t>(frame) * kTrackedLandmarks + p](k);
      });
      if (k == 0) filled += n;
    }
  }
  return filled;
}

void LowPassFilter(double cutoff_hz, MarkerTake* take) {
  CheckCutoff(cutoff_hz, take->rate);
  if (cutoff_hz == 0.0) return;
  const Biquad f = Butterworth(cutoff_hz, take->rate);
  const int markers = take->NumMarkers();
  for (int m = 0; m < markers; ++m) {
    for (int k = 0; k < 3; ++k) {
      FilterTrajectory(f, take->NumFrames(), [&](int frame) -> float& {
        return take->positions[static_cast<size_t>(frame) * markers + m](k);
      });
    }
  }
}

void LowPassFilter(double cutoff_hz, LandmarkTake* take) {
  CheckCutoff(cutoff_hz, take->rate);
  if (cutoff_hz == 0.0) return;
  const Biquad f = Butterworth(cutoff_hz, take->rate);
  for (int p = 0; p < kTrackedLandmarks; ++p) {
    for (int k = 0; k < 2; ++k) {
      FilterTrajectory(f, take->NumFrames(), [&](int frame) -> float& {
        return take->points[static_cast<size_t>(frame) * kTrackedLandmarks + p](k);
      });
    }
  }
}

}  // namespace facies
