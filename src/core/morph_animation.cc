#include "facies/core/morph_animation.h"

#include "facies/core/error.h"
#include "facies/core/limits.h"

namespace facies {

const char* ToString(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::kStep:
      return "STEP";
    case Interpolation::kLinear:
      return "LINEAR";
    case Interpolation::kCubicSpline:
      return "CUBICSPLINE";
  }
  return "LINEAR";
}

Interpolation InterpolationFromString(const std::string& name) {
  for (Interpolation i :
       {Interpolation::kStep, Interpolation::kLinear, Interpolation::kCubicSpline}) {
    if (name == ToString(i)) return i;
  }
  throw Error("unknown interpolation '" + Excerpt(name) +
              "' (expected STEP, LINEAR or CUBICSPLINE)");
}

}  // namespace facies
