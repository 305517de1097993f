// The default rrt-rope on drawn worlds of walls with windows, with an exact optimum: 1-3 walls
// across a 12 x 8 x 4 m box, each 0.1-1.5 m thick with one rectangular window (0.8-2.5 m each
// way, anywhere in the wall), so that a path must thread each window in turn, at its rims when
// the endpoints do not see each other through it. The shortest path is then a polyline through one
// point on each window's entry face and one on its exit face (the free space between walls and
// inside a window is convex), and its length is a convex function of those points over the
// faces' rectangles: the optimum is found by exact minimisation over one point at a time until
// nothing moves (block coordinate descent on a smooth convex function).
// ROPE_DRAWN_WORLDS=<n> in the environment draws n worlds instead of the default.

#include "drawn_worlds.h"

#include "rope/planner/analytic_world.h"
#include "rope/planner/certify.h"
#include "rope/planner/rng.h"
#include "rope/planner/rrt_rope.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace rope::planner {
namespace {

// A window's face: the plane x = u, the rectangle [lo, hi] in (y, z).
struct Face {
  double u;
  Eigen::Vector2d lo;
  Eigen::Vector2d hi;
};

// The point of face f minimising |a - p| + |p - b|, for a before the face and b beyond it (along
// x): where the segment crosses the plane when that is inside the rectangle, else on its
// boundary (the function is convex, so its minimum over the rectangle is on the rim when the
// plane's minimum is outside), each edge by golden section.
Vec3 bestOnFace(const Vec3& a, const Vec3& b, const Face& f) {
  const auto cost = [&](const Vec3& p) { return (p - a).norm() + (b - p).norm(); };
  const double t = (f.u - a.x()) / (b.x() - a.x());
  const Vec3 cross = a + t * (b - a);
  if (cross.y() >= f.lo.x() && cross.y() <= f.hi.x() && cross.z() >= f.lo.y() &&
      cross.z() <= f.hi.y()) {
    return cross;
  }
  const Vec3 c00(f.u, f.lo.x(), f.lo.y()), c10(f.u, f.hi.x(), f.lo.y());
  const Vec3 c01(f.u, f.lo.x(), f.hi.y()), c11(f.u, f.hi.x(), f.hi.y());
  Vec3 best = c00;
  for (const auto& [p, q] :
       {std::pair{c00, c10}, std::pair{c10, c11}, std::pair{c11, c01}, std::pair{c01, c00}}) {
    double lo = 0.0;
    double hi = 1.0;
    for (int it = 0; it < 200; ++it) {
      const double s1 = lo + (hi - lo) / 3.0;
      const double s2 = hi - (hi - lo) / 3.0;
      if (cost(p + s1 * (q - p)) < cost(p + s2 * (q - p))) {
        hi = s2;
      } else {
        lo = s1;
      }
    }
    const Vec3 x = p + 0.5 * (lo + hi) * (q - p);
    if (cost(x) < cost(best)) best = x;
  }
  return best;
}

// The shortest path length from s to g through the faces in order (block coordinate descent).
double shortestThrough(const Vec3& s, const Vec3& g, const std::vector<Face>& faces) {
  std::vector<Vec3> p{s};
  for (const Face& f : faces) {
    p.push_back(Vec3(f.u, 0.5 * (f.lo.x() + f.hi.x()), 0.5 * (f.lo.y() + f.hi.y())));
  }
  p.push_back(g);
  const auto length = [&]() {
    double l = 0.0;
    for (std::size_t k = 0; k + 1 < p.size(); ++k) l += (p[k + 1] - p[k]).norm();
    return l;
  };
  double last = length();
  for (int sweep = 0; sweep < 200000; ++sweep) {
    for (std::size_t k = 1; k + 1 < p.size(); ++k) {
      p[k] = bestOnFace(p[k - 1], p[k + 1], faces[k - 1]);
    }
    const double now = length();
    if (last - now < 1e-13) return now;
    last = now;
  }
  return last;
}

// An endpoint, x in [x_lo, x_hi], z drawn first, then y, then x (so that every compiler draws
// the same worlds: the order of a constructor's arguments is unspecified).
Vec3 drawPoint(SplitMix64& rng, double x_lo, double x_hi) {
  const double z = rng.uniform(0.3, 3.7);
  const double y = rng.uniform(0.4, 7.6);
  return {rng.uniform(x_lo, x_hi), y, z};
}

struct WindowWorld {
  std::unique_ptr<AnalyticWorld> world;
  Vec3 start;
  Vec3 goal;
  double optimum_m = 0.0;
  std::string what;
};

WindowWorld drawWindows(std::uint64_t seed) {
  SplitMix64 rng(seed);
  const Vec3 size(12.0, 8.0, 4.0);
  WindowWorld d;
  d.world = std::make_unique<AnalyticWorld>(Bounds{Vec3::Zero(), size});
  const int walls = 1 + static_cast<int>(rng.next() % 3);
  std::vector<Face> faces;
  for (int i = 0; i < walls; ++i) {
    const double u = 2.5 + (i + rng.uniform(0.2, 0.8)) * (7.0 / walls);
    // Thick walls stay apart: the centres are at least 0.4 of the spacing apart.
    const double t = std::min(rng.uniform01() < 0.3 ? rng.uniform(0.6, 1.5) : rng.uniform(0.1, 0.5),
                              0.35 * (7.0 / walls));
    const double wy = rng.uniform(0.8, 2.5);
    const double wz = rng.uniform(0.8, 2.5);
    const double cy = rng.uniform(wy / 2 + 0.2, size.y() - wy / 2 - 0.2);
    const double cz = rng.uniform(wz / 2 + 0.2, size.z() - wz / 2 - 0.2);
    const Eigen::Vector2d lo(cy - wy / 2, cz - wz / 2);
    const Eigen::Vector2d hi(cy + wy / 2, cz + wz / 2);
    const double x0 = u - t / 2;
    const double x1 = u + t / 2;
    // The wall round the window, past the bounds as the worlds of test_worlds.h.
    d.world->addBox(Vec3(x0, -1.0, -1.0), Vec3(x1, lo.x(), size.z() + 1.0));
    d.world->addBox(Vec3(x0, hi.x(), -1.0), Vec3(x1, size.y() + 1.0, size.z() + 1.0));
    d.world->addBox(Vec3(x0, lo.x(), -1.0), Vec3(x1, hi.x(), lo.y()));
    d.world->addBox(Vec3(x0, lo.x(), hi.y()), Vec3(x1, hi.x(), size.z() + 1.0));
    faces.push_back({x0, lo, hi});
    faces.push_back({x1, lo, hi});
    char what[64];
    std::snprintf(what, sizeof(what), "wall %.2f m, window %.1f x %.1f; ", t, wy, wz);
    d.what += what;
  }
  d.start = drawPoint(rng, 0.4, 1.6);
  d.goal = drawPoint(rng, 10.4, 11.6);
  d.optimum_m = shortestThrough(d.start, d.goal, faces);
  return d;
}

// The generator's optimum where it is known by hand: one thin wall, endpoints level with the
// window's lower edge and beside it, so that the path bends once over the middle of that edge.
TEST(DrawnWindows, TheOptimumOfAKnownWorld) {
  const std::vector<Face> window{{6.0, Eigen::Vector2d(3.0, 2.0), Eigen::Vector2d(5.0, 3.0)}};
  const Vec3 s(1.0, 4.0, 1.0);
  const Vec3 g(11.0, 4.0, 1.0);
  // Through (6, 4, 2): two legs of hypot(5, 1).
  EXPECT_NEAR(shortestThrough(s, g, window), 2.0 * std::hypot(5.0, 1.0), 1e-9);
  // Seen through the window: the straight line.
  EXPECT_NEAR(shortestThrough(Vec3(1, 3.5, 2.5), Vec3(11, 4.5, 2.5), window), std::hypot(10.0, 1.0),
              1e-12);
  // Two faces of a thick window, a corner at each rim: the path over the lower edge, level.
  const std::vector<Face> thick{{5.5, Eigen::Vector2d(3.0, 2.0), Eigen::Vector2d(5.0, 3.0)},
                                {6.5, Eigen::Vector2d(3.0, 2.0), Eigen::Vector2d(5.0, 3.0)}};
  EXPECT_NEAR(shortestThrough(s, g, thick), 2.0 * std::hypot(4.5, 1.0) + 1.0, 1e-9);
}

// Every run of the default at delta 0.6 on `worlds` within 0.5% of the optimum, certified, never
// below it; prints each world's median and worst, and returns every run's excess, sorted.
std::vector<double> excessesOver(const std::vector<int>& worlds) {
  std::vector<double> all;
  for (const int w : worlds) {
    const WindowWorld d = drawWindows(static_cast<std::uint64_t>(w));
    EXPECT_TRUE(d.world->isFree(d.start) && d.world->isFree(d.goal)) << "world " << w;
    if (!d.world->isFree(d.start) || !d.world->isFree(d.goal)) continue;
    std::vector<double> world;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      RrtRope planner(RrtRopeOptions::standard(0.6, seed));
      const PlanResult r =
          planner.solve(*d.world, d.start, d.goal, TerminationCondition::afterIterations(200000));
      const std::string at =
          "world " + std::to_string(w) + " (" + d.what + ") seed " + std::to_string(seed);
      EXPECT_EQ(r.status, PlannerStatus::kExact) << at;
      if (r.status != PlannerStatus::kExact) continue;
      const double excess = r.stats.cost_m / d.optimum_m - 1.0;
      EXPECT_GE(excess, -1e-9) << at;
      EXPECT_EQ(firstUncertifiedSegment(*d.world, r.path), -1) << at;
      EXPECT_LE(excess, 0.005) << at;
      world.push_back(excess);
    }
    drawn::keepWorld(w, d.what, d.optimum_m, std::move(world), all);
  }
  std::sort(all.begin(), all.end());
  return all;
}

TEST(DrawnWindows, EverySeedWithinHalfAPercent) {
  const std::vector<double> all = excessesOver(drawn::drawnWorlds(16));
  ASSERT_FALSE(all.empty());
  std::printf("windows, %zu runs: median %.3f%%, worst %.3f%% above the optimum\n", all.size(),
              100.0 * all[all.size() / 2], 100.0 * all.back());
}

// A corner on a rim whose edge line's minimum lies far beyond the first obstacle its leg meets,
// past every halving of the line (world 54, beyond the default count: one seed ended 0.63% above
// the optimum).
TEST(DrawnWindows, ACornerSlidesAlongItsRimUpToTheFarSide) {
  const std::vector<double> all = excessesOver({54});
  ASSERT_EQ(all.size(), 20u);
}

// Corners held by a rim their leg crosses or by each other: a leg from the start straight to a
// corner on the far rim, through the near rim a centimetre clear (world 41 seed 19, world 86
// seed 15: no contact was put there, as the leg passes nearer still just before its corner), a
// corner just short of the near rim that its leg grazes (world 41 seed 10), and two corners on
// the two rims each pinning the other's leg. Before, those seeds ended 1.4% to 4.1% above the
// optimum.
TEST(DrawnWindows, CornersAtANearRimThatTheLegCrosses) {
  const std::vector<double> all = excessesOver({41, 86});
  ASSERT_EQ(all.size(), 40u);
}

// Two corners on the rims of the middle of three windows, each pinning the other's leg: a
// round moved them a fraction of a millimetre, less than the convergence test asks, and the
// step stopped 0.64% above the optimum (world 148 seed 14) until small rounds were extrapolated.
TEST(DrawnWindows, PinnedCornersDoNotCrawl) {
  const std::vector<double> all = excessesOver({148});
  ASSERT_EQ(all.size(), 20u);
}

// A leg from a corner on the first window to a tight corner on the far rim of the second,
// grazing the second's near rim 15 cm before its end: between the even samples, and not the
// lowest of them (the run-up to the tight end is lower), so no corner was put there and the far
// corner stayed 6 cm along its rim from the vertex (world 121 seed 2, 0.51% above the optimum).
TEST(DrawnWindows, AGrazeJustBeforeATightEnd) {
  const std::vector<double> all = excessesOver({121});
  ASSERT_EQ(all.size(), 20u);
}

}  // namespace
}  // namespace rope::planner
