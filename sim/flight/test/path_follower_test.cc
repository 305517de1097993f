#include "rope/sim/flight/path_follower.h"

#include "rope/sim/core/errors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace rope::sim {
namespace {

// Distance from p to the polyline.
double distanceToPath(const std::vector<Eigen::Vector3d>& path, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const Eigen::Vector3d d = path[k + 1] - path[k];
    const double t = std::clamp((p - path[k]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (path[k] + t * d - p).norm());
  }
  return best;
}

TEST(PathFollower, StraightLineTrapezoid) {
  UavLimits lim{2.0, 1.0, 0.5};
  PathFollower f({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 0, 0)}, lim);
  const double dt = 0.01;
  double max_speed = 0.0;
  while (!f.finished() && f.state().time_s < 100) {
    const double v_prev = f.speed_mps();
    f.step(dt);
    max_speed = std::max(max_speed, f.speed_mps());
    // The stopping step brakes from about 2 a dt to rest; every other step within a dt.
    const double bound = f.finished() ? 2.0 * lim.max_accel_mps2 * dt : lim.max_accel_mps2 * dt;
    EXPECT_LE(std::abs(f.speed_mps() - v_prev), bound + 1e-9);
  }
  ASSERT_TRUE(f.finished());
  EXPECT_NEAR(max_speed, 2.0, 1e-9);
  EXPECT_TRUE(f.state().position.isApprox(Eigen::Vector3d(10, 0, 0)));
  // Accelerate 2 s (2 m), cruise 6 m (3 s), brake 2 s (2 m): 7 s in all.
  EXPECT_NEAR(f.state().time_s, 7.0, 0.05);
  EXPECT_NEAR(f.state().arc_m, 10.0, 1e-12);
}

TEST(PathFollower, StaysOnThePathAndSlowsAtSharpCorners) {
  UavLimits lim{2.0, 1.0, 0.5};
  const std::vector<Eigen::Vector3d> path = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 0, 0),
                                             Eigen::Vector3d(10, 10, 0),
                                             Eigen::Vector3d(10, 10, 5)};
  PathFollower f(path, lim);
  const double corner_cap = 1.0 * 0.5 / (2.0 * std::sin(M_PI / 4));  // 90 degree turn
  while (!f.finished()) {
    const UavState s = f.step(0.02);
    EXPECT_LT(distanceToPath(path, s.position), 1e-9);
    EXPECT_LE(s.velocity.norm(), lim.max_speed_mps + 1e-9);
    if ((s.position - path[1]).norm() < 1e-3) {
      EXPECT_LE(f.speed_mps(), corner_cap + lim.max_accel_mps2 * 0.02);
    }
    ASSERT_LT(s.time_s, 200.0);
  }
  EXPECT_NEAR(f.state().arc_m, f.length_m(), 1e-12);
  EXPECT_TRUE(f.state().position.isApprox(path.back()));
}

TEST(PathFollower, GentleCornersKeepCruiseSpeed) {
  UavLimits lim{2.0, 1.0, 0.5};
  // A 5 degree bend: 2 v sin(2.5 deg) = 0.17 m/s at 2 m/s, well within a * t = 0.5 m/s.
  const double th = 5.0 * M_PI / 180.0;
  PathFollower f({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 0, 0),
                  Eigen::Vector3d(10 + 10 * std::cos(th), 10 * std::sin(th), 0)},
                 lim);
  double speed_at_corner = 0.0;
  while (!f.finished()) {
    f.step(0.01);
    if (std::abs(f.state().arc_m - 10.0) < 0.02) speed_at_corner = f.speed_mps();
  }
  EXPECT_NEAR(speed_at_corner, 2.0, 1e-9);
}

TEST(PathFollower, InitialSpeedCarriesOver) {
  UavLimits lim{2.0, 1.0, 0.5};
  PathFollower f({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 0, 0)}, lim, 1.5);
  EXPECT_DOUBLE_EQ(f.speed_mps(), 1.5);
  PathFollower g({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0, 0)}, lim, 1.5);
  EXPECT_LE(g.speed_mps(), std::sqrt(2.0 * 1.0 * 0.1) + 1e-12);
}

TEST(PathFollower, RejectsBadInput) {
  const UavLimits ok{2.0, 1.0, 0.5};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(PathFollower({Eigen::Vector3d(0, 0, 0)}, ok), InputError);
  EXPECT_THROW(PathFollower({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 0)}, ok), InputError);
  EXPECT_THROW(PathFollower({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(nan, 0, 0)}, ok),
               InputError);
  try {
    PathFollower({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)}, UavLimits{0.0, 1.0, 0.5});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "uav.max_speed_mps");
  }
  EXPECT_THROW(
      PathFollower({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)}, UavLimits{1.0, -1.0, 0.5}),
      InputError);
  PathFollower f({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)}, ok);
  EXPECT_THROW(f.step(0.0), InputError);
  EXPECT_THROW(f.step(nan), InputError);
}

}  // namespace
}  // namespace rope::sim
