#include "rope/planner/collision_checker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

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

namespace rope::planner {
namespace {

TEST(LambdaChecker, ForwardsAndRespectsBounds) {
  const Bounds b{Vec3(0, 0, 0), Vec3(4, 4, 4)};
  // Blocked: the ball of radius 1 around (2, 2, 2).
  const auto clearance = [](const Vec3& p) { return (p - Vec3(2, 2, 2)).norm() - 1.0; };
  const LambdaChecker checker(
      b, [&](const Vec3& p) { return clearance(p) > 0.0; }, nullptr, clearance);
  EXPECT_TRUE(checker.isFree(Vec3(0.5, 0.5, 0.5)));
  EXPECT_FALSE(checker.isFree(Vec3(2, 2, 2.5)));
  EXPECT_FALSE(checker.isFree(Vec3(5, 0.5, 0.5)));  // outside bounds
  EXPECT_TRUE(checker.isSegmentFree(Vec3(0.5, 0.5, 0.5), Vec3(3.5, 0.5, 0.5)));
  EXPECT_FALSE(checker.isSegmentFree(Vec3(0.5, 2, 2), Vec3(3.5, 2, 2)));
  EXPECT_NEAR(checker.clearance_m(Vec3(2, 2, 0.5)), 0.5, 1e-12);
}

TEST(LambdaChecker, RejectsMissingFunctions) {
  const Bounds b{Vec3(0, 0, 0), Vec3(1, 1, 1)};
  const auto yes = [](const Vec3&) { return true; };
  EXPECT_THROW(LambdaChecker(b, nullptr, nullptr, [](const Vec3&) { return 1.0; }),
               std::invalid_argument);
  EXPECT_THROW(LambdaChecker(b, yes, nullptr, nullptr), std::invalid_argument);
  EXPECT_THROW(LambdaChecker(Bounds{}, yes, nullptr, [](const Vec3&) { return 1.0; }),
               std::invalid_argument);
  const LambdaChecker no_clearance(
      b, yes, [](const Vec3&, const Vec3&) { return true; }, nullptr);
  EXPECT_TRUE(std::isnan(no_clearance.clearance_m(Vec3(0.5, 0.5, 0.5))));
}

}  // namespace
}  // namespace rope::planner

namespace rope::planner {
namespace {

TEST(ClearanceOffsetChecker, SubtractsTheInflation) {
  const Bounds b{Vec3(0, 0, 0), Vec3(4, 4, 4)};
  const auto raw = [](const Vec3& p) { return p.x(); };  // distance to the plane x = 0
  const LambdaChecker inner(
      b, [](const Vec3& p) { return p.x() > 0.5; }, nullptr, raw);
  const ClearanceOffsetChecker view(inner, 0.5);
  EXPECT_NEAR(view.clearance_m(Vec3(2, 1, 1)), 1.5, 1e-12);
  EXPECT_EQ(view.isFree(Vec3(0.4, 1, 1)), inner.isFree(Vec3(0.4, 1, 1)));
  EXPECT_EQ(view.bounds().max_m, b.max_m);
  EXPECT_THROW(ClearanceOffsetChecker(inner, -0.1), std::invalid_argument);
}

}  // namespace
}  // namespace rope::planner
