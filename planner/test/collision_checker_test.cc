#include "rope/planner/collision_checker.h"

#include <gtest/gtest.h>

#include <limits>

namespace rope::planner {
namespace {

TEST(Bounds, ValidRequiresPositiveFiniteExtent) {
  EXPECT_TRUE((Bounds{Vec3(0, 0, 0), Vec3(1, 2, 3)}.valid()));
  EXPECT_FALSE((Bounds{Vec3(0, 0, 0), Vec3(1, 0, 3)}.valid()));
  EXPECT_FALSE((Bounds{Vec3(0, 0, 0), Vec3(-1, 2, 3)}.valid()));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE((Bounds{Vec3(0, nan, 0), Vec3(1, 2, 3)}.valid()));
}

TEST(Bounds, ContainsIsClosed) {
  const Bounds b{Vec3(0, 0, 0), Vec3(1, 1, 1)};
  EXPECT_TRUE(b.contains(Vec3(0, 0, 0)));
  EXPECT_TRUE(b.contains(Vec3(1, 1, 1)));
  EXPECT_TRUE(b.contains(Vec3(0.5, 0.2, 0.9)));
  EXPECT_FALSE(b.contains(Vec3(1.01, 0.5, 0.5)));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(b.contains(Vec3(nan, 0.5, 0.5)));
}

}  // namespace
}  // namespace rope::planner
