#include "rope/sim/perception/lidar.h"

#include "rope/sim/testing/perception_scenes.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/mesh/mesh_world.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <numbers>

namespace rope::sim {
namespace {

using test::fixedPose;

LidarSpec smallSpec() {
  LidarSpec s = lidarPreset("os1-64");
  s.columns = 256;
  return s;
}

TEST(LidarPreset, DatasheetFigures) {
  const LidarSpec os64 = lidarPreset("os1-64");
  EXPECT_EQ(os64.beams(), 64);
  EXPECT_EQ(os64.columns, 1024);
  EXPECT_DOUBLE_EQ(os64.rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(os64.max_range_m, 120.0);
  EXPECT_NEAR(os64.beam_elevation_deg.back() - os64.beam_elevation_deg.front(), 33.2, 1e-9);
  const LidarSpec os128 = lidarPreset("os1-128");
  EXPECT_EQ(os128.beams(), 128);
  EXPECT_EQ(os128.columns, 2048);
  EXPECT_NEAR(os128.beam_elevation_deg.back() - os128.beam_elevation_deg.front(), 45.0, 1e-9);
  const LidarSpec vlp = lidarPreset("vlp-16");
  EXPECT_EQ(vlp.beams(), 16);
  EXPECT_EQ(vlp.columns, 1800);
  EXPECT_DOUBLE_EQ(vlp.max_range_m, 100.0);
  EXPECT_NEAR(vlp.beam_elevation_deg.front(), -15.0, 1e-12);
  EXPECT_NEAR(vlp.beam_elevation_deg.back(), 15.0, 1e-12);
}

TEST(LidarPreset, UnknownNameThrowsNamingIt) {
  try {
    (void)lidarPreset("os2-32");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "lidar.preset");
    EXPECT_EQ(e.value(), "os2-32");
  }
}

TEST(LidarSpec, BadValuesThrow) {
  LidarSpec s = smallSpec();
  s.columns = 0;
  EXPECT_THROW(s.validate(), InputError);
  s = smallSpec();
  s.rate_hz = -1;
  EXPECT_THROW(s.validate(), InputError);
  s = smallSpec();
  s.noise_sigma_m = std::nan("");
  EXPECT_THROW(s.validate(), InputError);
  s = smallSpec();
  s.dropout_probability = 1.5;
  EXPECT_THROW(s.validate(), InputError);
  s = smallSpec();
  s.min_range_m = 200;
  EXPECT_THROW(s.validate(), InputError);
  s = smallSpec();
  s.beam_elevation_deg.clear();
  EXPECT_THROW(Lidar(s, {}, 1), InputError);
}

// Every ray's range against the brute-force intersection of the same triangles.
void expectExactRanges(const test::Scene& scene, const Lidar& lidar, const Eigen::Vector3d& at) {
  const Sweep s = lidar.scan(scene.target(), fixedPose(at), 0.0, 0);
  ASSERT_EQ(s.rays(), lidar.raysPerSweep());
  double worst = 0.0;
  for (std::size_t i = 0; i < s.rays(); ++i) {
    ASSERT_TRUE(s.hasReturn(i)) << i;
    const double truth = test::bruteForceRange(scene, s.origin(i).cast<double>(),
                                               s.directions[i].cast<double>().normalized());
    worst = std::max(worst, std::abs(s.ranges_m[i] - truth));
  }
  EXPECT_LT(worst, 1e-3);
}

TEST(LidarOracle, BoxRoomRangesExact) {
  auto scene = test::boxRoom({6.0, 4.0, 3.0});
  LidarMount mount;
  mount.tilt_deg = 30.0;
  expectExactRanges(*scene, Lidar(smallSpec(), mount, 1), {0.5, -1.0, 0.3});
}

TEST(LidarOracle, SphereRangesExact) {
  auto scene = test::sphere(9.0);
  LidarMount mount;
  mount.tilt_deg = 90.0;
  mount.spin_rate_hz = 0.5;
  expectExactRanges(*scene, Lidar(smallSpec(), mount, 1), {1.0, 2.0, -0.5});
}

TEST(LidarOracle, CylinderRangesExactAndNearAnalytic) {
  auto scene = test::cylinder(7.0, -15.0, 15.0, 256);
  LidarMount mount;
  mount.tilt_deg = 45.0;
  Lidar lidar(smallSpec(), mount, 1);
  expectExactRanges(*scene, lidar, {0.0, 0.0, 0.0});
  // From the axis, rays that meet the side wall travel 7 m horizontally, up to the chord sag of the
  // 256-gon (r (1 - cos(pi/256)) = 0.53 mm).
  const Sweep s = lidar.scan(scene->target(), fixedPose({0, 0, 0}), 0.0, 0);
  int side = 0;
  for (std::size_t i = 0; i < s.rays(); ++i) {
    const Eigen::Vector3f p = s.point(i);
    if (std::abs(p.z()) > 14.9) continue;
    ++side;
    const double rho = std::hypot(p.x(), p.y());
    EXPECT_LT(rho, 7.0 + 1e-4);
    EXPECT_GT(rho, 7.0 * std::cos(std::numbers::pi / 256) - 1e-4);
  }
  EXPECT_GT(side, 1000);
}

TEST(LidarOracle, MaxAndMinRange) {
  auto scene = test::boxRoom({6.0, 6.0, 6.0});
  LidarSpec spec = smallSpec();
  spec.max_range_m = 6.5;  // only rays near the face normals reach a wall
  spec.min_range_m = 0.3;
  const Sweep s = Lidar(spec, {}, 1).scan(scene->target(), fixedPose({0, 0, 0}), 0.0, 0);
  std::size_t seen = 0;
  for (std::size_t i = 0; i < s.rays(); ++i) {
    const double truth =
        test::bruteForceRange(*scene, s.origin(i).cast<double>(), s.directions[i].cast<double>());
    EXPECT_EQ(s.hasReturn(i), truth <= 6.5) << i;
    seen += s.hasReturn(i);
  }
  EXPECT_GT(seen, 0u);
  EXPECT_LT(seen, s.rays());
  spec.max_range_m = 50;
  spec.min_range_m = 20;  // every wall is closer than the minimum range
  EXPECT_EQ(Lidar(spec, {}, 1).scan(scene->target(), fixedPose({0, 0, 0}), 0.0, 0).returns(), 0u);
}

TEST(LidarNoise, MeanAndSigmaMatch) {
  auto scene = test::sphere(10.0);
  LidarSpec spec = smallSpec();
  spec.noise_sigma_m = 0.03;
  const Sweep clean = Lidar(smallSpec(), {}, 7).scan(scene->target(), fixedPose({0, 0, 0}), 0, 3);
  const Sweep noisy = Lidar(spec, {}, 7).scan(scene->target(), fixedPose({0, 0, 0}), 0, 3);
  double sum = 0, sum2 = 0;
  const double n = static_cast<double>(noisy.rays());
  for (std::size_t i = 0; i < noisy.rays(); ++i) {
    const double e = noisy.ranges_m[i] - clean.ranges_m[i];
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  // 16384 draws: the mean's standard error is 0.23 mm, the sigma's 0.17 mm.
  EXPECT_NEAR(mean, 0.0, 1e-3);
  EXPECT_NEAR(sd, 0.03, 0.001);
  // Another sweep index draws other noise.
  const Sweep next = Lidar(spec, {}, 7).scan(scene->target(), fixedPose({0, 0, 0}), 0, 4);
  EXPECT_NE(std::memcmp(next.ranges_m.data(), noisy.ranges_m.data(), 4 * noisy.rays()), 0);
}

TEST(LidarNoise, DropoutFractionMatches) {
  auto scene = test::sphere(10.0);
  LidarSpec spec = smallSpec();
  spec.dropout_probability = 0.2;
  const Sweep s = Lidar(spec, {}, 11).scan(scene->target(), fixedPose({0, 0, 0}), 0, 0);
  const double lost = 1.0 - static_cast<double>(s.returns()) / static_cast<double>(s.rays());
  EXPECT_NEAR(lost, 0.2, 0.01);  // standard error 0.003
}

TEST(LidarDeterminism, BitIdenticalAcrossThreadCounts) {
  auto scene = test::cylinder(7.0, -15.0, 15.0);
  LidarSpec spec = smallSpec();
  spec.noise_sigma_m = 0.02;
  spec.dropout_probability = 0.05;
  LidarMount mount;
  mount.tilt_deg = 60;
  mount.spin_rate_hz = 0.3;
  const Lidar lidar(spec, mount, 42);
  const PoseAtTime moving = [](double t) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translation() = Eigen::Vector3d(0.5 * t, 0.2, 2.0 * t);
    p.linear() = Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return p;
  };
  const Sweep one = lidar.scan(scene->target(), moving, 1.0, 10, 1);
  for (int threads : {2, 4, 0}) {
    const Sweep other = lidar.scan(scene->target(), moving, 1.0, 10, threads);
    ASSERT_EQ(other.rays(), one.rays());
    EXPECT_EQ(std::memcmp(other.ranges_m.data(), one.ranges_m.data(), 4 * one.rays()), 0);
    EXPECT_EQ(std::memcmp(other.directions.data(), one.directions.data(), 12 * one.rays()), 0);
    EXPECT_EQ(std::memcmp(other.origins.data(), one.origins.data(), 12 * one.origins.size()), 0);
  }
}

TEST(LidarMotion, EachColumnUsesItsOwnTime) {
  auto scene = test::boxRoom({20, 20, 20});
  LidarSpec spec = smallSpec();
  const Lidar lidar(spec, {}, 1);
  const PoseAtTime moving = [](double t) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translation() = Eigen::Vector3d(10.0 * t, 0, 0);
    return p;
  };
  const Sweep s = lidar.scan(scene->target(), moving, 2.0, 0);
  for (int c = 0; c < s.columns; ++c) {
    const double t = 2.0 + c * (0.1 / s.columns);
    EXPECT_NEAR(s.origins[c].x(), 10.0 * t, 1e-5);
  }
}

TEST(LidarMount, TiltAndSpin) {
  LidarMount m;
  m.tilt_deg = 90;
  // Tilted by 90 deg about y: the sensor z axis points along body +x... then spins about body z.
  EXPECT_TRUE((m.sensorInBody(0).linear() * Eigen::Vector3d::UnitZ())
                  .isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  m.spin_rate_hz = 0.25;
  EXPECT_TRUE((m.sensorInBody(1.0).linear() * Eigen::Vector3d::UnitZ())
                  .isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

}  // namespace
}  // namespace rope::sim

namespace rope::sim {
namespace {

// An 8 x 6 x 4 m room with its +x wall missing (an open tunnel end), facing inwards, and beyond
// the opening, from x = 20, another cavity (a closed box facing its own inside).
TriangleMesh openRoomAndFarWall() {
  TriangleMesh m;
  const auto quad = [&m](Eigen::Vector3f a, Eigen::Vector3f b, Eigen::Vector3f c,
                         Eigen::Vector3f d) {
    const int k = static_cast<int>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), {a, b, c, d});
    m.triangles.emplace_back(k, k + 1, k + 2);
    m.triangles.emplace_back(k, k + 2, k + 3);
  };
  using V = Eigen::Vector3f;
  // Each quad wound counter-clockwise seen from inside the room (normal into the room).
  quad(V(0, 0, 0), V(0, 6, 0), V(8, 6, 0), V(8, 0, 0));  // floor, normal +z
  quad(V(0, 0, 4), V(8, 0, 4), V(8, 6, 4), V(0, 6, 4));  // roof, normal -z
  quad(V(0, 0, 0), V(8, 0, 0), V(8, 0, 4), V(0, 0, 4));  // y = 0, normal +y
  quad(V(0, 6, 0), V(0, 6, 4), V(8, 6, 4), V(8, 6, 0));  // y = 6, normal -y
  quad(V(0, 0, 0), V(0, 0, 4), V(0, 6, 4), V(0, 6, 0));  // x = 0, normal +x
  // Another cavity beyond the opening: a closed box 20 < x < 30, -20 < y < 26, -20 < z < 24,
  // facing inwards, so the room's rays meet the backs of its walls.
  const V lo(20, -20, -20);
  const V hi(30, 26, 24);
  const auto corner = [&](int i) {
    return V(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  };
  for (const auto& q : {std::array<int, 4>{0, 2, 3, 1},
                        {4, 5, 7, 6},
                        {0, 1, 5, 4},
                        {2, 6, 7, 3},
                        {0, 4, 6, 2},
                        {1, 3, 7, 5}}) {
    quad(corner(q[0]), corner(q[3]), corner(q[2]), corner(q[1]));  // reversed: facing inwards
  }
  return m;
}

// Rays that leave the free space through the opening stop there with the free-space test, and
// reach the far wall without it; rays that meet the room's walls are the same either way.
TEST(LidarFreeSpace, RaysDoNotLeaveThroughAnOpening) {
  const MeshWorld world(openRoomAndFarWall());
  ASSERT_TRUE(world.inFreeSpace({4, 3, 2}));
  ASSERT_FALSE(world.inFreeSpace({12, 3, 2}));
  LidarSpec spec = smallSpec();
  spec.max_range_m = 60.0;
  spec.noise_sigma_m = 0.0;
  const Lidar lidar(spec, {}, 1);
  const auto pose = fixedPose({2, 3, 2});
  const Sweep open = lidar.scan(world.shape(), pose, 0.0, 0);
  const Sweep bounded =
      lidar.scan(world.shape(), pose, 0.0, 0, 0,
                 [&world](const Eigen::Vector3d& o, const Eigen::Vector3d& d, double end_m,
                          bool met) { return world.freeRayLength(o, d, end_m, met); });
  ASSERT_EQ(open.rays(), bounded.rays());
  std::size_t cut = 0;
  std::size_t beyond_without = 0;
  for (std::size_t i = 0; i < open.rays(); ++i) {
    ASSERT_TRUE(bounded.hasReturn(i)) << i;  // every ray ends at a wall or at the opening
    const Eigen::Vector3f p = bounded.point(i);
    EXPECT_LT(p.x(), 8.05F) << i;  // nothing past the opening's plane (bisection to 1 cm)
    if (open.hasReturn(i) && open.point(i).x() > 8.05F) ++beyond_without;
    if (open.hasReturn(i) && open.ranges_m[i] == bounded.ranges_m[i]) continue;
    ++cut;
    // Stopped where the ray leaves the free space (within the bisection's 1 cm), not short of it.
    const Eigen::Vector3d o = bounded.origin(i).cast<double>();
    const Eigen::Vector3d d = bounded.directions[i].cast<double>().normalized();
    const double r = bounded.ranges_m[i];
    EXPECT_TRUE(world.inFreeSpace(o + (r - 0.005) * d)) << i;
    EXPECT_FALSE(world.inFreeSpace(o + (r + 0.015) * d)) << i;
    EXPECT_GT(p.x(), 6.0F) << i;
  }
  EXPECT_GT(beyond_without, 100U);  // without the test, rays map the space beyond the opening
  EXPECT_GT(cut, 100U);
}

}  // namespace
}  // namespace rope::sim
