#include "facies/speech/coarticulation.h"

#include <algorithm>
#include <cmath>

#include "facies/core/error.h"
#include "facies/rig/expressions.h"

namespace facies {
namespace {

// How strongly each viseme holds the parameters it sets (alpha of Cohen and Massaro): the
// lips of bilabials and labiodentals cannot give way; tongue consonants are weak.
constexpr float kDominance[kNumVisemes] = {
    // sil  PP    FF    TH    DD    kk    CH    SS    nn    RR    aa    E     ih    oh    ou
    0.6f, 1.0f, 1.0f, 0.8f, 0.45f, 0.35f, 0.85f, 0.7f, 0.4f, 0.6f, 0.9f, 0.7f, 0.7f, 0.85f, 0.9f};

// The jaw of consonants made with the tongue is free: it stays where the vowels put it.
bool JawIsFree(Viseme v) {
  return v == Viseme::kDD || v == Viseme::kKk || v == Viseme::kNn || v == Viseme::kRR;
}
bool IsVowel(Viseme v) {
  return v == Viseme::kAa || v == Viseme::kE || v == Viseme::kIh || v == Viseme::kOh ||
         v == Viseme::kOu;
}
// Dominance over a parameter the viseme does not set (it still pulls toward rest, weakly).
constexpr float kOffConfig = 0.3f;

float Rms(const Audio& audio, double start, double end) {
  const auto from = static_cast<size_t>(std::max(0.0, start * audio.sample_rate));
  const auto to = std::min(audio.samples.size(), static_cast<size_t>(end * audio.sample_rate));
  if (to <= from) return 0.0f;
  double sum = 0.0;
  for (size_t i = from; i < to; ++i) sum += audio.samples[i] * audio.samples[i];
  return static_cast<float>(std::sqrt(sum / (to - from)));
}

// Keys for one curve: the first and last samples, the forced ones, and every sample that
// linear interpolation between the kept neighbours would miss by more than `tolerance`.
std::vector<Key> Simplify(const std::vector<double>& times, const std::vector<float>& values,
                          const std::vector<bool>& forced, float tolerance) {
  std::vector<Key> keys;
  const size_t n = times.size();
  keys.push_back(MakeKey(times[0], values[0]));
  size_t anchor = 0;
  for (size_t i = 1; i + 1 < n; ++i) {
    // Would a segment from the anchor to i + 1 reproduce every sample in between?
    // Runs are capped so that long still stretches cost O(n), not O(n^2).
    bool fits = !forced[i] && i - anchor < 64;
    for (size_t j = anchor + 1; fits && j <= i; ++j) {
      const double u = (times[j] - times[anchor]) / (times[i + 1] - times[anchor]);
      const double line = values[anchor] + u * (values[i + 1] - values[anchor]);
      fits = std::abs(line - values[j]) <= tolerance;
    }
    if (!fits) {
      keys.push_back(MakeKey(times[i], values[i]));
      anchor = i;
    }
  }
  if (n > 1) keys.push_back(MakeKey(times[n - 1], values[n - 1]));
  return keys;
}

}  // namespace

void CoarticulationOptions::Check() const {
  auto positive = [](double value, const char* field) {
    if (!(value > 0) || !std::isfinite(value))
      throw Error(std::string(field) + ": must be positive, got " + std::to_string(value));
  };
  positive(anticipation_rate, "anticipation_rate");
  positive(carryover_rate, "carryover_rate");
  positive(exponent, "exponent");
  positive(max_jaw_speed, "max_jaw_speed");
  positive(max_lip_speed, "max_lip_speed");
  positive(sample_rate, "sample_rate");
  if (!(hold >= 0)) throw Error("hold: must not be negative");
  if (!(seal_hold >= 0 && seal_hold <= 0.2)) throw Error("seal_hold: expected 0..0.2 s");
  if (!(emphasis >= 0 && emphasis <= 2)) throw Error("emphasis: expected 0..2");
  if (!(key_tolerance >= 0)) throw Error("key_tolerance: must not be negative");
}

std::vector<RigParams> VisemeTargets(const Rig& rig) {
  std::vector<RigParams> out;
  for (const std::string& name : VisemeNames()) {
    const bool defined = std::any_of(rig.spec().visemes.begin(), rig.spec().visemes.end(),
                                     [&](const auto& entry) { return entry.first == name; });
    if (!defined) {
      throw Error("rig '" + rig.spec().name + "': visemes." + name +
                  ": missing (a rig that speaks defines all 15 visemes; docs/formats.md)");
    }
    ExpressionBuilder builder(rig);
    builder.AddViseme(name, 1.0f);
    out.push_back(builder.Finish());
  }
  return out;
}

Layer Coarticulate(const VisemeSequence& visemes, const Audio& audio, const Rig& rig,
                   const CoarticulationOptions& options) {
  options.Check();
  const std::vector<RigParams> targets = VisemeTargets(rig);
  const int num_params = static_cast<int>(rig.params().size());
  std::vector<int> used;  // the parameters any viseme moves
  for (int p = 0; p < num_params; ++p) {
    for (const RigParams& target : targets) {
      if (target.values[p] != 0.0f) {
        used.push_back(p);
        break;
      }
    }
  }
  const int jaw = rig.FindParam(kJawOpen);
  std::vector<bool> opens_lips(num_params, false);
  for (const std::string& name : options.lip_opening) {
    if (const int p = rig.FindParam(name); p >= 0) opens_lips[p] = true;
  }
  const std::vector<VisemeSegment>& segments = visemes.segments;
  double duration = audio.Duration();
  for (const VisemeSegment& s : segments) duration = std::max(duration, s.end);

  // Emphasis: each vowel's loudness against the median vowel's.
  std::vector<float> scale(segments.size(), 1.0f);
  if (options.emphasis > 0 && !audio.samples.empty()) {
    std::vector<float> loudness;
    for (size_t s = 0; s < segments.size(); ++s) {
      if (IsVowel(segments[s].viseme))
        loudness.push_back(Rms(audio, segments[s].start, segments[s].end));
    }
    if (!loudness.empty()) {
      std::vector<float> sorted = loudness;
      std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
      const float median = sorted[sorted.size() / 2];
      for (size_t s = 0, v = 0; s < segments.size() && median > 0; ++s) {
        if (!IsVowel(segments[s].viseme)) continue;
        const float relative = loudness[v++] / median;
        scale[s] = std::clamp(1.0f + options.emphasis * (relative - 1.0f), 0.75f, 1.3f);
      }
    }
  }

  // Sample times: a uniform grid, plus the centres of constrained segments (kept as keys).
  std::vector<double> times;
  const int steps = std::max(1, static_cast<int>(std::ceil(duration * options.sample_rate)));
  for (int i = 0; i <= steps; ++i) times.push_back(std::min(duration, i / options.sample_rate));
  std::vector<double> pinned;
  if (options.constraints) {
    for (const VisemeSegment& s : segments) {
      if (s.viseme == Viseme::kPP || s.viseme == Viseme::kFF) pinned.push_back(s.Centre());
    }
  }
  times.insert(times.end(), pinned.begin(), pinned.end());
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end(),
                          [](double a, double b) { return std::abs(a - b) < 1e-6; }),
              times.end());
  std::vector<bool> forced(times.size(), false);
  for (double t : pinned) {
    const size_t i = std::lower_bound(times.begin(), times.end(), t - 1e-6) - times.begin();
    if (i < times.size()) forced[i] = true;
  }

  // Dominance-weighted targets (Cohen and Massaro 1993).
  const double reach =
      std::max(std::pow(-std::log(1e-4) / options.anticipation_rate, 1.0 / options.exponent),
               std::pow(-std::log(1e-4) / options.carryover_rate, 1.0 / options.exponent));
  std::vector<std::vector<float>> curves(used.size(), std::vector<float>(times.size(), 0.0f));
  std::vector<double> num(used.size()), den(used.size());
  size_t first = 0;
  for (size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    while (first < segments.size() && segments[first].end + options.hold < t - reach) ++first;
    std::fill(num.begin(), num.end(), 0.0);
    std::fill(den.begin(), den.end(), 0.0);
    for (size_t s = first; s < segments.size() && segments[s].start - options.hold <= t + reach;
         ++s) {
      const VisemeSegment& segment = segments[s];
      const double half = std::max(0.0, 0.5 * (segment.end - segment.start) - options.hold);
      const double core_from = segment.Centre() - half, core_to = segment.Centre() + half;
      double tau = 0.0, theta = options.anticipation_rate;
      if (t < core_from) {
        tau = core_from - t;
      } else if (t > core_to) {
        tau = t - core_to;
        theta = options.carryover_rate;
      }
      const double power = options.exponent == 1.0 ? tau : std::pow(tau, options.exponent);
      const double d = kDominance[static_cast<int>(segment.viseme)] * std::exp(-theta * power);
      if (d < 1e-6) continue;
      const RigParams& target = targets[static_cast<int>(segment.viseme)];
      for (size_t k = 0; k < used.size(); ++k) {
        const int p = used[k];
        float value = target.values[p];
        double weight = d;
        if (segment.viseme != Viseme::kSil && value == 0.0f) weight *= kOffConfig;
        if (p == jaw) {
          if (JawIsFree(segment.viseme)) weight *= 0.4;
          value *= scale[s];
        }
        num[k] += weight * value;
        den[k] += weight;
      }
    }
    for (size_t k = 0; k < used.size(); ++k)
      curves[k][i] = den[k] > 0 ? static_cast<float>(num[k] / den[k]) : 0.0f;
  }

  // Hard constraints: envelopes around each bilabial and labiodental centre that reach the
  // viseme's value there and open no faster than the lips and jaw can move.
  if (options.constraints) {
    for (const VisemeSegment& s : segments) {
      const bool bilabial = s.viseme == Viseme::kPP;
      if (!bilabial && s.viseme != Viseme::kFF) continue;
      const RigParams& target = targets[static_cast<int>(s.viseme)];
      const double centre = s.Centre();
      for (size_t k = 0; k < used.size(); ++k) {
        const int p = used[k];
        const float goal = target.values[p];
        const double speed = p == jaw ? options.max_jaw_speed : options.max_lip_speed;
        // What the sound needs at least (lip pressure, the lower lip raised) ...
        // Beyond the parameter's range over the speed an envelope cannot bind: only the
        // samples within that reach of the centre are visited.
        const RigParam& param = rig.params()[p];
        const double hold = bilabial ? options.seal_hold : 0.0;
        const double reach = hold + (param.max - param.min) / speed;
        const size_t from =
            std::lower_bound(times.begin(), times.end(), centre - reach) - times.begin();
        const size_t to =
            std::upper_bound(times.begin(), times.end(), centre + reach) - times.begin();
        if (goal > 0.0f && p != jaw) {
          for (size_t i = from; i < to; ++i) {
            const float floor = static_cast<float>(
                goal - speed * std::max(0.0, std::abs(times[i] - centre) - hold));
            curves[k][i] = std::max(curves[k][i], floor);
          }
        }
        // ... and at most (what parts the lips: all of it for a bilabial, the jaw for f/v).
        if ((bilabial && opens_lips[p]) || p == jaw) {
          for (size_t i = from; i < to; ++i) {
            const float ceiling = static_cast<float>(
                goal + speed * std::max(0.0, std::abs(times[i] - centre) - hold));
            curves[k][i] = std::min(curves[k][i], ceiling);
          }
        }
      }
    }
    // The jaw's speed limit: a slew-rate limiter forward and backward. Each envelope above
    // has a slope within the limit, so the limiter keeps them.
    for (size_t k = 0; k < used.size(); ++k) {
      if (used[k] != jaw) continue;
      std::vector<float>& y = curves[k];
      for (size_t i = 1; i < y.size(); ++i) {
        const float step = static_cast<float>(options.max_jaw_speed * (times[i] - times[i - 1]));
        y[i] = std::clamp(y[i], y[i - 1] - step, y[i - 1] + step);
      }
      for (size_t i = y.size() - 1; i-- > 0;) {
        const float step = static_cast<float>(options.max_jaw_speed * (times[i + 1] - times[i]));
        y[i] = std::clamp(y[i], y[i + 1] - step, y[i + 1] + step);
      }
    }
  }

  Layer layer;
  layer.name = "speech";
  layer.mode = LayerMode::kOverride;
  for (size_t k = 0; k < used.size(); ++k) {
    const RigParam& param = rig.params()[used[k]];
    for (float& v : curves[k]) v = std::clamp(v, param.min, param.max);
    layer.tracks.push_back({param.name, Simplify(times, curves[k], forced, options.key_tolerance)});
  }
  return layer;
}

}  // namespace facies

namespace facies {

Timeline SpeechTimeline(const Utterance& utterance, const VisemeSequence& visemes, const Rig& rig,
                        const CoarticulationOptions& options) {
  Timeline timeline;
  timeline.duration = utterance.Duration();
  timeline.fps = 30.0;
  timeline.layers.push_back(Coarticulate(visemes, utterance.audio, rig, options));
  return timeline;
}

}  // namespace facies
