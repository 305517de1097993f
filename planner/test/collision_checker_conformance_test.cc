// The collision-checker conformance suite (checker_conformance.h) on the planner's own checkers:
// every analytic world of test_worlds.h, a LambdaChecker that steps segments by clearance, a
// ClearanceOffsetChecker; and a deliberately broken checker that the suite must reject.

#include "checker_conformance.h"
#include "test_worlds.h"

#include "rope/planner/analytic_world.h"
#include "rope/planner/collision_checker.h"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace rope::planner::test {
namespace {

ConformanceOptions exact() {
  ConformanceOptions o;
  o.exact_clearance = true;
  return o;
}

CheckerCase scene(const std::string& name, Scene (*make)()) {
  return {name, [make] { return std::shared_ptr<const CollisionChecker>(make().world.release()); },
          exact()};
}

// The L corridor as a LambdaChecker without a segment function: segments are certified by
// stepping along them by the clearance (certify.h).
std::shared_ptr<const CollisionChecker> lambdaOverLCorridor() {
  auto world = std::shared_ptr<const AnalyticWorld>(lCorridor().world.release());
  return std::make_shared<LambdaChecker>(
      world->bounds(), [world](const Vec3& p) { return world->isFree(p); }, nullptr,
      [world](const Vec3& p) { return world->clearance_m(p); });
}

// The wall with a hole seen through a ClearanceOffsetChecker (clearance lowered by 0.3 m: still
// a lower bound, no longer exact).
std::shared_ptr<const CollisionChecker> offsetOverWall() {
  struct Holder final : CollisionChecker {
    std::unique_ptr<AnalyticWorld> world = wallWithHole().world;
    ClearanceOffsetChecker view{*world, 0.3};
    [[nodiscard]] Bounds bounds() const override { return view.bounds(); }
    [[nodiscard]] bool isFree(const Vec3& p) const override { return view.isFree(p); }
    [[nodiscard]] bool isSegmentFree(const Vec3& a, const Vec3& b) const override {
      return view.isSegmentFree(a, b);
    }
    [[nodiscard]] double clearance_m(const Vec3& p) const override { return view.clearance_m(p); }
  };
  return std::make_shared<Holder>();
}

std::vector<CheckerCase> plannerCheckers() {
  ConformanceOptions lambda_options = exact();
  lambda_options.segments = 600;  // clearance stepping is slower than the slab tests
  return {scene("empty_box", emptyBox),
          scene("wall_with_hole", wallWithHole),
          scene("l_corridor", lCorridor),
          scene("pillar", pillar),
          scene("sealed_wall", sealedWall),
          scene("side_gap_wall", sideGapWall),
          scene("over_under_walls", overUnderWalls),
          scene("slot_wall", slotWall),
          scene("l_corridor_tilted", lCorridorTilted),
          scene("z_corridor", zCorridor),
          scene("sphere", sphere),
          {"lambda_l_corridor", lambdaOverLCorridor, lambda_options},
          {"clearance_offset_wall", offsetOverWall, ConformanceOptions{}}};
}

INSTANTIATE_TEST_SUITE_P(PlannerCheckers, CheckerConformance,
                         ::testing::ValuesIn(plannerCheckers()),
                         [](const ::testing::TestParamInfo<CheckerCase>& info) {
                           return info.param.name;
                         });

// A broken checker over the wall with a hole, each fault switchable: segments checked by
// sampling every 0.5 m (what the interface forbids), a clearance 0.3 m too large, and points
// just outside the bounds called free.
struct BrokenChecker final : CollisionChecker {
  bool samples_segments = false;
  bool overstates_clearance = false;
  bool free_outside = false;
  bool claims_blocked_radius = false;  // a blocked radius of 0.5 m everywhere
  std::unique_ptr<AnalyticWorld> world = wallWithHole().world;

  [[nodiscard]] Bounds bounds() const override { return world->bounds(); }
  [[nodiscard]] bool isFree(const Vec3& p) const override {
    if (free_outside && !world->bounds().contains(p)) return true;
    return world->isFree(p);
  }
  [[nodiscard]] bool isSegmentFree(const Vec3& a, const Vec3& b) const override {
    if (!samples_segments) return world->isSegmentFree(a, b);
    const auto n = static_cast<int>(std::ceil((b - a).norm() / 0.5));
    for (int k = 0; k <= n; ++k) {
      if (!isFree(a + (n == 0 ? 0.0 : static_cast<double>(k) / n) * (b - a))) return false;
    }
    return true;
  }
  [[nodiscard]] double clearance_m(const Vec3& p) const override {
    return world->clearance_m(p) + (overstates_clearance ? 0.3 : 0.0);
  }
  [[nodiscard]] double blockedRadius_m(const Vec3& /*p*/) const override {
    return claims_blocked_radius ? 0.5 : 0.0;
  }
};

TEST(CheckerConformanceSuite, AcceptsTheUnbrokenChecker) {
  const BrokenChecker fine;
  const ConformanceOptions o = exact();
  EXPECT_TRUE(outsideIsBlocked(fine, o).ok);
  EXPECT_TRUE(freeSegmentsAreFreeEverywhere(fine, o).ok);
  EXPECT_TRUE(clearanceBallsAreFree(fine, o).ok);
  EXPECT_TRUE(answersAreThreadSafe(fine, o).ok);
  EXPECT_TRUE(blockedBallsAreBlocked(fine, o).ok);
}

TEST(CheckerConformanceSuite, CatchesAnOverstatedBlockedRadius) {
  BrokenChecker broken;
  broken.claims_blocked_radius = true;
  const Verdict v = blockedBallsAreBlocked(broken, exact());
  EXPECT_FALSE(v.ok);
  EXPECT_NE(v.failure.find("blockedRadius_m"), std::string::npos) << v.failure;
}

TEST(CheckerConformanceSuite, CatchesSegmentsCheckedBySampling) {
  BrokenChecker broken;
  broken.samples_segments = true;
  const Verdict v = freeSegmentsAreFreeEverywhere(broken, exact());
  EXPECT_FALSE(v.ok);
  EXPECT_NE(v.failure.find("is not free"), std::string::npos) << v.failure;
}

TEST(CheckerConformanceSuite, CatchesAnOverstatedClearance) {
  BrokenChecker broken;
  broken.overstates_clearance = true;
  EXPECT_FALSE(clearanceBallsAreFree(broken, exact()).ok);
}

TEST(CheckerConformanceSuite, CatchesFreeSpaceOutsideTheBounds) {
  BrokenChecker broken;
  broken.free_outside = true;
  EXPECT_FALSE(outsideIsBlocked(broken, exact()).ok);
}

// Through the suite's own tests: the failure is reported, not only returned.
TEST(CheckerConformanceSuite, ReportsTheCounterExampleAsATestFailure) {
  EXPECT_NONFATAL_FAILURE(
      {
        BrokenChecker broken;
        broken.samples_segments = true;
        const Verdict v = freeSegmentsAreFreeEverywhere(broken, exact());
        EXPECT_TRUE(v.ok) << v.failure;
      },
      "is not free");
}

}  // namespace
}  // namespace rope::planner::test
