#include "facies/core/kd_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace facies {
namespace {

Positions RandomPoints(int n, uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::uniform_real_distribution<float> uniform(-10.0f, 10.0f);
  Positions points(n, 3);
  for (int i = 0; i < n; ++i) points.row(i) << uniform(engine), uniform(engine), uniform(engine);
  return points;
}

// Brute force: every point's squared distance, sorted.
std::vector<std::pair<float, int>> Sorted(const Positions& points, const Vec3f& q) {
  std::vector<std::pair<float, int>> all;
  for (int i = 0; i < points.rows(); ++i)
    all.emplace_back((points.row(i).transpose() - q).squaredNorm(), i);
  std::sort(all.begin(), all.end());
  return all;
}

TEST(KdTreeTest, AgreesWithBruteForce) {
  const Positions points = RandomPoints(2000, 1);
  const KdTree tree(points);
  EXPECT_EQ(tree.size(), 2000);
  const Positions queries = RandomPoints(50, 2);
  for (int q = 0; q < queries.rows(); ++q) {
    const Vec3f query = queries.row(q);
    const auto expected = Sorted(points, query);
    const Neighbor nearest = tree.Nearest(query);
    EXPECT_EQ(nearest.index, expected[0].second);
    EXPECT_FLOAT_EQ(nearest.squared_distance, expected[0].first);
    const auto five = tree.KNearest(query, 5);
    ASSERT_EQ(five.size(), 5u);
    for (int k = 0; k < 5; ++k) EXPECT_EQ(five[k].index, expected[k].second);
    const float radius = 2.0f;
    const auto within = tree.WithinRadius(query, radius);
    const auto count = std::count_if(expected.begin(), expected.end(),
                                     [&](const auto& e) { return e.first <= radius * radius; });
    ASSERT_EQ(static_cast<long>(within.size()), count);
    for (size_t k = 1; k < within.size(); ++k) {
      EXPECT_LE(within[k - 1].squared_distance, within[k].squared_distance);
    }
  }
}

TEST(KdTreeTest, AskingForMoreThanThereAreGivesAll) {
  const KdTree tree(RandomPoints(3, 7));
  EXPECT_EQ(tree.KNearest(Vec3f::Zero(), 10).size(), 3u);
}

}  // namespace
}  // namespace facies
