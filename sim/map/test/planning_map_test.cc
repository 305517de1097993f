#include "rope/sim/map/planning_map.h"

#include "rope/planner/certify.h"

#include "rope/sim/core/errors.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <memory>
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
        tree.updateNode(
            octomap::point3d(0.2 * (b + (d & 1)) + 0.1, 0.2 * (b + ((d >> 1) & 1)) + 0.1,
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
          if (b)
            blocked.push_back(
                {c - Eigen::Vector3d::Constant(0.1), c + Eigen::Vector3d::Constant(0.1)});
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
    return Eigen::Vector3d(
        b.min_m + (b.max_m - b.min_m).cwiseProduct(Eigen::Vector3d{u(rng), u(rng), u(rng)}));
  };
  int free = 0;
  for (int t = 0; t < 3000; ++t) {
    const Eigen::Vector3d p = sample();
    const double truth = m.distance(p, unknown_blocked);
    ASSERT_LE(map.obstacleDistance_m(p), truth + 1e-9) << p.transpose();
    // CollisionChecker's contract: the clearance is measured to the inflated obstacles.
    ASSERT_DOUBLE_EQ(map.clearance_m(p), map.obstacleDistance_m(p) - (o.radius_m + o.margin_m))
        << p.transpose();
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
      ASSERT_GE(m.distance(p, unknown_blocked), 0.2 - 1e-9)
          << a.transpose() << " / " << c.transpose();
    }
  }
  EXPECT_GT(free_segments, 10);
}

INSTANTIATE_TEST_SUITE_P(RandomTrees, PlanningMapProperty,
                         ::testing::Combine(::testing::Values(1u, 2u, 3u), ::testing::Bool()));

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
  const Eigen::Vector3d e =
      Eigen::Vector3d(0.1, 0.1, 0.05) + (0.6 - 1e-3) * Eigen::Vector3d(1, 1, 0).normalized();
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
    const Eigen::Vector3d p{u(rng), u(rng), u(rng)};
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

// A map whose outside is free (unknown_is_blocked false) has no padding: within half a cell of
// its faces, some of the centres the interpolation reads lie outside the grid. The bound there
// stays as tight as a cell in, and so agrees with the segments a walk passes through the band.
TEST(PlanningMapBound, TightAtTheFacesOfAMapWhoseOutsideIsFree) {
  octomap::OcTree tree(0.2);
  for (int k = 0; k < 32; ++k) {
    for (int j = 0; j < 32; ++j) {
      for (int i = 0; i < 32; ++i) {  // a wall across x in [3, 3.2]
        tree.updateNode(0.2 * i + 0.1, 0.2 * j + 0.1, 0.2 * k + 0.1, i == 15, false);
      }
    }
  }
  PlanningMapOptions o;
  o.radius_m = 0.3;
  o.margin_m = 0.35;
  o.unknown_is_blocked = false;
  const PlanningMap map(tree, o);
  const auto truth = [](const Eigen::Vector3d& p) {
    return p.x() > 3.2 ? p.x() - 3.2 : std::max(0.0, 3.0 - p.x());
  };
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> along(0.0, 6.4), band(0.0, 0.1), off(0.45, 1.1);
  // A point within half a cell of a face y or z, and its twin 16 cells in, where the wall's
  // distances (constant along y and z) are the same: the bound there is the interior's.
  const auto inBand = [&](double x, Eigen::Vector3d* twin) {
    const int face = static_cast<int>(band(rng) * 40.0);  // 0..3
    const double depth = band(rng), a = along(rng);
    const double w = face % 2 == 0 ? depth : 6.4 - depth;
    const double w_in = face % 2 == 0 ? w + 3.2 : w - 3.2;
    if (twin != nullptr)
      *twin = face < 2 ? Eigen::Vector3d(x, w_in, a) : Eigen::Vector3d(x, a, w_in);
    return face < 2 ? Eigen::Vector3d(x, w, a) : Eigen::Vector3d(x, a, w);
  };
  double worst = 0.0;
  int segments = 0;
  for (int n = 0; n < 4000; ++n) {
    const double x = 3.2 + off(rng);
    Eigen::Vector3d twin;
    const Eigen::Vector3d p = inBand(x, &twin);
    const double bound = map.obstacleDistance_m(p);
    ASSERT_LE(bound, truth(p) + 1e-9) << p.transpose();
    worst = std::max(worst, map.obstacleDistance_m(twin) - bound);
    // A segment in the band, free by the walk: every point of it is free.
    // From the band, or from up to two cells in, which the walk can step over it from.
    Eigen::Vector3d q = inBand(x + 0.1 * (band(rng) - 0.05), &twin);
    if (n % 2 == 1) q += (twin - q).normalized() * 4.0 * band(rng);
    if (!map.isSegmentFree(q, p)) continue;
    ++segments;
    for (int k = 0; k <= 50; ++k) {
      const Eigen::Vector3d y = p + (q - p) * (k / 50.0);
      ASSERT_TRUE(map.isFree(y) || map.clearance_m(y) > 0.0)
          << "free segment " << p.transpose() << " - " << q.transpose() << " has a blocked point "
          << y.transpose();
    }
  }
  EXPECT_GT(segments, 100);
  EXPECT_LT(worst, 1e-6) << "the bound within half a cell of a face is below the interior's";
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

// --- The sparse grid against the dense exact transform it replaced ---------------------------

// The dense exact transform over the whole bounding box (padded by one blocked cell when unknown
// is blocked), as the planning map computed it before its sparse grid: the reference for the
// capped values.
struct DenseReference {
  Eigen::Vector3i key0, dims;  // key of cell (0, 0, 0), cells per axis
  std::vector<float> metres;   // centre to the nearest blocked box, rounded down; inf: none

  DenseReference(const octomap::OcTree& tree, bool unknown_is_blocked) {
    const double h = tree.getResolution();
    double x0, y0, z0, x1, y1, z1;
    tree.getMetricMin(x0, y0, z0);
    tree.getMetricMax(x1, y1, z1);
    const octomap::OcTreeKey kmin = tree.coordToKey(x0 + 0.5 * h, y0 + 0.5 * h, z0 + 0.5 * h);
    const octomap::OcTreeKey kmax = tree.coordToKey(x1 - 0.5 * h, y1 - 0.5 * h, z1 - 0.5 * h);
    const int pad = unknown_is_blocked ? 1 : 0;
    for (int a = 0; a < 3; ++a) {
      key0[a] = kmin[a] - pad;
      dims[a] = kmax[a] - kmin[a] + 1 + 2 * pad;
    }
    const std::size_t n = static_cast<std::size_t>(dims.x()) * dims.y() * dims.z();
    std::vector<double> d2(n);
    for (int z = 0; z < dims.z(); ++z) {
      for (int y = 0; y < dims.y(); ++y) {
        for (int x = 0; x < dims.x(); ++x) {
          const octomap::OcTreeKey k(key0.x() + x, key0.y() + y, key0.z() + z);
          const bool inner = x >= pad && y >= pad && z >= pad && x < dims.x() - pad &&
                             y < dims.y() - pad && z < dims.z() - pad;
          const octomap::OcTreeNode* node = inner ? tree.search(k) : nullptr;
          const bool b = node == nullptr ? unknown_is_blocked : tree.isNodeOccupied(node);
          d2[index(x, y, z)] = b ? 0.0 : std::numeric_limits<double>::infinity();
        }
      }
    }
    // Brute force along each axis in turn (exact, quadratic per line; small maps only):
    // d'[x] = min_q d[q] + g(x - q), g(0) = 0, g(n) = (|n| - 1/2)^2.
    for (int axis = 0; axis < 3; ++axis) {
      const int len = dims[axis];
      std::vector<double> line(len), out(len);
      const int u = axis == 0 ? 1 : 0, w = axis == 2 ? 1 : 2;
      for (int iw = 0; iw < dims[w]; ++iw) {
        for (int iu = 0; iu < dims[u]; ++iu) {
          Eigen::Vector3i c;
          c[u] = iu;
          c[w] = iw;
          for (int q = 0; q < len; ++q) {
            c[axis] = q;
            line[q] = d2[index(c.x(), c.y(), c.z())];
          }
          for (int x = 0; x < len; ++x) {
            double best = line[x];
            for (int q = 0; q < len; ++q) {
              if (q == x || !std::isfinite(line[q])) continue;
              const double g = std::abs(x - q) - 0.5;
              best = std::min(best, line[q] + g * g);
            }
            out[x] = best;
          }
          for (int q = 0; q < len; ++q) {
            c[axis] = q;
            d2[index(c.x(), c.y(), c.z())] = out[q];
          }
        }
      }
    }
    metres.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const float f = static_cast<float>(d2[i]);
      metres[i] = std::isfinite(f)
                      ? static_cast<float>(std::sqrt(static_cast<double>(f)) * h * (1.0 - 1e-6))
                      : std::numeric_limits<float>::infinity();
    }
  }
  [[nodiscard]] std::size_t index(int x, int y, int z) const {
    return x + static_cast<std::size_t>(dims.x()) * (y + static_cast<std::size_t>(dims.y()) * z);
  }
};

// A random map over several 32^3 clusters, off the block grid: random occupied voxels, a few
// pruned clusters, random unknown holes and an unknown slab.
void randomFill(octomap::OcTree& tree, std::uint32_t seed, const Eigen::Vector3i& lo,
                const Eigen::Vector3i& hi) {
  std::mt19937 rng(seed);  // test-local engine, fixed seed
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double h = tree.getResolution();
  for (int k = lo.z(); k < hi.z(); ++k) {
    for (int j = lo.y(); j < hi.y(); ++j) {
      for (int i = lo.x(); i < hi.x(); ++i) {
        const double r = u(rng);
        if (r < 0.01 || (i > 30 && i < 34)) continue;  // unknown
        tree.updateNode(octomap::point3d((i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h), r < 0.03,
                        false);
      }
    }
  }
}

std::vector<Eigen::Vector3i> keysAround(const PlanningMap& map, const octomap::OcTree& tree,
                                        int ring) {
  const double h = map.resolution_m();
  const planner::Bounds b = map.bounds();
  const octomap::OcTreeKey lo =
      tree.coordToKey(b.min_m.x() + 0.5 * h, b.min_m.y() + 0.5 * h, b.min_m.z() + 0.5 * h);
  const octomap::OcTreeKey hi =
      tree.coordToKey(b.max_m.x() - 0.5 * h, b.max_m.y() - 0.5 * h, b.max_m.z() - 0.5 * h);
  std::vector<Eigen::Vector3i> keys;
  for (int z = lo[2] - ring; z <= hi[2] + ring; ++z) {
    for (int y = lo[1] - ring; y <= hi[1] + ring; ++y) {
      for (int x = lo[0] - ring; x <= hi[0] + ring; ++x) keys.emplace_back(x, y, z);
    }
  }
  return keys;
}

float cellAt(const PlanningMap& map, const Eigen::Vector3i& k) {
  return map.cellDistance_m(octomap::OcTreeKey(k.x(), k.y(), k.z()));
}

class PlanningMapCapped : public ::testing::TestWithParam<bool> {};

// Every stored value is min(exact distance, cap), bit for bit, inside the bounds and around them.
TEST_P(PlanningMapCapped, StoredDistancesAreTheCappedExactTransform) {
  const bool unknown_blocked = GetParam();
  octomap::OcTree tree(0.2);
  randomFill(tree, 11, {-23, -9, -5}, {41, 30, 21});
  PlanningMapOptions o;
  o.unknown_is_blocked = unknown_blocked;
  o.max_distance_m = 1.3;
  const PlanningMap map(tree, o);
  EXPECT_NEAR(map.max_distance_m(), (7 - 0.5) * 0.2, 1e-5);  // ceil(1.3 / 0.2 + 1/2) = 7 voxels
  const DenseReference ref(tree, unknown_blocked);
  const float cap = static_cast<float>(map.max_distance_m());
  std::size_t below_cap = 0, tested = 0;
  for (const Eigen::Vector3i& k : keysAround(map, tree, unknown_blocked ? 1 : 0)) {
    const Eigen::Vector3i c = k - ref.key0;
    ASSERT_TRUE((c.array() >= 0).all() && (c.array() < ref.dims.array()).all());
    const float truth = ref.metres[ref.index(c.x(), c.y(), c.z())];
    const float stored = cellAt(map, k);
    ASSERT_EQ(stored, std::min(truth, cap)) << k.transpose();
    ++tested;
    below_cap += truth > 0.0f && truth < cap;
  }
  EXPECT_GT(below_cap, tested / 4);  // not vacuous: many exact values, and capped ones
  EXPECT_LT(below_cap, tested);
  EXPECT_GT(map.stats().distance_blocks, 10u);
}

INSTANTIATE_TEST_SUITE_P(UnknownBlocked, PlanningMapCapped, ::testing::Bool());

// A map updated with the blocks that changed answers bit for bit as one rebuilt from scratch.
TEST(PlanningMapUpdate, IncrementalEqualsFromScratch) {
  for (const bool unknown_blocked : {true, false}) {
    octomap::OcTree tree(0.2);
    randomFill(tree, 21, {-20, -10, -6}, {10, 20, 14});
    PlanningMapOptions o;
    o.unknown_is_blocked = unknown_blocked;
    PlanningMap live(tree, o);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int stage = 0; stage < 4; ++stage) {
      std::vector<octomap::OcTreeKey> touched;
      // Grow the map along x, and flip voxels of the known part both ways.
      const int x0 = 10 + 12 * stage;
      for (int k = -6; k < 14; ++k) {
        for (int j = -10; j < 20; ++j) {
          for (int i = x0; i < x0 + 12; ++i) {
            const double r = u(rng);
            if (r < 0.02) continue;
            const octomap::OcTreeKey key =
                tree.coordToKey((i + 0.5) * 0.2, (j + 0.5) * 0.2, (k + 0.5) * 0.2);
            tree.updateNode(key, r < 0.04, false);
            touched.push_back(key);
          }
        }
      }
      for (int f = 0; f < 400; ++f) {
        const octomap::point3d at{static_cast<float>((-20 + 30 * u(rng)) * 0.2),
                                  static_cast<float>((-10 + 30 * u(rng)) * 0.2),
                                  static_cast<float>((-6 + 20 * u(rng)) * 0.2)};
        const octomap::OcTreeKey key = tree.coordToKey(at);
        tree.updateNode(key, static_cast<float>(u(rng) < 0.5 ? -4.0 : 4.0), false);
        touched.push_back(key);
      }
      live.update(tree, touched);
      const PlanningMap scratch(tree, o);
      ASSERT_EQ(live.bounds().min_m, scratch.bounds().min_m);
      ASSERT_EQ(live.bounds().max_m, scratch.bounds().max_m);
      EXPECT_GT(live.stats().blocks_changed, 0u);
      for (const Eigen::Vector3i& k : keysAround(scratch, tree, 3)) {
        ASSERT_EQ(cellAt(live, k), cellAt(scratch, k))
            << "stage " << stage << " key " << k.transpose();
      }
      const planner::Bounds b = scratch.bounds();
      for (int t = 0; t < 3000; ++t) {
        const Eigen::Vector3d p =
            b.min_m + b.size_m().cwiseProduct(Eigen::Vector3d{u(rng), u(rng), u(rng)});
        const Eigen::Vector3d q =
            b.min_m + b.size_m().cwiseProduct(Eigen::Vector3d{u(rng), u(rng), u(rng)});
        ASSERT_EQ(live.obstacleDistance_m(p), scratch.obstacleDistance_m(p));
        ASSERT_EQ(live.isSegmentFree(p, p + 0.2 * (q - p)),
                  scratch.isSegmentFree(p, p + 0.2 * (q - p)));
      }
    }
    // Nothing changed: nothing recomputed.
    live.update(tree, {});
    EXPECT_EQ(live.stats().clusters_computed, 0u);
  }
}

// The same grid whatever the thread count.
TEST(PlanningMapThreads, SameGridWhateverTheThreadCount) {
  octomap::OcTree tree(0.2);
  randomFill(tree, 31, {-30, -12, -6}, {40, 25, 18});
  std::unique_ptr<PlanningMap> maps[2];
  for (int t = 0; t < 2; ++t) {
    tbb::task_arena arena(t == 0 ? 1 : 4);
    arena.execute([&] { maps[t] = std::make_unique<PlanningMap>(tree, PlanningMapOptions{}); });
  }
  for (const Eigen::Vector3i& k : keysAround(*maps[0], tree, 2)) {
    ASSERT_EQ(cellAt(*maps[0], k), cellAt(*maps[1], k)) << k.transpose();
  }
}

TEST(PlanningMapOptions, CapAndInflation) {
  const octomap::OcTree tree = singleVoxelMap({0.05, 0.05, 0.05});
  PlanningMapOptions o;  // automatic cap: radius + margin + 1.4 m
  o.unknown_is_blocked = false;
  const PlanningMap map(tree, o);
  EXPECT_GE(map.max_distance_m(), 0.6 + 1.4 - 1e-5);
  EXPECT_LT(map.max_distance_m(), 0.6 + 1.4 + 0.1);
  // Beyond the cap from the voxel the bound is the cap, less a half-diagonal at most.
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(-2, -2, 2), Eigen::Vector3d(2.51, 0.03, -1.7)}) {
    EXPECT_LE(map.obstacleDistance_m(p), map.max_distance_m());
    EXPECT_GE(map.obstacleDistance_m(p), map.max_distance_m() - std::sqrt(3.0) * 0.05);
  }
  o.unknown_is_blocked = true;
  o.max_distance_m = 0.5;
  EXPECT_THROW(o.validate(), InputError);
  EXPECT_THROW(PlanningMap(tree, o), InputError);
  o.max_distance_m = std::nan("");
  EXPECT_THROW(o.validate(), InputError);
  PlanningMap changing(tree, {});
  changing.setInflation(0.4, 0.0);
  EXPECT_DOUBLE_EQ(changing.clearance_m({1, 1, 1}), changing.obstacleDistance_m({1, 1, 1}) - 0.4);
  EXPECT_THROW(changing.setInflation(1.0, 1.5), InputError);
  EXPECT_THROW(changing.setInflation(-1.0, 0.0), InputError);
  EXPECT_DOUBLE_EQ(changing.options().radius_m, 0.4);  // a refused change changes nothing
}

// isFree answers most points from a verdict per cell stored with the distances; it must agree
// with the distance bound at every inflation, including after setInflation (the flight's margin
// fallback) and back.
TEST(PlanningMap, IsFreeFollowsTheInflation) {
  octomap::OcTree tree(0.1);
  for (double x = -1.95; x < 2.0; x += 0.1) {  // voxel centres
    for (double y = -1.95; y < 2.0; y += 0.1) {
      for (double z = -1.95; z < 2.0; z += 0.1) {
        const bool wall = std::abs(x - 0.35) < 0.01 && y < 0.4;
        tree.updateNode(x, y, z, wall, true);
      }
    }
  }
  tree.updateInnerOccupancy();
  PlanningMap map(tree, {});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.9, 1.9);
  const auto agree = [&](double radius_m, double margin_m) {
    map.setInflation(radius_m, margin_m);
    const double threshold = radius_m + margin_m + 0.05 * 0.1;  // isFree's minimum excess
    std::size_t free = 0, blocked = 0;
    for (int k = 0; k < 20000; ++k) {
      const Eigen::Vector3d p{u(rng), u(rng), u(rng)};
      const bool expect = map.obstacleDistance_m(p) > threshold;
      ASSERT_EQ(map.isFree(p), expect) << p.transpose() << " at inflation " << radius_m + margin_m;
      ++(expect ? free : blocked);
    }
    EXPECT_GT(free, 1000U);
    EXPECT_GT(blocked, 1000U);
  };
  agree(0.4, 0.2);
  agree(0.4, 0.0);
  agree(0.1, 0.05);
  agree(0.4, 0.2);
}

}  // namespace
}  // namespace rope::sim

namespace rope::sim {
namespace {

// fuzz_octomap's find: 109 bytes whose single free leaf spans 4 km at 1 m. The planning map
// refuses it at its cap on known blocks, at once, instead of building minutes and GBs of it.
TEST(PlanningMapLimits, KnownSpaceBeyondTheBlockCapIsRefused) {
  const std::string path =
      std::string(ROPE_SOURCE_DIR) + "/fuzz/regressions/fuzz_octomap/one_free_leaf_4km.bt";
  try {
    (void)PlanningMap::load(path, PlanningMapOptions{});
    FAIL() << "built a planning map beyond the cap";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_known_blocks"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("one_free_leaf_4km.bt"), std::string::npos) << e.what();
  }
  PlanningMapOptions none;
  none.max_known_blocks = 0;
  EXPECT_THROW(none.validate(), InputError);
}

}  // namespace
}  // namespace rope::sim
