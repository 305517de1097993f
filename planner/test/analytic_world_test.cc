#include "rope/planner/analytic_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace rope::planner {
namespace {

TEST(AnalyticWorld, PointsSegmentsAndClearanceAroundABox) {
  AnalyticWorld w(Bounds{Vec3(0, 0, 0), Vec3(10, 10, 10)});
  w.addBox(Vec3(4, 4, 0), Vec3(6, 6, 10));
  EXPECT_TRUE(w.isFree(Vec3(1, 1, 1)));
  EXPECT_FALSE(w.isFree(Vec3(5, 5, 5)));
  EXPECT_FALSE(w.isFree(Vec3(4, 5, 5)));  // closed box: the face is blocked
  EXPECT_FALSE(w.isSegmentFree(Vec3(1, 5, 5), Vec3(9, 5, 5)));
  EXPECT_TRUE(w.isSegmentFree(Vec3(1, 3.9, 5), Vec3(9, 3.9, 5)));
  // A segment through the box's edge line (x = 4, y = 4) touches it.
  EXPECT_FALSE(w.isSegmentFree(Vec3(3, 5, 5), Vec3(5, 3, 5)));
  // One that passes the edge by 1e-3 is free.
  EXPECT_TRUE(w.isSegmentFree(Vec3(3, 4.999, 5), Vec3(4.999, 3, 5)));
  EXPECT_NEAR(w.clearance_m(Vec3(3, 3, 5)), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(w.clearance_m(Vec3(2, 5, 5)), 2.0, 1e-12);
  EXPECT_NEAR(w.clearance_m(Vec3(0.5, 1, 5)), 0.5, 1e-12);  // the bounds' face
  EXPECT_LE(w.clearance_m(Vec3(5, 5, 5)), 0.0);
}

TEST(AnalyticWorld, SphereSegmentDistanceIsExact) {
  AnalyticWorld w(Bounds{Vec3(-5, -5, -5), Vec3(5, 5, 5)});
  w.addSphere(Vec3(0, 0, 0), 1.0);
  EXPECT_FALSE(w.isSegmentFree(Vec3(-3, 0.99, 0), Vec3(3, 0.99, 0)));
  EXPECT_TRUE(w.isSegmentFree(Vec3(-3, 1.01, 0), Vec3(3, 1.01, 0)));
  EXPECT_NEAR(w.clearance_m(Vec3(0, 3, 0)), 2.0, 1e-12);
}

TEST(AnalyticWorld, RejectsBadInput) {
  EXPECT_THROW(AnalyticWorld(Bounds{Vec3(0, 0, 0), Vec3(0, 1, 1)}), std::invalid_argument);
  AnalyticWorld w(Bounds{Vec3(0, 0, 0), Vec3(1, 1, 1)});
  EXPECT_THROW(w.addBox(Vec3(0.5, 0.5, 0.5), Vec3(0.5, 0.6, 0.6)), std::invalid_argument);
  EXPECT_THROW(w.addSphere(Vec3(0.5, 0.5, 0.5), 0.0), std::invalid_argument);
  EXPECT_THROW(w.addSphere(Vec3(0.5, 0.5, 0.5), -1.0), std::invalid_argument);
  EXPECT_FALSE(w.isFree(Vec3(std::nan(""), 0.5, 0.5)));
}

}  // namespace
}  // namespace rope::planner
