#include "facies/core/kd_tree.h"

#include <nanoflann.hpp>

#include "facies/core/check.h"

namespace facies {

// nanoflann reads the points through this adaptor.
struct PointCloud {
  Positions points;
  size_t kdtree_get_point_count() const { return static_cast<size_t>(points.rows()); }
  float kdtree_get_pt(size_t index, size_t dim) const { return points(index, dim); }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

struct KdTree::Impl {
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointCloud>,
                                                   PointCloud, 3, uint32_t>;
  explicit Impl(const Positions& points)
      : cloud{points}, tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    tree.buildIndex();
  }
  PointCloud cloud;
  Tree tree;
};

KdTree::KdTree(const Positions& points) : impl_(std::make_unique<Impl>(points)) {}
KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;

int KdTree::size() const { return static_cast<int>(impl_->cloud.points.rows()); }

Neighbor KdTree::Nearest(const Vec3f& query) const {
  FACIES_CHECK(size() > 0);
  return KNearest(query, 1).front();
}

std::vector<Neighbor> KdTree::KNearest(const Vec3f& query, int k) const {
  const size_t wanted = std::min<size_t>(std::max(k, 0), impl_->cloud.kdtree_get_point_count());
  std::vector<uint32_t> indices(wanted);
  std::vector<float> distances(wanted);
  const size_t found =
      impl_->tree.knnSearch(query.data(), wanted, indices.data(), distances.data());
  std::vector<Neighbor> out(found);
  for (size_t i = 0; i < found; ++i) out[i] = {static_cast<int>(indices[i]), distances[i]};
  return out;
}

std::vector<Neighbor> KdTree::WithinRadius(const Vec3f& query, float radius) const {
  std::vector<std::pair<uint32_t, float>> matches;
  nanoflann::SearchParams params;
  params.sorted = true;
  // nanoflann's L2 adaptors take and return squared distances.
  impl_->tree.radiusSearch(query.data(), radius * radius, matches, params);
  std::vector<Neighbor> out;
  out.reserve(matches.size());
  for (const auto& [index, distance] : matches) out.push_back({static_cast<int>(index), distance});
  return out;
}

}  // namespace facies
