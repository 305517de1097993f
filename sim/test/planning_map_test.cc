#include "rope/sim/planning_map.h"

#include "rope/planner/certify.h"

#include "rope/sim/errors.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace rope::sim {
namespace {

struct Box {
  Eigen::Vector3d lo, hi;
};

double boxDistance(const Eigen::Vector3d& p, const Box& b) {
  return (p - p.cwiseMax(b.lo).cwiseMin(b.hi)).norm();
}

// A random map: a known cube of free voxels with random occupied voxels (and a few occupied
// clusters that octomap prunes into larger leaves), and random holes left unknown.
struct RandomMap {
  octomap::OcTree tree{0.2};
  std::vector<Box> blocked;  // every occupied or unknown finest voxel of the bounding box
  Eigen::Vector3d lo, hi;    // metric bounding box of the tree

  explicit RandomMap(std::uint32_t seed, bool unknown_is_blocked) {
    std::mt19937 rng(seed);  // test-local engine, fixed seed
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const int n = 24;
    for (int k = 0; k < n; ++k) {
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          const double r = u(rng);
          if (r < 0.01) continue;  // unknown hole
          const octomap::point3d c(0.2 * i + 0.1, 0.2 * j + 0.1, 0.2 * k + 0.1);
          tree.updateNode(c, r < 0.025, false);
        }
      }
    }
    for (int i = 0; i < 2; ++i) {  // an aligned 2x2x2 cluster, pruned to one 0.4 m leaf
      const int b = 4 + 10 * i;
      for (int d = 0; d < 8; ++d) {
        tree.updateNode(octomap::point3d(0.2 * (b + (d & 1)) + 0.1, 0.2 * (b + ((d >> 1) & 1)) + 0.1,
                                         0.2 * (b + (d >> 2)) + 0.1),
                        true, false);
      }
    }
    double x0, y0, z0, x1, y1, z1;
    tree.getMetricMin(x0, y0, z0);
    tree.getMetricMax(x1, y1, z1);
    lo = {x0, y0, z0};
    hi = {x1, y1, z1};
    for (int k = 0; k < n; ++k) {
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          const Eigen::Vector3d c(0.2 * i + 0.1, 0.2 * j + 0.1, 0.2 * k + 0.1);
          const octomap::OcTreeNode* node = tree.search(c.x(), c.y(), c.z());
          const bool b = node == nullptr ? unknown_is_blocked : tree.isNodeOccupied(node);
          if (b) blocked.push_back({c - Eigen::Vector3d::Constant(0.1), c + Eigen::Vector3d::Constant(0.1)});
        }
      }
    }
  }

  // Distance to the nearest blocked box, and to the outside of the bounds when unknown is blocked.
  [[nodiscard]] double distance(const Eigen::Vector3d& p, bool unknown_is_blocked) const {
    double best = std::numeric_limits<double>::infinity();
    for (const Box& b : blocked) best = std::min(best, boxDistance(p, b));
    if (unknown_is_blocked) {
      best = std::min(best, (p - lo).minCoeff());
      best = std::min(best, (hi - p).minCoeff());
    }
    return best;
  }
};

class PlanningMapProperty : public ::testing::TestWithParam<std::tuple<std::uint32_t, bool>> {};

TEST_P(PlanningMapProperty, NeverFreeNearBlockedSpace) {
  const auto [seed, unknown_blocked] = GetParam();
  RandomMap m(seed, unknown_blocked);
  PlanningMapOptions o;
  o.radius_m = 0.15;
  o.margin_m = 0.05;
  o.unknown_is_blocked = unknown_blocked;
  const PlanningMap map(m.tree, o);
  const planner::Bounds b = map.bounds();
  EXPECT_LT((b.min_m - m.lo).norm(), 1e-5);
  EXPECT_LT((b.max_m - m.hi).norm(), 1e-5);
  std::mt19937 rng(seed + 100);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto sample = [&] {
    return Eigen::Vector3d(b.min_m + (b.max_m - b.min_m).cwiseProduct(
                                         Eigen::Vector3d(u(rng), u(rng), u(rng))));
  };
  int free = 0;
  for (int t = 0; t < 3000; ++t) {
    const Eigen::Vector3d p = sample();
    const double truth = m.distance(p, unknown_blocked);
    ASSERT_LE(map.obstacleDistance_m(p), truth + 1e-9) << p.transpose();
    // CollisionChecker's contract: the clearance is measured to the inflated obstacles.
    ASSERT_DOUBLE_EQ(map.clearance_m(p), map.obstacleDistance_m(p) - (o.radius_m + o.margin_m)) << p.transpose();
    if (map.isFree(p)) {
      ++free;
      ASSERT_GE(truth, 0.2) << p.transpose();
    }
  }
  EXPECT_GT(free, 10);  // the property is not vacuous
  int free_segments = 0;
  for (int t = 0; t < 5000; ++t) {
    const Eigen::Vector3d a = sample();
    const Eigen::Vector3d c = a + 0.3 * (sample() - a);
    if (!map.isSegmentFree(a, c)) continue;
    ++free_segments;
    const int steps = static_cast<int>((c - a).norm() / 0.002) + 1;
    for (int s = 0; s <= steps; ++s) {
      const Eigen::Vector3d p = a + (c - a) * (static_cast<double>(s) / steps);
      ASSERT_GE(m.distance(p, unknown_blocked), 0.2 - 1e-9) << a.transpose() << " / " << c.transpose();
    }
  }
  EXPECT_GT(free_segments, 10);
}

INSTANTIATE_TEST_SUITE_P(RandomTrees, PlanningMapProperty,
                         ::testing::Combine(::testing::Values(1u, 2u, 3u),
                                            ::testing::Bool()));

// One occupied voxel in a known free cube.
octomap::OcTree singleVoxelMap(const Eigen::Vector3d& centre) {
  octomap::OcTree tree(0.1);
  for (double x = -2.95; x < 3.0; x += 0.1) {
    for (double y = -2.95; y < 3.0; y += 0.1) {
      for (double z = -2.95; z < 3.0; z += 0.1) tree.updateNode(x, y, z, false, true);
    }
  }
  tree.updateNode(centre.x(), centre.y(), centre.z(), true, true);
  tree.updateInnerOccupancy();
  return tree;
}

TEST(PlanningMapSegments, GrazingAnInflatedCornerIsRejected) {
  const octomap::OcTree tree = singleVoxelMap({0.05, 0.05, 0.05});
  PlanningMapOptions o;
  o.radius_m = 0.4;
  o.margin_m = 0.2;
  const PlanningMap map(tree, o);
  // The voxel box is [0, 0.1]^3; its corner (0.1, 0.1, 0.1). A segment along (1, -1, 0) through a
  // point at distance 0.6 - 1 mm from the corner, in the direction (1, 1, 1): the long segment's
  // endpoints and every sample 0.5 m apart are far from the voxel.
  const Eigen::Vector3d corner(0.1, 0.1, 0.1);
  const Eigen::Vector3d out = Eigen::Vector3d(1, 1, 1).normalized();
  const Eigen::Vector3d along = Eigen::Vector3d(1, -1, 0).normalized();
  const Eigen::Vector3d mid = corner + (0.6 - 1e-3) * out;
  EXPECT_FALSE(map.isSegmentFree(mid - 2.5 * along, mid + 2.5 * along));
  EXPECT_FALSE(map.isSegmentFree(mid + 2.5 * along, mid - 2.5 * along));
  // Along an edge direction too: (0, 0, 1) past the edge x = y = 0.1.
  const Eigen::Vector3d e = Eigen::Vector3d(0.1, 0.1, 0.05) +
                            (0.6 - 1e-3) * Eigen::Vector3d(1, 1, 0).normalized();
  EXPECT_FALSE(map.isSegmentFree(e - Eigen::Vector3d(0, 0, 2.5), e + Eigen::Vector3d(0, 0, 2.5)));
  // Well clear of the conservative band (two half-diagonals), the same segments are free.
  const Eigen::Vector3d far = corner + (0.6 + 0.2) * out;
  EXPECT_TRUE(map.isSegmentFree(far - 1.5 * along, far + 1.5 * along));
  EXPECT_TRUE(map.isFree(far));
  // The planner's exact certification, on the bare map (its clearance is to the inflated
  // obstacles), agrees on both.
  EXPECT_EQ(planner::certifySegmentByClearance(map, mid - 2.5 * along, mid + 2.5 * along),
            planner::Certification::kBlocked);
  EXPECT_EQ(planner::certifySegmentByClearance(map, far - 1.5 * along, far + 1.5 * along),
            planner::Certification::kFree);
  EXPECT_FALSE(map.isFree(mid));
  EXPECT_FALSE(map.isSegmentFree(mid, mid));
}

// Near a convex obstacle the bound is tight: within the interpolation's correction
// 3 h^2 / (8 r), r = D - 2 half-diagonals, of the true distance D (planning_map.cc), and smooth:
// no dip of up to a half-diagonal at every voxel border as a centre-distance cone would have.
TEST(PlanningMapBound, TightAndSmoothNearAVoxel) {
  const octomap::OcTree tree = singleVoxelMap({0.05, 0.05, 0.05});
  const PlanningMap map(tree, {});
  const Box voxel{Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(0.1)};
  const double h = 0.1, hd = 0.5 * std::sqrt(3.0) * h;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.2, 1.3);  // the voxel is nearer than the map's border
  int tested = 0;
  double worst = 0.0;
  for (int t = 0; t < 20000; ++t) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const double truth = boxDistance(p, voxel);
    if (truth < 0.3 || truth > 1.5) continue;
    ++tested;
    const double bound = map.obstacleDistance_m(p);
    ASSERT_LE(bound, truth + 1e-9) << p.transpose();
    const double allowed = 3.0 * h * h / (8.0 * (truth - 2.0 * hd)) + 1e-5;
    ASSERT_GE(bound, truth - allowed) << p.transpose();
    worst = std::max(worst, truth - bound);
  }
  EXPECT_GT(tested, 1000);
  // Along a line at 0.6 m from the voxel's face, across a dozen voxel borders, the bound stays
  // within a few millimetres of the truth.
  double dip = 0.0;
  for (double y = -0.6; y <= 0.7; y += 0.0037) {
    const Eigen::Vector3d p(0.7, y, 0.05);
    dip = std::max(dip, boxDistance(p, voxel) - map.obstacleDistance_m(p));
  }
  EXPECT_LT(dip, 0.005);
  EXPECT_LT(worst, 0.03);
}

TEST(PlanningMapSegments, OutsideBoundsIsBlocked) {
  const octomap::OcTree tree = singleVoxelMap({0.05, 0.05, 0.05});
  const PlanningMap map(tree, {});
  EXPECT_FALSE(map.isFree({10, 0, 0}));
  EXPECT_FALSE(map.isSegmentFree({2, 2, 2}, {10, 2, 2}));
  EXPECT_FALSE(map.isFree({std::nan(""), 0, 0}));
  EXPECT_DOUBLE_EQ(map.obstacleDistance_m({10, 0, 0}), 0.0);
  EXPECT_LE(map.clearance_m({10, 0, 0}), 0.0);
  // Unknown space just outside the bounds counts as blocked: the inflated border is not free.
  EXPECT_FALSE(map.isFree({2.9, 2, 2}));
  EXPECT_TRUE(map.isFree({2.0, 2, 2}));
}

TEST(PlanningMapSegments, UnknownIsBlockedOrNotAsConfigured) {
  octomap::OcTree tree(0.1);
  for (double x = -1.95; x < 2.0; x += 0.1) {
    for (double y = -1.95; y < 2.0; y += 0.1) {
      for (double z = -1.95; z < 2.0; z += 0.1) {
        if (std::abs(x) > 0.5) tree.updateNode(x, y, z, false, false);  // |x| < 0.5 left unknown
      }
    }
  }
  PlanningMapOptions o;
  o.radius_m = 0.2;
  o.margin_m = 0.1;
  EXPECT_FALSE(PlanningMap(tree, o).isSegmentFree({-1.5, 0, 0}, {1.5, 0, 0}));
  o.unknown_is_blocked = false;
  EXPECT_TRUE(PlanningMap(tree, o).isSegmentFree({-1.5, 0, 0}, {1.5, 0, 0}));
}

// Const queries from many threads at once give the answers of a sequential run.
TEST(PlanningMapThreads, ConcurrentQueriesMatchSequentialOnes) {
  RandomMap m(7, true);
  const PlanningMap map(m.tree, {0.15, 0.05, true});
  const int n = 20000;
  auto point = [&](int i) {
    const Eigen::Vector3d f((i * 0.6180339887) - std::floor(i * 0.6180339887),
                            (i * 0.7548776662) - std::floor(i * 0.7548776662),
                            (i * 0.5698402910) - std::floor(i * 0.5698402910));
    return Eigen::Vector3d(m.lo + f.cwiseProduct(m.hi - m.lo));
  };
  std::vector<char> seq(n), par(n);
  for (int i = 0; i < n; ++i) seq[i] = map.isSegmentFree(point(i), point(i + 1)) ? 1 : 0;
  std::vector<std::thread> workers;
  for (int t = 0; t < 4; ++t) {
    workers.emplace_back([&, t] {
      for (int i = t; i < n; i += 4) par[i] = map.isSegmentFree(point(i), point(i + 1)) ? 1 : 0;
    });
  }
  for (auto& w : workers) w.join();
  EXPECT_EQ(seq, par);
}

TEST(PlanningMapLoad, RoundTripAndBadFiles) {
  const octomap::OcTree tree = singleVoxelMap({0.05, 0.05, 0.05});
  // In the test's temporary directory, not wherever the binary was started.
  const std::string dir = ::testing::TempDir();
  const std::string single = dir + "planning_map_single.bt";
  const std::string missing = dir + "planning_map_missing.bt";
  const std::string garbage = dir + "planning_map_garbage.bt";
  const std::string empty_file = dir + "planning_map_empty.bt";
  ASSERT_TRUE(tree.writeBinaryConst(single));
  const auto map = PlanningMap::load(single, {});
  EXPECT_NEAR(map->resolution_m(), 0.1, 1e-12);
  EXPECT_TRUE(map->isFree({2, 2, 2}));
  EXPECT_FALSE(map->isFree({0.05, 0.05, 0.05}));
  try {
    (void)PlanningMap::load(missing, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), missing);
  }
  std::ofstream(garbage) << "not an octree\n";
  EXPECT_THROW((void)PlanningMap::load(garbage, {}), InputError);
  octomap::OcTree empty(0.1);
  ASSERT_TRUE(empty.writeBinaryConst(empty_file));
  EXPECT_THROW((void)PlanningMap::load(empty_file, {}), InputError);
  PlanningMapOptions bad;
  bad.radius_m = -1;
  EXPECT_THROW((void)PlanningMap::load(single, bad), InputError);
  bad.radius_m = std::nan("");
  EXPECT_THROW(PlanningMap(tree, bad), InputError);
}

}  // namespace
}  // namespace rope::sim
