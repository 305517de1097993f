// Moving averages and standard-error ellipses against values worked out by hand.
#include "rope/charts/series_statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace {

using namespace rope::charts;

TEST(MovingAverage, CentredWindowShiftedAtTheEnds) {
  // Unsorted input; window 3.
  const auto m = movingAverage({3, 0, 1, 2, 4}, {30, 0, 10, 20, 40}, 3);
  ASSERT_EQ(m.x, (std::vector<double>{0, 1, 2, 3, 4}));
  // Windows by rank: [0,1,2], [0,1,2], [1,2,3], [2,3,4], [2,3,4].
  EXPECT_DOUBLE_EQ(m.mean[0], 10);
  EXPECT_DOUBLE_EQ(m.mean[1], 10);
  EXPECT_DOUBLE_EQ(m.mean[2], 20);
  EXPECT_DOUBLE_EQ(m.mean[3], 30);
  EXPECT_DOUBLE_EQ(m.mean[4], 30);
  EXPECT_DOUBLE_EQ(m.sd[2], 10);  // sample s.d. of 10, 20, 30
  EXPECT_EQ(m.n[0], 3u);
}

TEST(MovingAverage, GroupsEqualXAndClampsTheWindow) {
  // Two x values, three samples each; window 3 centred on each group is the group itself.
  const auto m = movingAverage({1, 1, 1, 2, 2, 2}, {1, 2, 3, 10, 20, 30}, 3);
  ASSERT_EQ(m.x.size(), 2u);
  EXPECT_DOUBLE_EQ(m.mean[0], 2);
  EXPECT_DOUBLE_EQ(m.sd[0], 1);
  EXPECT_DOUBLE_EQ(m.mean[1], 20);
  // A window wider than the data is all of it.
  const auto all = movingAverage({1, 2}, {4, 6}, 10);
  EXPECT_DOUBLE_EQ(all.mean[0], 5);
  EXPECT_EQ(all.n[0], 2u);
  EXPECT_DOUBLE_EQ(movingAverage({1}, {4}, 1).sd[0], 0);
}

TEST(MovingAverage, RefusesBadInput) {
  EXPECT_THROW((void)movingAverage({1, 2}, {1}, 1), std::invalid_argument);
  EXPECT_THROW((void)movingAverage({1}, {1}, 0), std::invalid_argument);
  EXPECT_THROW((void)movingAverage({1, NAN}, {1, 2}, 1), std::invalid_argument);
}

TEST(StandardErrorEllipse, AxisAlignedAndRotated) {
  // x = +/-1, y = +/-2 at the four corners, uncorrelated: var x = 4/3, var y = 16/3 (n - 1 = 3),
  // of the mean / 4: 1/3 and 4/3.
  const auto e = standardErrorEllipse({1, -1, 1, -1}, {2, 2, -2, -2});
  EXPECT_DOUBLE_EQ(e.cx, 0);
  EXPECT_DOUBLE_EQ(e.cy, 0);
  EXPECT_NEAR(e.a, std::sqrt(4.0 / 3.0), 1e-12);
  EXPECT_NEAR(e.b, std::sqrt(1.0 / 3.0), 1e-12);
  EXPECT_NEAR(std::abs(e.angle_rad), std::numbers::pi / 2, 1e-12);
  // Points on the line y = x: a degenerate ellipse along 45 degrees, 2-sigma doubles it.
  const auto d = standardErrorEllipse({0, 1, 2}, {0, 1, 2}, 2.0);
  EXPECT_NEAR(d.angle_rad, std::numbers::pi / 4, 1e-12);
  EXPECT_NEAR(d.b, 0.0, 1e-9);
  EXPECT_NEAR(d.a, 2.0 * std::sqrt(2.0 / 3.0), 1e-12);  // var along the line 2, / n = 2/3
  EXPECT_THROW((void)standardErrorEllipse({1}, {1}), std::invalid_argument);
  EXPECT_THROW((void)standardErrorEllipse({1, 2}, {1, 2}, 0.0), std::invalid_argument);
}

}  // namespace
