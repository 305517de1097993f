#include "rope/planner/a_star.h"

#include "rope/planner/certify.h"
#include "test_worlds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rope::planner {
namespace {

PlanResult plan(const test::Scene& s, double resolution_m, const Vec3& start, const Vec3& goal,
                std::uint64_t iterations = 10'000'000) {
  AStarOptions o;
  o.resolution_m = resolution_m;
  AStar planner(o);
  return planner.solve(*s.world, start, goal, TerminationCondition::afterIterations(iterations));
}

// Shortest 26-connected lattice distance between lattice points (the oracle).
double latticeDistance(const Vec3& a, const Vec3& b, double res) {
  std::array<double, 3> d{};
  for (int k = 0; k < 3; ++k) d[k] = std::round(std::abs(b[k] - a[k]) / res);
  std::sort(d.begin(), d.end());  // d[0] <= d[1] <= d[2]
  return res * (std::sqrt(3.0) * d[0] + std::sqrt(2.0) * (d[1] - d[0]) + (d[2] - d[1]));
}

TEST(AStar, LatticeAlignedPathsAreExact) {
  const test::Scene s = test::emptyBox();
  // Along an axis, a face diagonal and the space diagonal: the straight line itself.
  for (const Vec3& goal : {Vec3(9, 1, 1), Vec3(1, 7, 7), Vec3(6, 6, 6)}) {
    const PlanResult r = plan(s, 0.5, s.start, goal);
    ASSERT_EQ(r.status, PlannerStatus::kExact);
    EXPECT_NEAR(r.stats.cost_m, (goal - s.start).norm(), 1e-9);
    EXPECT_EQ(r.path.size(), 2u);  // collinear moves merged
    EXPECT_EQ(firstUncertifiedSegment(*s.world, r.path), -1);
  }
  // Off the lattice directions: the lattice optimum.
  for (const Vec3& goal : {Vec3(9, 8, 7), Vec3(3, 9, 2), Vec3(8.5, 1.5, 4)}) {
    const PlanResult r = plan(s, 0.5, s.start, goal);
    ASSERT_EQ(r.status, PlannerStatus::kExact);
    EXPECT_NEAR(r.stats.cost_m, latticeDistance(s.start, goal, 0.5), 1e-9);
    EXPECT_EQ(r.path.front(), s.start);
    EXPECT_EQ(r.path.back(), goal);
    EXPECT_EQ(firstUncertifiedSegment(*s.world, r.path), -1);
  }
}

TEST(AStar, OffLatticeEndpointsAreAttached) {
  const test::Scene s = test::emptyBox();
  const Vec3 start(1.1, 1.05, 0.95);
  const Vec3 goal(8.92, 7.9, 7.03);
  const PlanResult r = plan(s, 0.5, start, goal);
  ASSERT_EQ(r.status, PlannerStatus::kExact);
  EXPECT_EQ(r.path.front(), start);
  EXPECT_EQ(r.path.back(), goal);
  // Attached to the lattice nodes (1, 1, 1) and (9, 8, 7).
  EXPECT_NEAR(r.path[1].x(), 1.0, 1e-12);
  EXPECT_NEAR(r.path[r.path.size() - 2].y(), 8.0, 1e-12);
  EXPECT_NEAR(r.stats.cost_m,
              (start - Vec3(1, 1, 1)).norm() + latticeDistance(Vec3(1, 1, 1), Vec3(9, 8, 7), 0.5) +
                  (goal - Vec3(9, 8, 7)).norm(),
              1e-9);
}

TEST(AStar, FindsCertifiedPathsAroundObstacles) {
  struct Case {
    const char* name;
    test::Scene (*make)();
    double slack;  // relative, lattice paths are not taut
  };
  for (const Case c :
       {Case{"wall-with-hole", test::wallWithHole, 1.10}, Case{"l-corridor", test::lCorridor, 1.10},
        Case{"pillar", test::pillar, 1.10}}) {
    const test::Scene s = c.make();
    const PlanResult r = plan(s, 0.2, s.start, s.goal);
    ASSERT_EQ(r.status, PlannerStatus::kExact) << c.name;
    EXPECT_EQ(firstUncertifiedSegment(*s.world, r.path), -1) << c.name;
    EXPECT_GE(r.stats.cost_m, s.optimum_m - 1e-9) << c.name;
    EXPECT_LE(r.stats.cost_m, s.optimum_m * c.slack) << c.name;
    EXPECT_EQ(r.stats.waypoints, r.path.size()) << c.name;
    EXPECT_GT(r.stats.iterations, 0u) << c.name;
    EXPECT_GE(r.stats.nodes_a, r.stats.iterations) << c.name;
  }
}

TEST(AStar, DeterministicAndRepeatable) {
  const test::Scene s = test::pillar();
  AStar planner(AStarOptions{});
  const auto t = TerminationCondition::afterIterations(10'000'000);
  const PlanResult a = planner.solve(*s.world, s.start, s.goal, t);
  const PlanResult b = planner.solve(*s.world, s.start, s.goal, t);
  ASSERT_EQ(a.status, PlannerStatus::kExact);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
  EXPECT_EQ(a.stats.segment_checks, b.stats.segment_checks);
}

TEST(AStar, IterationLimitAndNoPathGiveTimeout) {
  const test::Scene s = test::wallWithHole();
  const PlanResult cut = plan(s, 0.2, s.start, s.goal, 10);
  EXPECT_EQ(cut.status, PlannerStatus::kTimeout);
  EXPECT_EQ(cut.stats.iterations, 10u);
  EXPECT_TRUE(cut.path.empty());
  const test::Scene sealed = test::sealedWall();
  const PlanResult none = plan(sealed, 0.5, sealed.start, sealed.goal);
  EXPECT_EQ(none.status, PlannerStatus::kTimeout);
  EXPECT_TRUE(none.path.empty());
  EXPECT_GT(none.stats.iterations, 1000u);  // the start side was flooded
}

TEST(AStar, InvalidStartAndGoal) {
  const test::Scene s = test::pillar();
  AStar planner(AStarOptions{});
  const auto t = TerminationCondition::afterIterations(100);
  EXPECT_EQ(planner.solve(*s.world, Vec3(0, 0, 1.5), s.goal, t).status,
            PlannerStatus::kInvalidStart);
  EXPECT_EQ(planner.solve(*s.world, Vec3(-9, 0, 1.5), s.goal, t).status,
            PlannerStatus::kInvalidStart);
  EXPECT_EQ(planner.solve(*s.world, s.start, Vec3(5, 0, std::nan("")), t).status,
            PlannerStatus::kInvalidGoal);
  EXPECT_EQ(planner.solve(*s.world, s.start, Vec3(0.3, 0, 1.5), t).status,
            PlannerStatus::kInvalidGoal);
}

TEST(AStar, BadOptionsAndOversizedLatticesThrowNamingTheField) {
  auto message = [](AStarOptions o) -> std::string {
    try {
      AStar planner(o);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  AStarOptions o;
  o.resolution_m = 0.0;
  EXPECT_NE(message(o).find("resolution_m"), std::string::npos);
  o.resolution_m = std::nan("");
  EXPECT_NE(message(o).find("resolution_m"), std::string::npos);
  o = AStarOptions{};
  o.max_cells = 0;
  EXPECT_NE(message(o).find("max_cells"), std::string::npos);

  // 10 m box at 0.2 m: 51^3 = 132651 nodes.
  const test::Scene s = test::emptyBox();
  o = AStarOptions{};
  o.max_cells = 100000;
  AStar small(o);
  try {
    (void)small.solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(10));
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_cells"), std::string::npos) << e.what();
  }
  o.max_cells = 132651;
  AStar exact(o);
  EXPECT_EQ(
      exact.solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(10)).status,
      PlannerStatus::kTimeout);
  EXPECT_DOUBLE_EQ(exact.resolutionUsed_m(), 0.2);
}

// With coarsen_to_fit the same 100000-node cap is met by a coarser lattice, which solves.
TEST(AStar, CoarsensTheLatticeToFitTheCap) {
  const test::Scene s = test::emptyBox();
  AStarOptions o;
  o.max_cells = 100000;
  o.coarsen_to_fit = true;
  AStar a(o);
  const auto r = a.solve(*s.world, s.start, s.goal, TerminationCondition::never());
  ASSERT_EQ(r.status, PlannerStatus::kExact);
  // 0.2 * 1.25 = 0.25 m: 41^3 = 68921 nodes fit.
  EXPECT_DOUBLE_EQ(a.resolutionUsed_m(), 0.25);
  EXPECT_GE(r.stats.cost_m, (s.goal - s.start).norm() - 1e-9);
}

}  // namespace
}  // namespace rope::planner
