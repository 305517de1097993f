// FlatEuclideanNeighbors (src/flat_nearest_neighbors.h) answers as a brute-force search with
// the Euclidean distance does, before and after it hands its elements to OMPL's GNAT.

#include "flat_nearest_neighbors.h"

#include <ompl/util/RandomNumbers.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace rope::geometric::detail {
namespace {

using Point = std::array<double, 3>;

double distance(const Point* a, const Point* b) {
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) d2 += ((*a)[k] - (*b)[k]) * ((*a)[k] - (*b)[k]);
  return std::sqrt(d2);
}

FlatEuclideanNeighbors<const Point*> makeNeighbors(std::size_t switch_size) {
  FlatEuclideanNeighbors<const Point*> nn(
      3, [](const Point* const& p) { return p->data(); }, switch_size);
  nn.setDistanceFunction(
      [](const Point* const& a, const Point* const& b) { return distance(a, b); });
  return nn;
}

// Brute force over `alive`.
const Point* bruteNearest(const std::vector<const Point*>& alive, const Point* q) {
  const Point* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (const Point* p : alive) {
    if (distance(p, q) < best_d) {
      best_d = distance(p, q);
      best = p;
    }
  }
  return best;
}

void expectLikeBruteForce(std::size_t switch_size) {
  ompl::RNG rng(3);
  std::vector<Point> points(600);
  auto random_point = [&] {
    return Point{rng.uniformReal(0, 10), rng.uniformReal(0, 10), rng.uniformReal(0, 10)};
  };
  for (Point& p : points) p = random_point();
  std::vector<Point> queries(200);
  for (Point& p : queries) p = random_point();
  auto nn = makeNeighbors(switch_size);
  std::vector<const Point*> alive;
  for (std::size_t k = 0; k < points.size(); ++k) {
    nn.add(&points[k]);
    alive.push_back(&points[k]);
    if (k % 3 == 2) {  // remove every third point added
      EXPECT_TRUE(nn.remove(alive[alive.size() / 2]));
      alive.erase(alive.begin() + static_cast<std::ptrdiff_t>(alive.size() / 2));
    }
  }
  EXPECT_FALSE(nn.remove(&queries[0]));
  ASSERT_EQ(nn.size(), alive.size());
  std::vector<const Point*> listed;
  nn.list(listed);
  EXPECT_EQ(listed.size(), alive.size());
  for (const Point& q : queries) {
    EXPECT_EQ(nn.nearest(&q), bruteNearest(alive, &q));
    std::vector<const Point*> k5;
    nn.nearestK(&q, 5, k5);
    ASSERT_EQ(k5.size(), 5U);
    EXPECT_EQ(k5.front(), bruteNearest(alive, &q));
    for (std::size_t i = 1; i < k5.size(); ++i) {
      EXPECT_LE(distance(k5[i - 1], &q), distance(k5[i], &q));
    }
    std::vector<const Point*> within;
    nn.nearestR(&q, 1.5, within);
    std::size_t expected = 0;
    for (const Point* p : alive) expected += distance(p, &q) <= 1.5 ? 1 : 0;
    EXPECT_EQ(within.size(), expected);
  }
  nn.clear();
  EXPECT_EQ(nn.size(), 0U);
  EXPECT_THROW(static_cast<void>(nn.nearest(&queries[0])), ompl::Exception);
}

TEST(FlatEuclideanNeighbors, FindsWhatBruteForceFinds) { expectLikeBruteForce(100000); }

TEST(FlatEuclideanNeighbors, FindsWhatBruteForceFindsAfterMovingToGnat) {
  expectLikeBruteForce(64);
}

}  // namespace
}  // namespace rope::geometric::detail
