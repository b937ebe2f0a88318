// Axis-aligned bounds of a point set.
#pragma once

#include "facies/core/types.h"

namespace facies {

// The smallest box holding every row of `positions`; empty (isEmpty()) for no points.
Box3f BoundingBox(const Positions& positions);

}  // namespace facies
