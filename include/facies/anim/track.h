// A track: one named value over time (a rig parameter, an action unit, an emotion, an ARKit
// shape), given by keys and interpolated between them.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace facies {

// How a segment runs from its key to the next one.
enum class KeyInterpolation {
  kStep,    // hold the key's value until the next key
  kLinear,  // straight line
  kCubic,   // cubic Hermite with the keys' tangents (Catmull-Rom when a tangent is not given)
  kBezier,  // the value eased by a CSS-style cubic Bezier timing curve (x1, y1, x2, y2)
};
const char* ToString(KeyInterpolation interpolation);  // "step", "linear", "cubic", "bezier"
// Throws facies::Error for an unknown name.
KeyInterpolation KeyInterpolationFromString(const std::string& name);

struct Key {
  double time = 0.0;  // seconds
  float value = 0.0f;
  KeyInterpolation interpolation = KeyInterpolation::kLinear;  // of the segment that starts here
  // Cubic: slopes in value per second leaving this key and arriving at it; NaN means
  // Catmull-Rom's (v[i+1] - v[i-1]) / (t[i+1] - t[i-1]), one-sided at the ends.
  float out_tangent = std::numeric_limits<float>::quiet_NaN();
  float in_tangent = std::numeric_limits<float>::quiet_NaN();
  // Bezier: the timing curve's control points, CSS cubic-bezier(x1, y1, x2, y2) (ease-in-out).
  float bezier[4] = {0.42f, 0.0f, 0.58f, 1.0f};

  bool operator==(const Key& other) const;
};

// A key at `time` with `value` whose segment runs with `interpolation`.
Key MakeKey(double time, float value, KeyInterpolation interpolation = KeyInterpolation::kLinear);

struct Track {
  std::string name;
  std::vector<Key> keys;  // strictly increasing times

  // The value at time t: the first key's before it, the last key's after it.
  float Evaluate(double t) const;
  // The same, starting the search from *segment (the index of the key that began the last
  // segment found) and updating it: O(1) when times come in order.
  float Evaluate(double t, size_t* segment) const;
  // Throws facies::Error "<where>: track '<name>': key <i>: ..." for keys out of order, a
  // non-finite time or value, or a Bezier x outside [0, 1].
  void Validate(const std::string& where) const;

  bool operator==(const Track&) const = default;
};

}  // namespace facies
