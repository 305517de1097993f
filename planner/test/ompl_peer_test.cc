#include "rope/planner_ompl/ompl_peer.h"
#include "rope/planner_ompl/planner_registry.h"

#include "rope/planner/certify.h"
#include "rope/planner/rrt_rope_auto.h"
#include "test_worlds.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace rope::planner {
namespace {

TEST(OmplPeer, EveryPeerSolvesThePillarWithACertifiedPath) {
  const test::Scene s = test::pillar();
  for (const auto& name : plannerNames()) {
    auto planner = makePlanner(name, PlannerConfig{0.3, 3});
    EXPECT_EQ(planner->name(), name);
    const bool anytime = isAnytimePlanner(name);
    // Anytime planners run until the limit; OMPL counts one iteration per termination check.
    const auto t = TerminationCondition::afterIterations(anytime ? 3000 : 200000);
    const PlanResult r = planner->solve(*s.world, s.start, s.goal, t);
    ASSERT_EQ(r.status, PlannerStatus::kExact) << name;
    EXPECT_EQ(firstUncertifiedSegment(*s.world, r.path), -1) << name;
    EXPECT_NEAR(r.path.front().x(), s.start.x(), 1e-12) << name;
    EXPECT_NEAR(r.path.back().x(), s.goal.x(), 1e-12) << name;
    EXPECT_GE(r.stats.cost_m, s.optimum_m - 1e-9) << name;
    EXPECT_LE(r.stats.cost_m, r.stats.cost_found_m + 1e-9) << name;
    EXPECT_GT(r.stats.segment_checks, 0u) << name;
  }
  ASSERT_TRUE(fixedOmplSeed().has_value());
  EXPECT_EQ(*fixedOmplSeed(), 3u);
}

// The anytime peers record their best cost over time (OMPL's intermediate solutions): times
// and costs in order, the costs falling, the last one the returned path's length.
TEST(OmplPeer, AnytimePeersRecordTheirCostOverTime) {
  const test::Scene s = test::pillar();
  for (const std::string name : {"ompl-informedrrtstar", "ompl-bitstar"}) {
    auto planner = makePlanner(name, PlannerConfig{0.3, 3});
    const PlanResult r =
        planner->solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(3000));
    ASSERT_EQ(r.status, PlannerStatus::kExact) << name;
    const auto& c = r.stats.cost_over_time;
    ASSERT_FALSE(c.empty()) << name;
    for (std::size_t k = 1; k < c.size(); ++k) {
      EXPECT_GE(c[k].t_s, c[k - 1].t_s) << name;
      EXPECT_LE(c[k].cost_m, c[k - 1].cost_m + 1e-9) << name;
    }
    EXPECT_NEAR(c.back().cost_m, r.stats.cost_found_m, 1e-6 * r.stats.cost_found_m) << name;
    EXPECT_NEAR(c.back().cost_m, r.stats.cost_m, 1e-6 * r.stats.cost_m) << name;
    EXPECT_GE(c.back().cost_m, s.optimum_m - 1e-9) << name;
  }
  // The one-shot peers record none.
  auto connect = makePlanner("ompl-rrtconnect-simplifymax", PlannerConfig{0.3, 3});
  const auto limit = TerminationCondition::afterIterations(200000);
  EXPECT_TRUE(connect->solve(*s.world, s.start, s.goal, limit).stats.cost_over_time.empty());
}

TEST(OmplPeer, InvalidEndpointsAndUnknownNames) {
  const test::Scene s = test::pillar();
  auto planner = makePlanner("ompl-rrtconnect-simplifymax", PlannerConfig{});
  const auto t = TerminationCondition::afterIterations(100);
  EXPECT_EQ(planner->solve(*s.world, Vec3(0, 0, 1.5), s.goal, t).status,
            PlannerStatus::kInvalidStart);
  EXPECT_EQ(planner->solve(*s.world, s.start, Vec3(0, 0, 99), t).status,
            PlannerStatus::kInvalidGoal);
  EXPECT_THROW((void)makePlanner("rrt-nope", PlannerConfig{}), std::invalid_argument);
  EXPECT_THROW((void)makePlanner("rrt-rope", PlannerConfig{0.0, 1}), std::invalid_argument);
  EXPECT_FALSE(omplPeerKind("rrt-rope").has_value());
}

TEST(PlannerRegistry, DeltaAutoWrapsTheRopeVariantsOnly) {
  const test::Scene s = test::pillar();
  for (const std::string name :
       {"rrt-rope", "rrt-rope-paper", "rrt-rope-informed", "rrt-rope-escape", "rrt-rope-eps"}) {
    PlannerConfig config{0.6, 3};
    config.delta_auto = true;
    config.speed_mps = 1.5;
    auto planner = makePlanner(name, config);
    EXPECT_EQ(planner->name(), name + "-auto");
    const auto* chooser = dynamic_cast<const RrtRopeAuto*>(planner.get());
    ASSERT_NE(chooser, nullptr) << name;
    const PlanResult r =
        planner->solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(1000000));
    ASSERT_EQ(r.status, PlannerStatus::kExact) << name;
    EXPECT_EQ(firstUncertifiedSegment(*s.world, r.path), -1) << name;
    EXPECT_EQ(chooser->lastSelection().speed_mps, 1.5);
    EXPECT_GT(chooser->lastSelection().chosen_delta_m, 0.0);
  }
  PlannerConfig config;
  config.delta_auto = true;
  EXPECT_THROW((void)makePlanner("rrt-star", config), std::invalid_argument);
  EXPECT_THROW((void)makePlanner("ompl-bitstar", config), std::invalid_argument);
  config.speed_mps = 0.0;
  EXPECT_THROW((void)makePlanner("rrt-rope", config), std::invalid_argument);
}

TEST(OmplPeer, SealedWallTimesOut) {
  const test::Scene s = test::sealedWall();
  auto planner = makePlanner("ompl-rrtconnect-shortcut", PlannerConfig{});
  const PlanResult r =
      planner->solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(2000));
  EXPECT_EQ(r.status, PlannerStatus::kTimeout);
  EXPECT_TRUE(r.path.empty());
}

}  // namespace
}  // namespace rope::planner
