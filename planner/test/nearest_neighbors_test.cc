#include "rope/planner/nearest_neighbors.h"

#include "rope/planner/rng.h"

#include <gtest/gtest.h>

namespace rope::planner {
namespace {

TEST(NearestNeighbors, MatchesBruteForceWhileGrowing) {
  SplitMix64 rng(42);
  NearestNeighbors nn;
  std::vector<Vec3> points;
  for (int n = 0; n < 3000; ++n) {
    const Vec3 p{rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-2, 2)};
    points.push_back(p);
    EXPECT_EQ(nn.add(p), points.size() - 1);
    if (n % 50 != 0) continue;
    for (int q = 0; q < 20; ++q) {
      const Vec3 query{rng.uniform(-12, 12), rng.uniform(-12, 12), rng.uniform(-3, 3)};
      double best = 1e300;
      for (const auto& x : points) best = std::min(best, (x - query).squaredNorm());
      const std::size_t got = nn.nearest(query);
      ASSERT_LT(got, points.size());
      EXPECT_DOUBLE_EQ((points[got] - query).squaredNorm(), best);
      std::vector<std::size_t> expected;
      for (std::size_t i = 0; i < points.size(); ++i) {
        if ((points[i] - query).norm() <= 3.0) expected.push_back(i);
      }
      EXPECT_EQ(nn.withinRadius(query, 3.0), expected);
    }
  }
  EXPECT_EQ(nn.size(), 3000u);
}

}  // namespace
}  // namespace rope::planner
