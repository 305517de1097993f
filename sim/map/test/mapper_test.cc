#include "rope/sim/map/mapper.h"

#include "rope/sim/testing/perception_scenes.h"
#include "rope/sim/core/atomic_file.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/perception/lidar.h"

#include <gtest/gtest.h>

#include <limits>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <set>
#include <sstream>
#include <tuple>

namespace rope::sim {
namespace {

using test::fixedPose;

Lidar testLidar(int columns = 512) {
  LidarSpec spec = lidarPreset("os1-64");
  spec.columns = columns;
  LidarMount mount;
  mount.tilt_deg = 60.0;
  mount.spin_rate_hz = 1.0;
  return Lidar(spec, mount, 5);
}

using LeafMap = std::map<std::tuple<std::uint16_t, std::uint16_t, std::uint16_t, unsigned>, float>;
LeafMap leaves(const octomap::OcTree& t) {
  LeafMap m;
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey k = it.getKey();
    m[{k[0], k[1], k[2], it.getDepth()}] = it->getLogOdds();
  }
  return m;
}

// Finest-level keys of the occupied leaves.
std::set<std::tuple<int, int, int>> occupiedKeys(const octomap::OcTree& t) {
  std::set<std::tuple<int, int, int>> s;
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
    if (!t.isNodeOccupied(*it)) continue;
    const int span = 1 << (t.getTreeDepth() - it.getDepth());
    const octomap::OcTreeKey k =
        t.coordToKey(it.getCoordinate() -
                     octomap::point3d(1, 1, 1) * (0.5f * it.getSize() - 0.5f * t.getResolution()));
    for (int z = 0; z < span; ++z)
      for (int y = 0; y < span; ++y)
        for (int x = 0; x < span; ++x) s.insert({k[0] + x, k[1] + y, k[2] + z});
  }
  return s;
}

// With no end margin and no protection, the mapper must give exactly the tree octomap's own
// insertPointCloud gives (same keys, same log-odds, same pruning), sweep after sweep, with and
// without discretisation.
class MapperVsOctomap : public ::testing::TestWithParam<bool> {};

TEST_P(MapperVsOctomap, SameTreeAsInsertPointCloudWithoutGrazingGuards) {
  const bool discretize = GetParam();
  auto scene = test::boxRoom({5.0, 4.0, 3.0});
  const Lidar lidar = testLidar(256);
  MapperOptions o;
  o.resolution_m = 0.2;
  o.end_margin_m = 0.0;
  o.protect_voxels = 0;
  o.discretize = discretize;
  o.skip_saturated = false;  // rays traced whole, as insertPointCloud traces them
  Mapper mapper(o);
  octomap::OcTree reference(0.2);
  // Eight sweeps: voxels seen from every stop reach the clamping bounds (five misses), so the
  // skipped saturated updates and the pruning of clamped free space are exercised too.
  const Eigen::Vector3d stops[] = {{0, 0, 0}, {1.5, -1.0, 0.5}, {-2.0, 2.0, -1.0}, {0.2, 0, 0}};
  for (int k = 0; k < 8; ++k) {
    const Sweep s = lidar.scan(scene->target(), fixedPose(stops[k % 4]), 0.1 * k, k);
    ASSERT_EQ(s.returns(), s.rays());
    mapper.insert(s);
    octomap::Pointcloud cloud;
    for (std::size_t i = 0; i < s.rays(); ++i) {
      const Eigen::Vector3f p = s.point(i);
      cloud.push_back(p.x(), p.y(), p.z());
    }
    const Eigen::Vector3f o3 = s.origins[0];
    reference.insertPointCloud(cloud, octomap::point3d(o3.x(), o3.y(), o3.z()), -1.0, false,
                               discretize);
    ASSERT_EQ(leaves(mapper.tree()), leaves(reference)) << "after sweep " << k;
  }
  EXPECT_EQ(mapper.tree().size(), reference.size());
  std::size_t clamped = 0;
  for (auto it = reference.begin_leafs(), end = reference.end_leafs(); it != end; ++it) {
    clamped += it->getLogOdds() <= reference.getClampingThresMinLog() && it.getDepth() < 16;
  }
  EXPECT_GT(clamped, 10u);  // pruned leaves of clamped free space exist
}

INSTANTIATE_TEST_SUITE_P(Discretize, MapperVsOctomap, ::testing::Bool());

TEST(Mapper, IdenticalWhateverTheThreadCount) {
  auto scene = test::cylinder(6.0, -10, 10);
  const Lidar lidar = testLidar();
  std::string bytes[3];
  const int threads[] = {1, 2, 4};
  for (int t = 0; t < 3; ++t) {
    MapperOptions o;
    o.threads = threads[t];
    Mapper mapper(o);
    // Seven sweeps, so that the cells around the sensor reach the free clamp and the later rays
    // skip them.
    for (int k = 0; k < 7; ++k) {
      mapper.insert(lidar.scan(scene->target(), fixedPose({0.1 * k, 0, 0.3 * k}), 0.1 * k, k));
    }
    std::ostringstream out;
    mapper.tree().writeBinaryConst(out);
    bytes[t] = out.str();
  }
  EXPECT_EQ(bytes[0], bytes[1]);
  EXPECT_EQ(bytes[0], bytes[2]);
}

// Rays that skip the cells already wholly at the free clamp give the map of rays traced whole:
// the same occupied voxels and the same log-odds everywhere but at most a few voxels where a ray
// passes within rounding of a voxel corner next to a skipped cell; and they skip work once the
// room's middle is clamped.
TEST(Mapper, SkippingSaturatedCellsKeepsTheMap) {
  auto scene = test::boxRoom({8.0, 6.0, 4.0}, 4, 0.35);
  LidarSpec spec = lidarPreset("os1-64");
  spec.columns = 512;
  LidarMount mount;  // the scenarios' mount: the fan vertical, turning about the vertical
  mount.tilt_deg = 90.0;
  mount.spin_rate_hz = 0.5;
  const Lidar lidar(spec, mount, 5);
  MapperOptions o;
  o.resolution_m = 0.2;
  MapperOptions whole = o;
  whole.skip_saturated = false;
  Mapper skipping(o), tracing(whole);
  std::size_t free_skipping = 0, free_tracing = 0;
  for (int k = 0; k < 40; ++k) {  // 4 s: two turns of the mount, drifting 3 m
    const Eigen::Vector3d at(-1.5 + 0.075 * k, 0.5 * std::sin(0.3 * k), 0.3 * std::cos(0.2 * k));
    const Sweep s = lidar.scan(scene->target(), fixedPose(at), 0.1 * k, k);
    free_skipping += skipping.insert(s).free_updates;
    free_tracing += tracing.insert(s).free_updates;
  }
  EXPECT_EQ(occupiedKeys(skipping.tree()), occupiedKeys(tracing.tree()));
  octomap::OcTree a(skipping.tree()), b(tracing.tree());
  a.expand();
  b.expand();
  const LeafMap la = leaves(a), lb = leaves(b);
  std::size_t differ = 0;
  for (const auto& [key, value] : la) {
    const auto it = lb.find(key);
    differ += it == lb.end() || it->second != value;
  }
  for (const auto& [key, value] : lb) differ += la.count(key) == 0;
  EXPECT_LE(differ, 1 + la.size() / 10000) << "of " << la.size() << " voxels";
  // Cells next to the walls never saturate, so a room this small saves a fifth (a stope's interior,
  // far more: rope_bench_perception's mapping flight).
  EXPECT_LT(free_skipping, free_tracing * 9 / 10) << "the skipped cells saved too little";
  std::printf("voxels %zu, differing %zu; free updates %zu skipping, %zu tracing whole\n",
              la.size(), differ, free_skipping, free_tracing);
}

// Occupied voxels of one sweep agree with insertPointCloud's (the guards change only free space),
// and with the guards on, little of the free volume lies behind the walls.
TEST(Mapper, GrazingGuardsKeepFreeSpaceOutOfTheRock) {
  const double yaw = 0.35;  // walls across the voxel grid
  auto scene = test::boxRoom({5.0, 4.0, 3.0}, 4, yaw);
  const Lidar lidar = testLidar();
  for (const double res : {0.1, 0.2}) {
    MapperOptions o;
    o.resolution_m = res;
    Mapper mapper(o);
    octomap::OcTree plain(res);
    const Eigen::Vector3d stops[] = {{0, 0, 0}, {3.0, -2.0, 1.0}, {-3.5, 2.5, -1.5}};
    for (int k = 0; k < 3; ++k) {
      const Sweep s = lidar.scan(scene->target(), fixedPose(stops[k]), 0.1 * k, k);
      mapper.insert(s);
      octomap::Pointcloud cloud;
      for (std::size_t i = 0; i < s.rays(); ++i)
        cloud.push_back(s.point(i).x(), s.point(i).y(), s.point(i).z());
      plain.insertPointCloud(
          cloud, octomap::point3d(s.origins[0].x(), s.origins[0].y(), s.origins[0].z()));
      if (k == 0) {
        const auto a = occupiedKeys(mapper.tree());
        const auto b = occupiedKeys(plain);
        std::size_t common = 0;
        for (const auto& key : a) common += b.count(key);
        EXPECT_GT(static_cast<double>(common) / static_cast<double>(a.size() + b.size() - common),
                  0.99);
      }
    }
    auto rock_fraction = [&](const octomap::OcTree& t) {
      double free = 0, rock = 0;
      for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
        if (t.isNodeOccupied(*it)) continue;
        const double v = std::pow(it.getSize(), 3);
        free += v;
        const octomap::point3d w = it.getCoordinate();
        const Eigen::Vector3d c = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()) *
                                  Eigen::Vector3d(w.x(), w.y(), w.z());
        if (std::abs(c.x()) > 5.0 || std::abs(c.y()) > 4.0 || std::abs(c.z()) > 3.0) rock += v;
      }
      return rock / free;
    };
    const double ours = rock_fraction(mapper.tree());
    const double theirs = rock_fraction(plain);
    EXPECT_LT(ours, 0.005) << "resolution " << res;
    EXPECT_LT(ours, theirs) << "resolution " << res;
    std::printf("resolution %.1f: free volume in rock %.3f%% (plain insertPointCloud %.3f%%)\n",
                res, 100 * ours, 100 * theirs);
    const MapVolumes v = mapVolumes(mapper.tree());
    EXPECT_GT(v.free_m3, 0.3 * 10 * 8 * 6);
    EXPECT_LT(v.free_m3, 10 * 8 * 6);
  }
}

// Every finest voxel whose state (unknown, free, occupied) changed in an insert lies in a block
// that blocksUpdatedSince names.
TEST(Mapper, BlocksUpdatedSinceCoverEveryChangedVoxel) {
  auto scene = test::boxRoom({5.0, 4.0, 3.0}, 4, 0.35);
  const Lidar lidar = testLidar(256);
  MapperOptions o;
  o.resolution_m = 0.2;
  Mapper mapper(o);
  using Key = std::tuple<int, int, int>;
  const auto states = [](const octomap::OcTree& t) {
    std::map<Key, bool> m;  // finest key -> occupied
    for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
      const int span = 1 << (t.getTreeDepth() - it.getDepth());
      const octomap::OcTreeKey k = it.getKey();
      const int off = span > 1 ? span / 2 : 0;
      for (int z = 0; z < span; ++z)
        for (int y = 0; y < span; ++y)
          for (int x = 0; x < span; ++x)
            m[{k[0] - off + x, k[1] - off + y, k[2] - off + z}] = t.isNodeOccupied(*it);
    }
    return m;
  };
  const Eigen::Vector3d stops[] = {{0, 0, 0}, {3.0, -2.0, 1.0}, {-3.5, 2.5, -1.5}, {0, 0, 0}};
  EXPECT_TRUE(mapper.blocksUpdatedSince(0).empty());
  for (int k = 0; k < 4; ++k) {
    const auto before = states(mapper.tree());
    const std::uint64_t stamp = mapper.inserts();
    mapper.insert(lidar.scan(scene->target(), fixedPose(stops[k]), 0.1 * k, k));
    EXPECT_EQ(mapper.inserts(), stamp + 1);
    const auto after = states(mapper.tree());
    const auto blocks = mapper.blocksUpdatedSince(stamp);
    std::set<Key> named;
    for (const octomap::OcTreeKey& b : blocks) {
      EXPECT_EQ(b[0] % 16, 0);
      EXPECT_EQ(b[1] % 16, 0);
      EXPECT_EQ(b[2] % 16, 0);
      named.insert({b[0] / 16, b[1] / 16, b[2] / 16});
    }
    std::size_t changed = 0;
    for (const auto& [key, occupied] : after) {
      const auto was = before.find(key);
      if (was != before.end() && was->second == occupied) continue;
      ++changed;
      const auto [x, y, z] = key;
      ASSERT_EQ(named.count({x / 16, y / 16, z / 16}), 1u) << x << " " << y << " " << z;
    }
    EXPECT_GT(changed, 0u);
    EXPECT_EQ(before.size() <= after.size(), true);  // voxels are never forgotten
  }
  // Since the start: every block that ever held an update, and no more than the last call's
  // blocks since the last insert.
  EXPECT_GE(mapper.blocksUpdatedSince(0).size(), mapper.blocksUpdatedSince(3).size());
  EXPECT_TRUE(mapper.blocksUpdatedSince(4).empty());
}

// One OS1-64 sweep (128 columns) from the origin over a square floor 2 m below, `half` metres
// either side.
Sweep floorSweep(double half) {
  test::Scene floor;
  const int a = floor.addVertex({-half, -half, -2}), b = floor.addVertex({half, -half, -2}),
            c = floor.addVertex({half, half, -2}), d = floor.addVertex({-half, half, -2});
  floor.addQuad(a, b, c, d);
  floor.build();
  LidarSpec spec = lidarPreset("os1-64");
  spec.columns = 128;
  return Lidar(spec, {}, 1).scan(floor.target(), fixedPose({0, 0, 0}), 0, 0);
}

TEST(Mapper, RaysWithoutReturnClearUpToTheConfiguredRange) {
  // A floor only: upward rays return nothing.
  const Sweep s = floorSweep(50.0);
  ASSERT_GT(s.returns(), 0u);
  ASSERT_LT(s.returns(), s.rays());
  MapperOptions o;
  o.resolution_m = 0.2;
  o.max_clear_range_m = 6.0;
  Mapper mapper(o);
  mapper.insert(s);
  // The top beam (+16.6 deg) of column 0 has no return.
  const std::size_t top = static_cast<std::size_t>(s.beams - 1);
  ASSERT_FALSE(s.hasReturn(top));
  const Eigen::Vector3f dir = s.directions[top];
  auto at = [&](double r) {
    const Eigen::Vector3f p = r * dir;
    return mapper.tree().search(p.x(), p.y(), p.z());
  };
  ASSERT_NE(at(5.0), nullptr);
  EXPECT_FALSE(mapper.tree().isNodeOccupied(at(5.0)));
  EXPECT_EQ(at(7.0), nullptr);
}

TEST(Mapper, FreeSpaceIsClearedOnlyInsideTheRegion) {
  // A floor only, as if the rest of the mine were open: rays leave through the opening.
  test::Scene floor;
  const int a = floor.addVertex({-50, -50, -2}), b = floor.addVertex({50, -50, -2}),
            c = floor.addVertex({50, 50, -2}), d = floor.addVertex({-50, 50, -2});
  floor.addQuad(a, b, c, d);
  floor.build();
  LidarSpec spec = lidarPreset("os1-64");
  spec.columns = 256;
  LidarMount mount;
  mount.tilt_deg = 60.0;
  const Sweep s = Lidar(spec, mount, 1).scan(floor.target(), fixedPose({0, 0, 0}), 0, 0);
  const Eigen::AlignedBox3d region(Eigen::Vector3d(-3, -4, -2.5), Eigen::Vector3d(5, 3, 1.5));
  MapperOptions o;
  o.resolution_m = 0.2;
  o.max_clear_range_m = 20.0;
  o.clear_region = region;
  std::size_t free_leaves = 0, hits_outside = 0;
  LeafMap first;
  for (int threads : {1, 2}) {
    o.threads = threads;
    Mapper mapper(o);
    mapper.insert(s);
    const auto& t = mapper.tree();
    free_leaves = hits_outside = 0;
    for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
      const octomap::point3d p = it.getCoordinate();
      const Eigen::Vector3d centre(p.x(), p.y(), p.z());
      if (t.isNodeOccupied(*it)) {
        hits_outside += region.contains(centre) ? 0 : 1;
        continue;
      }
      ++free_leaves;
      EXPECT_TRUE(region.contains(centre)) << centre.transpose() << " size " << it.getSize();
    }
    if (threads == 1) {
      first = leaves(t);
    } else {
      EXPECT_EQ(leaves(t), first);  // deterministic whatever the thread count
    }
  }
  EXPECT_GT(free_leaves, 100u);
  EXPECT_GT(hits_outside, 100u);  // the floor beyond the region is still mapped as hit
  // Without the region, free space reaches far outside it.
  o.clear_region.reset();
  Mapper open(o);
  open.insert(s);
  std::size_t outside = 0;
  for (auto it = open.tree().begin_leafs(), end = open.tree().end_leafs(); it != end; ++it) {
    const octomap::point3d p = it.getCoordinate();
    if (!open.tree().isNodeOccupied(*it) &&
        !region.contains(Eigen::Vector3d(p.x(), p.y(), p.z()))) {
      ++outside;
    }
  }
  EXPECT_GT(outside, 100u);
}

TEST(Mapper, SaveWritesAReadableBinaryOctoMap) {
  auto scene = test::sphere(5.0);
  Mapper mapper({});
  mapper.insert(testLidar(128).scan(scene->target(), fixedPose({0, 0, 0}), 0, 0));
  const std::string file = ::testing::TempDir() + "mapper_sphere.bt";  // not the working directory
  mapper.save(file);
  octomap::OcTree back(0.5);
  ASSERT_TRUE(back.readBinary(file));
  EXPECT_DOUBLE_EQ(back.getResolution(), 0.1);
  auto classes = [](const octomap::OcTree& t) {
    std::map<std::tuple<std::uint16_t, std::uint16_t, std::uint16_t, unsigned>, bool> m;
    for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
      const octomap::OcTreeKey k = it.getKey();
      m[{k[0], k[1], k[2], it.getDepth()}] = t.isNodeOccupied(*it);
    }
    return m;
  };
  EXPECT_EQ(classes(back), classes(mapper.tree()));
  EXPECT_THROW(mapper.save("no_such_dir/x.bt"), OutputError);
}

TEST(Mapper, ReturnsBeyondTheMaxRangeClearUpToItAndAreNotHits) {
  // A floor 2 m below: returns from 2 m (straight down) to far along the shallow beams.
  const Sweep s = floorSweep(200.0);
  // The bottom beam (-16.6 deg) of column 0 meets the floor at 7 m; the one above it farther.
  std::size_t far = s.rays();
  for (std::size_t i = 0; i < static_cast<std::size_t>(s.beams); ++i) {
    if (s.hasReturn(i) && s.ranges_m[i] > 12.0f) {
      far = i;
      break;
    }
  }
  ASSERT_LT(far, s.rays());
  const double range_m = s.ranges_m[far];
  MapperOptions o;
  o.resolution_m = 0.2;
  o.max_range_m = 6.0;
  Mapper capped(o);
  capped.insert(s);
  o.max_range_m = 0.0;
  Mapper full(o);
  full.insert(s);
  const Eigen::Vector3f dir = s.directions[far];
  auto at = [&](const Mapper& m, double r) {
    const Eigen::Vector3f p = static_cast<float>(r) * dir;
    return m.tree().search(p.x(), p.y(), p.z());
  };
  ASSERT_NE(at(capped, 5.0), nullptr);
  EXPECT_FALSE(capped.tree().isNodeOccupied(at(capped, 5.0)));
  EXPECT_EQ(at(capped, 0.5 * (6.0 + range_m)), nullptr);  // beyond the cap: unknown
  ASSERT_NE(at(full, 0.5 * (6.0 + range_m)), nullptr);    // without it: cleared
  // No voxel beyond the cap is known; every hit of the capped map lies within it.
  for (auto it = capped.tree().begin_leafs(), end = capped.tree().end_leafs(); it != end; ++it) {
    EXPECT_LE(it.getCoordinate().norm(), 6.0 + std::sqrt(3.0) * it.getSize());
  }
  EXPECT_LT(capped.tree().getNumLeafNodes(), full.tree().getNumLeafNodes());
}

TEST(Mapper, BadOptionsThrow) {
  MapperOptions o;
  o.resolution_m = 0.0;
  EXPECT_THROW(Mapper{o}, InputError);
  o.resolution_m = -0.1;
  EXPECT_THROW(Mapper{o}, InputError);
  o.resolution_m = std::nan("");
  EXPECT_THROW(Mapper{o}, InputError);
  o = {};
  o.max_clear_range_m = 0;
  EXPECT_THROW(Mapper{o}, InputError);
  o = {};
  o.protect_voxels = -1;
  EXPECT_THROW(Mapper{o}, InputError);
  o = {};
  o.max_range_m = -1.0;
  EXPECT_THROW(Mapper{o}, InputError);
  o.max_range_m = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Mapper{o}, InputError);
}

}  // namespace
}  // namespace rope::sim
