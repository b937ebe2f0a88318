#include "facies/anim/track.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "facies/core/error.h"
#include "facies/core/limits.h"

namespace facies {
namespace {

constexpr const char* kNames[] = {"step", "linear", "cubic", "bezier"};

bool SameFloat(float a, float b) {
  // Bit for bit (two equal NaNs), or equal values (-0 and 0).
  // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison)
  return std::memcmp(&a, &b, sizeof(float)) == 0 || a == b;
}

// The y of a CSS cubic-bezier timing curve at x in [0, 1]: solve x(u) = x for u by Newton's
// method (x(u) is monotonic for x1, x2 in [0, 1]), falling back to bisection where the slope
// vanishes, then return y(u).
float BezierEase(const float control[4], float x) {
  const float ax = 1.0f + 3.0f * (control[0] - control[2]),
              bx = 3.0f * (control[2] - 2.0f * control[0]), cx = 3.0f * control[0];
  const float ay = 1.0f + 3.0f * (control[1] - control[3]),
              by = 3.0f * (control[3] - 2.0f * control[1]), cy = 3.0f * control[1];
  auto curve_x = [&](float u) { return ((ax * u + bx) * u + cx) * u; };
  float u = x;
  for (int i = 0; i < 6; ++i) {
    const float error = curve_x(u) - x;
    if (std::abs(error) < 1e-6f) return ((ay * u + by) * u + cy) * u;
    const float slope = (3.0f * ax * u + 2.0f * bx) * u + cx;
    if (std::abs(slope) < 1e-6f) break;
    u -= error / slope;
  }
  float lo = 0.0f, hi = 1.0f;
  u = x;
  for (int i = 0; i < 30 && hi - lo > 1e-7f; ++i) {
    (curve_x(u) < x ? lo : hi) = u;
    u = 0.5f * (lo + hi);
  }
  return ((ay * u + by) * u + cy) * u;
}

}  // namespace

const char* ToString(KeyInterpolation interpolation) {
  return kNames[static_cast<int>(interpolation)];
}

KeyInterpolation KeyInterpolationFromString(const std::string& name) {
  for (int i = 0; i < 4; ++i) {
    if (name == kNames[i]) return static_cast<KeyInterpolation>(i);
  }
  throw Error("unknown interpolation '" + Excerpt(name) +
              "' (expected step, linear, cubic or bezier)");
}

Key MakeKey(double time, float value, KeyInterpolation interpolation) {
  Key key;
  key.time = time;
  key.value = value;
  key.interpolation = interpolation;
  return key;
}

bool Key::operator==(const Key& o) const {
  return time == o.time && value == o.value && interpolation == o.interpolation &&
         SameFloat(out_tangent, o.out_tangent) && SameFloat(in_tangent, o.in_tangent) &&
         std::equal(bezier, bezier + 4, o.bezier);
}

float Track::Evaluate(double t) const {
  size_t hint = 0;
  return Evaluate(t, &hint);
}

float Track::Evaluate(double t, size_t* segment) const {
  if (keys.empty()) return 0.0f;
  if (t <= keys.front().time) return keys.front().value;
  if (t >= keys.back().time) return keys.back().value;
  size_t i = *segment;
  // Frames come in order: the segment is nearly always the last one or the next.
  if (i + 1 >= keys.size() || !(keys[i].time <= t && t < keys[i + 1].time)) {
    if (i + 2 < keys.size() && keys[i + 1].time <= t && t < keys[i + 2].time) {
      ++i;
    } else {
      const auto next = std::upper_bound(
          keys.begin(), keys.end(), t, [](double time, const Key& key) { return time < key.time; });
      i = static_cast<size_t>(next - keys.begin()) - 1;
    }
  }
  *segment = i;
  const Key& a = keys[i];
  const Key& b = keys[i + 1];
  const double h = b.time - a.time;
  const float s = static_cast<float>((t - a.time) / h);
  switch (a.interpolation) {
    case KeyInterpolation::kStep:
      return a.value;
    case KeyInterpolation::kLinear:
      return a.value + s * (b.value - a.value);
    case KeyInterpolation::kBezier:
      return a.value + BezierEase(a.bezier, s) * (b.value - a.value);
    case KeyInterpolation::kCubic: {
      auto slope = [&](size_t k) {  // Catmull-Rom (one-sided at the ends)
        const size_t lo = k == 0 ? 0 : k - 1, hi = std::min(k + 1, keys.size() - 1);
        return static_cast<float>((keys[hi].value - keys[lo].value) /
                                  (keys[hi].time - keys[lo].time));
      };
      const float m0 = std::isnan(a.out_tangent) ? slope(i) : a.out_tangent;
      const float m1 = std::isnan(b.in_tangent) ? slope(i + 1) : b.in_tangent;
      const float s2 = s * s, s3 = s2 * s;
      const float hf = static_cast<float>(h);
      return (2 * s3 - 3 * s2 + 1) * a.value + (s3 - 2 * s2 + s) * hf * m0 +
             (-2 * s3 + 3 * s2) * b.value + (s3 - s2) * hf * m1;
    }
  }
  return a.value;
}

void Track::Validate(const std::string& where) const {
  for (size_t k = 0; k < keys.size(); ++k) {
    const Key& key = keys[k];
    const std::string at = where + ": track '" + name + "': key " + std::to_string(k);
    if (!std::isfinite(key.time)) throw Error(at + ": the time is not finite");
    if (!std::isfinite(key.value)) throw Error(at + ": the value is not finite");
    if (k > 0 && !(key.time > keys[k - 1].time)) {
      throw Error(at + ": time " + std::to_string(key.time) + " is not after the previous key's (" +
                  std::to_string(keys[k - 1].time) + "); keys must be in increasing time");
    }
    if (std::isinf(key.in_tangent) || std::isinf(key.out_tangent))
      throw Error(at + ": a tangent is infinite");
    if (!(key.bezier[0] >= 0 && key.bezier[0] <= 1 && key.bezier[2] >= 0 && key.bezier[2] <= 1) ||
        !std::isfinite(key.bezier[1]) || !std::isfinite(key.bezier[3])) {
      throw Error(at + ": bezier x1 and x2 must lie in [0, 1]");
    }
  }
}

}  // namespace facies
