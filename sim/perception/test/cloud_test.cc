#include "rope/sim/perception/cloud.h"

#include "rope/sim/testing/perception_scenes.h"
#include "rope/sim/core/atomic_file.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/perception/lidar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <tuple>

namespace rope::sim {
namespace {

Sweep sphereSweep() {
  static auto scene = test::sphere(6.0);
  LidarSpec spec = lidarPreset("vlp-16");
  spec.dropout_probability = 0.1;
  Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
  body.translation() = Eigen::Vector3d(0.5, 0.2, -0.3);
  return Lidar(spec, {}, 3)
      .scan(
          scene->target(), [&](double) { return body; }, 0, 0);
}

TEST(Cloud, ReturnsBecomePointsWithRangeAndRing) {
  const Sweep s = sphereSweep();
  const LidarCloud c = toCloud(s);
  ASSERT_EQ(c.size(), s.returns());
  ASSERT_LT(c.size(), s.rays());
  std::size_t k = 0;
  for (std::size_t i = 0; i < s.rays(); ++i) {
    if (!s.hasReturn(i)) continue;
    const LidarPoint& p = c[k++];
    EXPECT_FLOAT_EQ(p.x, s.point(i).x());
    EXPECT_FLOAT_EQ(p.range, s.ranges_m[i]);
    EXPECT_EQ(p.ring, s.beam(i));
    // World frame: on the sphere of radius 6.
    EXPECT_NEAR(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z), 6.0, 0.01);
  }
}

TEST(Cloud, BinaryPcdRoundTrip) {
  const LidarCloud c = toCloud(sphereSweep());
  savePcd(c, "sphere.pcd");
  const LidarCloud back = loadPcd("sphere.pcd");
  ASSERT_EQ(back.size(), c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ(back[i].x, c[i].x);
    EXPECT_EQ(back[i].z, c[i].z);
    EXPECT_EQ(back[i].range, c[i].range);
    EXPECT_EQ(back[i].ring, c[i].ring);
  }
  EXPECT_THROW(savePcd(c, "no_such_dir/x.pcd"), OutputError);
  EXPECT_THROW((void)loadPcd("missing.pcd"), InputError);
}

TEST(Cloud, VoxelFilterKeepsOnePointPerLeaf) {
  const LidarCloud c = toCloud(sphereSweep());
  const LidarCloud f = voxelFilter(c, 0.5);
  std::set<std::tuple<int, int, int>> leaves;
  for (const LidarPoint& p : c) {
    leaves.insert({static_cast<int>(std::floor(p.x / 0.5)), static_cast<int>(std::floor(p.y / 0.5)),
                   static_cast<int>(std::floor(p.z / 0.5))});
  }
  EXPECT_EQ(f.size(), leaves.size());
  EXPECT_THROW((void)voxelFilter(c, 0.0), InputError);
  CloudAccumulator acc(0.5);
  acc.add(sphereSweep());
  acc.add(sphereSweep());
  EXPECT_EQ(acc.leaves(), leaves.size());
  const LidarCloud r = acc.result();
  ASSERT_EQ(r.size(), leaves.size());
  // The same centroids as one VoxelGrid over every point (up to float rounding of the sums).
  LidarCloud all = c;
  all += c;
  const LidarCloud f2 = voxelFilter(all, 0.5);
  ASSERT_EQ(f2.size(), r.size());
  auto key = [](const LidarPoint& p) {
    return std::make_tuple(static_cast<int>(std::floor(p.x / 0.5)),
                           static_cast<int>(std::floor(p.y / 0.5)),
                           static_cast<int>(std::floor(p.z / 0.5)));
  };
  std::map<std::tuple<int, int, int>, LidarPoint> by_leaf;
  for (const LidarPoint& p : f2) by_leaf[key(p)] = p;
  for (const LidarPoint& p : r) {
    const LidarPoint& q = by_leaf.at(key(p));
    EXPECT_NEAR(p.x, q.x, 1e-4);
    EXPECT_NEAR(p.z, q.z, 1e-4);
    EXPECT_NEAR(p.range, q.range, 1e-4);
  }
}

}  // namespace
}  // namespace rope::sim
