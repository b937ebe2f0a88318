#include "facies/core/bounding_box.h"

namespace facies {

Box3f BoundingBox(const Positions& positions) {
  Box3f box;  // empty
  for (Eigen::Index v = 0; v < positions.rows(); ++v) box.extend(positions.row(v).transpose());
  return box;
}

}  // namespace facies
