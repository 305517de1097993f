#include "rope/planner/certify.h"

#include "rope/planner/analytic_world.h"
#include "rope/planner/plan_result.h"
#include "rope/planner/rrt_rope.h"
#include "test_worlds.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rope::planner {
namespace {

// A deliberately broken checker: isSegmentFree samples points every step_m (the defect the
// certification must catch), while clearance_m stays exact.
class SamplingChecker final : public CollisionChecker {
 public:
  SamplingChecker(const AnalyticWorld& world, double step_m) : world_(world), step_m_(step_m) {}
  Bounds bounds() const override { return world_.bounds(); }
  bool isFree(const Vec3& p) const override { return world_.isFree(p); }
  bool isSegmentFree(const Vec3& a, const Vec3& b) const override {
    const double n = std::ceil((b - a).norm() / step_m_);
    for (double k = 0; k <= n; ++k) {
      if (!world_.isFree(a + (b - a) * (n > 0 ? k / n : 0.0))) return false;
    }
    return true;
  }
  double clearance_m(const Vec3& p) const override { return world_.clearance_m(p); }

 private:
  const AnalyticWorld& world_;
  double step_m_;
};

TEST(CertifySegment, CatchesACornerGrazedBetweenSamples) {
  AnalyticWorld w(Bounds{Vec3(0, 0, 0), Vec3(10, 10, 10)});
  w.addBox(Vec3(4, 4, 0), Vec3(6, 6, 10));
  // On the line x + y = 8.001 the segment cuts the box's edge (4, 4) for x in [4, 4.001]:
  // every 0.5 m sample is free, the segment is not.
  const Vec3 a(3.0, 5.001, 5.0);
  const Vec3 b(5.5, 2.501, 5.0);
  const SamplingChecker broken(w, 0.5);
  ASSERT_TRUE(broken.isSegmentFree(a, b));  // the defect
  EXPECT_FALSE(w.isSegmentFree(a, b));
  EXPECT_EQ(certifySegmentByClearance(w, a, b), Certification::kBlocked);
  // On x + y = 7.999 it passes the edge on the free side, 0.7 mm away: certified.
  EXPECT_EQ(certifySegmentByClearance(w, Vec3(3.0, 4.999, 5.0), Vec3(5.5, 2.499, 5.0)),
            Certification::kFree);
}

TEST(CertifySegment, CatchesAThinWallAndReportsMissingClearance) {
  AnalyticWorld w(Bounds{Vec3(-2, -2, -2), Vec3(2, 2, 2)});
  w.addBox(Vec3(-0.01, -3, -3), Vec3(0.01, 3, 3));
  EXPECT_EQ(certifySegmentByClearance(w, Vec3(-1.3, 0, 0), Vec3(1.2, 0, 0)),
            Certification::kBlocked);
  EXPECT_EQ(certifySegmentByClearance(w, Vec3(-1.3, 0, 0), Vec3(-0.2, 1, 0)), Certification::kFree);
  const LambdaChecker no_clearance(
      w.bounds(), [](const Vec3&) { return true; }, [](const Vec3&, const Vec3&) { return true; },
      nullptr);
  EXPECT_EQ(certifySegmentByClearance(no_clearance, Vec3(0, 0, 0), Vec3(1, 0, 0)),
            Certification::kUnavailable);
}

TEST(CertifyPath, FirstUncertifiedSegmentIndex) {
  AnalyticWorld w(Bounds{Vec3(-2, -2, -2), Vec3(2, 2, 2)});
  w.addBox(Vec3(-0.01, -3, -3), Vec3(0.01, 0, 3));
  EXPECT_EQ(firstUncertifiedSegment(w, {Vec3(-1, 1, 0), Vec3(1, 1, 0), Vec3(1, -1, 0)}), -1);
  EXPECT_EQ(firstUncertifiedSegment(w, {Vec3(-1, 1, 0), Vec3(-1, -1, 0), Vec3(1, -1, 0)}), 1);
}

TEST(CertifyPlanner, BrokenCheckerMakesThePlannerReportUncertified) {
  // A 2 cm wall with a hole far off the straight line: with 0.5 m sampling, branches cross the
  // wall and the search "succeeds"; the exact re-check must refuse the path.
  AnalyticWorld w(Bounds{Vec3(-6, -6, -3), Vec3(6, 6, 3)});
  w.addBox(Vec3(-0.01, -7, -4), Vec3(0.01, 5, 4));
  const SamplingChecker broken(w, 0.5);
  RrtRopeOptions options;
  options.seed = 7;
  RrtRope planner(options);
  const PlanResult r = planner.solve(broken, Vec3(-5, 0, 0), Vec3(5, 0, 0),
                                     TerminationCondition::afterIterations(20000));
  EXPECT_EQ(r.status, PlannerStatus::kUncertified);
  EXPECT_TRUE(r.path.empty());
}

TEST(CertifyPlanner, EveryReturnedSegmentIsCertifiedOnTautPaths) {
  // Taut paths graze the pillar's edges and the corridor's corner: each segment must still pass
  // the exact clearance walk and the exact slab test.
  for (auto make : {test::lCorridor, test::pillar, test::wallWithHole}) {
    const test::Scene s = make();
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      RrtRopeOptions options;
      options.seed = seed;
      options.delta_m = 0.1;
      RrtRope planner(options);
      const PlanResult r =
          planner.solve(*s.world, s.start, s.goal, TerminationCondition::afterIterations(20000));
      ASSERT_EQ(r.status, PlannerStatus::kExact);
      for (std::size_t i = 0; i + 1 < r.path.size(); ++i) {
        ASSERT_EQ(certifySegmentByClearance(*s.world, r.path[i], r.path[i + 1]),
                  Certification::kFree)
            << "segment " << i << " seed " << seed;
        ASSERT_TRUE(s.world->isSegmentFree(r.path[i], r.path[i + 1]));
      }
    }
  }
}

}  // namespace
}  // namespace rope::planner

namespace rope::planner {
namespace {

TEST(CertifyPathRepairing, DropsAWaypointWhereTheClearanceBoundIsLoose) {
  // Free space: z < 1 blocked; the true clearance is z - 1. Around q the checker's bound drops
  // to 0 (a loose lower bound, as voxel maps have), so q itself and the pieces touching it
  // cannot be certified, while the straight segment over it can (its walk steps past q).
  const Bounds b{Vec3(-10, -10, 0), Vec3(10, 10, 10)};
  const Vec3 q(0, 0, 3.5);
  const auto bound = [q](const Vec3& p) { return (p - q).norm() < 0.05 ? 0.0 : p.z() - 1.0; };
  const LambdaChecker checker(
      b, [bound](const Vec3& p) { return bound(p) > 0.0; }, nullptr, bound);
  std::vector<Vec3> path{Vec3(-4, 0, 3.5), Vec3(-2, 0, 3.5), q, Vec3(2, 0, 3.5), Vec3(4, 0, 3.5)};
  EXPECT_EQ(firstUncertifiedSegment(checker, path), 1);
  ASSERT_TRUE(certifyPathRepairing(checker, path));
  EXPECT_EQ(path.size(), 4u);
  EXPECT_EQ(firstUncertifiedSegment(checker, path), -1);
  EXPECT_NEAR(pathCost_m(path), 8.0, 1e-12);
  // A waypoint in blocked space that cannot be dropped is not repaired...
  std::vector<Vec3> to_q{Vec3(-2, 0, 3.5), q};
  EXPECT_FALSE(certifyPathRepairing(checker, to_q));
  // ...while one that can is dropped, and the path only gets shorter.
  std::vector<Vec3> through{Vec3(-4, 0, 3.5), Vec3(0, 0, 0.5), Vec3(4, 0, 3.5)};
  ASSERT_TRUE(certifyPathRepairing(checker, through));
  EXPECT_EQ(through.size(), 2u);
}

}  // namespace
}  // namespace rope::planner
