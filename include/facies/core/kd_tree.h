// Nearest-vertex queries over a point set (a k-d tree from nanoflann).
#pragma once

#include <memory>
#include <vector>

#include "facies/core/types.h"

namespace facies {

struct Neighbor {
  int index = -1;              // row in the point set
  float squared_distance = 0;  // in squared mesh units
};

// Builds the tree once over a copy of the points; queries are then O(log n) and thread-safe.
class KdTree {
 public:
  explicit KdTree(const Positions& points);
  ~KdTree();
  KdTree(KdTree&&) noexcept;
  KdTree& operator=(KdTree&&) noexcept;

  int size() const;
  // The closest point to `query`. The tree must not be empty.
  Neighbor Nearest(const Vec3f& query) const;
  // The k closest points, nearest first (fewer when the set is smaller).
  std::vector<Neighbor> KNearest(const Vec3f& query, int k) const;
  // Every point within `radius` of `query`, nearest first.
  std::vector<Neighbor> WithinRadius(const Vec3f& query, float radius) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace facies
