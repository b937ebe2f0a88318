#include "facies/anim/procedural.h"

#include <cmath>
#include <random>

namespace facies {
namespace {

// Uniform in (0, 1) from a mt19937_64 stream (whose output the standard fixes), so the
// sequence is the same on every platform.
double Uniform(std::mt19937_64& engine) {
  return (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53;
}

}  // namespace

Track MakeBlinkTrack(double duration, const BlinkOptions& options) {
  std::mt19937_64 engine(options.seed);
  Track track{"au:45", {MakeKey(0.0, 0.0f)}};
  const double wait = std::max(options.mean_interval - options.min_interval, 0.0);
  double t = options.min_interval * Uniform(engine);  // the first blink comes early
  while (t + 0.3 < duration) {
    track.keys.push_back(MakeKey(t, 0.0f, KeyInterpolation::kBezier));
    track.keys.push_back(MakeKey(t + 0.07, options.intensity));
    track.keys.push_back(MakeKey(t + 0.11, options.intensity, KeyInterpolation::kBezier));
    track.keys.push_back(MakeKey(t + 0.30, 0.0f));
    t += 0.30 + options.min_interval - wait * std::log(Uniform(engine));
  }
  if (track.keys.back().time < duration) track.keys.push_back(MakeKey(duration, 0.0f));
  return track;
}

std::vector<Track> MakeSaccadeTracks(double duration, const SaccadeOptions& options) {
  std::mt19937_64 engine(options.seed);
  std::vector<Track> tracks = {
      {"eye_yaw_left", {}}, {"eye_yaw_right", {}}, {"eye_pitch_left", {}}, {"eye_pitch_right", {}}};
  float yaw = 0.0f, pitch = 0.0f;
  auto hold = [&](double t) {
    for (int i = 0; i < 4; ++i) tracks[i].keys.push_back(MakeKey(t, i < 2 ? yaw : pitch));
  };
  hold(0.0);
  double t = options.mean_interval * -std::log(Uniform(engine));
  while (t + 0.04 < duration) {
    hold(t);
    yaw = static_cast<float>(options.amplitude * (2.0 * Uniform(engine) - 1.0));
    pitch = static_cast<float>(0.6 * options.amplitude * (2.0 * Uniform(engine) - 1.0));
    hold(t + 0.04);
    t += 0.04 + std::max(0.2, options.mean_interval * -std::log(Uniform(engine)));
  }
  if (tracks[0].keys.back().time < duration) hold(duration);
  return tracks;
}

std::vector<Track> MakeIdleHeadTracks(double duration, const IdleOptions& options) {
  std::mt19937_64 engine(options.seed);
  std::vector<Track> tracks = {{"head_yaw", {}}, {"head_pitch", {}}, {"head_roll", {}}};
  for (size_t a = 0; a < tracks.size(); ++a) {
    double frequency[3], phase[3];
    for (int k = 0; k < 3; ++k) {
      frequency[k] = 0.05 + 0.25 * Uniform(engine);
      phase[k] = 2.0 * M_PI * Uniform(engine);
    }
    const float scale = options.amplitude * (a == 2 ? 0.5f : 1.0f) / 3.0f;  // roll less
    for (double t = 0.0;; t = std::min(t + 0.25, duration)) {
      double v = 0.0;
      for (int k = 0; k < 3; ++k) v += std::sin(2.0 * M_PI * frequency[k] * t + phase[k]);
      tracks[a].keys.push_back(MakeKey(t, static_cast<float>(scale * v), KeyInterpolation::kCubic));
      if (t >= duration) break;
    }
  }
  return tracks;
}

}  // namespace facies
