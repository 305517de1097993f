// The default rrt-rope on drawn straight-edge worlds with an exact optimum, every obstacle an
// axis-aligned box spanning the world along one axis (drawn: x, y or z), start and goal at drawn
// positions and heights (tilted approaches). The optimum is then hypot(L2, the endpoints' offset
// along that axis), L2 the 2-D shortest path of the cross-section, computed exactly on the
// visibility graph of the boxes' corners. Two kinds of world:
// - one corridor: 1-3 walls, each with one way through (a gap at one side, a slot anywhere) or
//   staggered from alternate sides (L, Z and chicane corridors, over-under walls when the axis is
//   horizontal): the taut step's bar, every seed within 0.5% of the optimum;
// - several corridors: also walls with two gaps and 1-2 pillars, so that a rope can settle in a
//   longer corridor than the best: the escape's bar, as on env3's columns, on the runs' median
//   and third quartile.
// Each world is drawn from its own seed; the planner runs with 20 seeds on each.
// ROPE_DRAWN_WORLDS=<n> in the environment draws n worlds of each kind instead of the default.

#include "drawn_worlds.h"

#include "rope/planner/analytic_world.h"
#include "rope/planner/certify.h"
#include "rope/planner/rng.h"
#include "rope/planner/rrt_rope.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <queue>
#include <string>
#include <utility>
#include <vector>

namespace rope::planner {
namespace {

using Vec2 = Eigen::Vector2d;

// A box of the cross-section: [lo, hi] in the two axes across the spanning one.
struct Rect {
  Vec2 lo;
  Vec2 hi;
};

// Whether the open segment (p, q) meets the interior of r (touching its sides or corners is
// allowed: the optimum is the infimum over free paths). Liang-Barsky on r shrunk by a hair.
bool crossesInterior(const Vec2& p, const Vec2& q, const Rect& r) {
  constexpr double kHair = 1e-9;
  const Vec2 lo = r.lo.array() + kHair;
  const Vec2 hi = r.hi.array() - kHair;
  double t0 = 0.0;
  double t1 = 1.0;
  const Vec2 d = q - p;
  for (int a = 0; a < 2; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (p[a] <= lo[a] || p[a] >= hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - p[a]) / d[a];
    double tb = (hi[a] - p[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 >= t1) return false;
  }
  return true;
}

// The 2-D shortest path length from s to g among the rectangles inside [0, size]^2 (Dijkstra on
// the visibility graph of s, g and the rectangles' corners inside the domain); infinity when
// there is none.
double shortest2d(const Vec2& s, const Vec2& g, const std::vector<Rect>& rects, const Vec2& size) {
  std::vector<Vec2> nodes{s, g};
  for (const Rect& r : rects) {
    for (const Vec2& c : {r.lo, Vec2(r.hi.x(), r.lo.y()), Vec2(r.lo.x(), r.hi.y()), r.hi}) {
      if (c.x() > 0.0 && c.x() < size.x() && c.y() > 0.0 && c.y() < size.y()) nodes.push_back(c);
    }
  }
  const auto visible = [&](const Vec2& p, const Vec2& q) {
    return std::none_of(rects.begin(), rects.end(),
                        [&](const Rect& r) { return crossesInterior(p, q, r); });
  };
  std::vector<double> dist(nodes.size(), std::numeric_limits<double>::infinity());
  std::vector<bool> done(nodes.size(), false);
  dist[0] = 0.0;
  for (std::size_t round = 0; round < nodes.size(); ++round) {
    std::size_t u = nodes.size();
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      if (!done[k] && (u == nodes.size() || dist[k] < dist[u])) u = k;
    }
    if (u == nodes.size() || !std::isfinite(dist[u])) break;
    done[u] = true;
    if (u == 1) break;
    for (std::size_t v = 0; v < nodes.size(); ++v) {
      if (done[v]) continue;
      const double w = (nodes[v] - nodes[u]).norm();
      if (dist[u] + w < dist[v] && visible(nodes[u], nodes[v])) dist[v] = dist[u] + w;
    }
  }
  return dist[1];
}

// A point of the cross-section, u in [u_lo, u_hi] and v in [0.5, 7.5], v drawn first (so that
// every compiler draws the same worlds: the order of a constructor's arguments is unspecified).
Vec2 drawPoint(SplitMix64& rng, double u_lo, double u_hi) {
  const double v = rng.uniform(0.5, 7.5);
  return {rng.uniform(u_lo, u_hi), v};
}

struct DrawnWorld {
  std::unique_ptr<AnalyticWorld> world;
  Vec3 start;
  Vec3 goal;
  double optimum_m = 0.0;
  std::string what;
};

// One world of seed `seed`: a 12 x 8 cross-section (u, v), 4 m along the spanning axis w, with
// 1-3 walls across u, each with a gap at one side or a slot anywhere (and with `several`, two
// gaps), or staggered from alternate sides (a chicane); with `several`, 1-2 pillars. Start near
// u = 0, goal near u = 12, at drawn v and w. Every obstacle spans w whole.
DrawnWorld drawWorld(std::uint64_t seed, bool several) {
  SplitMix64 rng(seed);
  const int axis = static_cast<int>(rng.next() % 3);  // the spanning axis w
  const int iu = (axis + 1) % 3;
  const int iv = (axis + 2) % 3;
  const Vec2 size(12.0, 8.0);
  const double depth = 4.0;
  const auto to3 = [&](double u, double v, double w) {
    Vec3 p;
    p[iu] = u;
    p[iv] = v;
    p[axis] = w;
    return p;
  };
  for (;;) {
    std::vector<Rect> rects;
    std::string what;
    const int walls = 1 + static_cast<int>(rng.next() % 3);
    const bool chicane = walls >= 2 && rng.uniform01() < 0.4;
    for (int i = 0; i < walls; ++i) {
      const double u = 2.5 + (i + rng.uniform(0.15, 0.85)) * (7.0 / walls);
      // A wall 0.2-0.6 m thick, or a block up to the walls' spacing (an L corridor round it),
      // inside u in [2, 10], clear of the endpoints' ends.
      const bool block = rng.uniform01() < 0.25;
      const double t = std::min(
          block ? rng.uniform(1.0, std::max(1.2, 7.0 / walls - 0.3)) : rng.uniform(0.2, 0.6),
          2.0 * std::min(u - 2.0, 10.0 - u));
      if (block) what += "block:";
      const Vec2 lo(u - t / 2, -1.0);
      const Vec2 hi(u + t / 2, size.y() + 1.0);
      if (chicane) {  // from alternate sides, leaving a passage of 1.5-3 m
        const double gap = rng.uniform(1.5, 3.0);
        if (i % 2 == 0) {
          rects.push_back({lo, Vec2(hi.x(), size.y() - gap)});
        } else {
          rects.push_back({Vec2(lo.x(), gap), hi});
        }
        what += "stagger ";
        continue;
      }
      // One corridor: a gap at one side or a slot; several: also two gaps.
      const double kind = several ? rng.uniform01() : 0.8 * rng.uniform01();
      const double width = rng.uniform(0.8, 2.5);
      if (kind < 0.4) {  // a gap at one side
        if (rng.uniform01() < 0.5) {
          rects.push_back({lo, Vec2(hi.x(), size.y() - width)});
        } else {
          rects.push_back({Vec2(lo.x(), width), hi});
        }
        what += "side-gap ";
      } else if (kind < 0.8) {  // a gap anywhere: a slot through the wall
        const double c = rng.uniform(width / 2 + 0.3, size.y() - width / 2 - 0.3);
        rects.push_back({lo, Vec2(hi.x(), c - width / 2)});
        rects.push_back({Vec2(lo.x(), c + width / 2), hi});
        what += "slot ";
      } else {  // two gaps
        const double w2 = rng.uniform(0.8, 1.5);
        const double c1 = rng.uniform(1.0, 3.5);
        const double c2 = rng.uniform(c1 + w2 + 0.5, 7.0);
        rects.push_back({lo, Vec2(hi.x(), c1 - w2 / 2)});
        rects.push_back({Vec2(lo.x(), c1 + w2 / 2), Vec2(hi.x(), c2 - w2 / 2)});
        rects.push_back({Vec2(lo.x(), c2 + w2 / 2), hi});
        what += "two-gaps ";
      }
    }
    // Pillars make several corridors (either side of each); in one-corridor worlds, none.
    const int pillars = several ? 1 + static_cast<int>(rng.next() % 2) : 0;
    for (int i = 0; i < pillars; ++i) {
      const double cv = rng.uniform(1.5, 6.5);  // drawn first, as drawPoint
      const Vec2 c(rng.uniform(2.0, 10.0), cv);
      const double h = rng.uniform(0.2, 0.6);
      rects.push_back({c.array() - h, c.array() + h});
      what += "pillar ";
    }
    // Endpoints in free space, clear of every rectangle by 0.3 m.
    const auto freeAt = [&](const Vec2& p) {
      return std::none_of(rects.begin(), rects.end(), [&](const Rect& r) {
        return (p.array() > r.lo.array() - 0.3).all() && (p.array() < r.hi.array() + 0.3).all();
      });
    };
    Vec2 s2 = drawPoint(rng, 0.4, 1.6);
    Vec2 g2 = drawPoint(rng, 10.4, 11.6);
    for (int k = 0; k < 100 && !freeAt(s2); ++k) s2 = drawPoint(rng, 0.4, 1.6);
    for (int k = 0; k < 100 && !freeAt(g2); ++k) g2 = drawPoint(rng, 10.4, 11.6);
    if (!freeAt(s2) || !freeAt(g2)) continue;  // drawn again
    const double sw = rng.uniform(0.2, 3.8);
    const double gw = rng.uniform(0.2, 3.8);

    DrawnWorld d;
    Vec3 lo3 = to3(0.0, 0.0, 0.0);
    Vec3 hi3 = to3(size.x(), size.y(), depth);
    d.world = std::make_unique<AnalyticWorld>(Bounds{lo3, hi3});
    for (const Rect& r : rects) {
      // Past the bounds along w, as the worlds of test_worlds.h: the boxes span the world whole.
      d.world->addBox(to3(r.lo.x(), r.lo.y(), -1.0), to3(r.hi.x(), r.hi.y(), depth + 1.0));
    }
    d.start = to3(s2.x(), s2.y(), sw);
    d.goal = to3(g2.x(), g2.y(), gw);
    d.optimum_m = std::hypot(shortest2d(s2, g2, rects, size), gw - sw);
    d.what = std::string("axis ") + "xyz"[axis] + ": " + what;
    // Blocks that overlap can close the section: then the world is drawn again.
    if (std::isfinite(d.optimum_m)) return d;
  }
}

// The default at delta 0.6 on `worlds` worlds of a kind, 20 seeds each: every run exact,
// certified, from start to goal, never below the optimum nor longer than rrt-rope-fast's path on
// the same seed (the default starts from that rope and keeps only shorter paths). Returns every
// run's excess over the optimum, and prints each world's median and worst.
std::vector<double> excessesOver(bool several, const std::vector<int>& worlds) {
  std::vector<double> all;
  for (const int w : worlds) {
    const DrawnWorld d = drawWorld(static_cast<std::uint64_t>(w), several);
    EXPECT_TRUE(std::isfinite(d.optimum_m)) << "world " << w << " (" << d.what << ")";
    EXPECT_TRUE(d.world->isFree(d.start) && d.world->isFree(d.goal)) << "world " << w;
    if (!std::isfinite(d.optimum_m)) continue;
    std::vector<double> world;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const auto t = TerminationCondition::afterIterations(200000);
      RrtRope planner(RrtRopeOptions::standard(0.6, seed));
      const PlanResult r = planner.solve(*d.world, d.start, d.goal, t);
      RrtRope fast(RrtRopeOptions::fast(0.6, seed));
      const PlanResult f = fast.solve(*d.world, d.start, d.goal, t);
      const std::string at =
          "world " + std::to_string(w) + " (" + d.what + ") seed " + std::to_string(seed);
      EXPECT_EQ(r.status, PlannerStatus::kExact) << at;
      EXPECT_EQ(f.status, PlannerStatus::kExact) << at;
      if (r.status != PlannerStatus::kExact || f.status != PlannerStatus::kExact) continue;
      const double excess = r.stats.cost_m / d.optimum_m - 1.0;
      EXPECT_GE(excess, -1e-9) << at;
      EXPECT_LE(r.stats.cost_m, f.stats.cost_m + 1e-9) << at;
      EXPECT_EQ(firstUncertifiedSegment(*d.world, r.path), -1) << at;
      EXPECT_EQ(r.path.front(), d.start) << at;
      EXPECT_EQ(r.path.back(), d.goal) << at;
      world.push_back(excess);
    }
    drawn::keepWorld(w, d.what, d.optimum_m, std::move(world), all);
  }
  std::sort(all.begin(), all.end());
  return all;
}

// The generator's optimum on a world whose answer is known by hand: a wall with a gap at one
// side, as test_worlds.h's sideGapWall (its optimum in closed form).
TEST(DrawnStraightEdge, TheVisibilityGraphGivesTheOptimumOfAKnownWorld) {
  const std::vector<Rect> wall{{Vec2(5.9, -1.0), Vec2(6.1, 6.0)}};
  const double l2 = shortest2d(Vec2(1.0, 3.0), Vec2(11.0, 4.5), wall, Vec2(12.0, 8.0));
  EXPECT_NEAR(l2, std::hypot(4.9, 3.0) + 0.2 + std::hypot(4.9, 1.5), 1e-12);
  // No wall: the straight line; a wall that closes the section: no path.
  EXPECT_NEAR(shortest2d(Vec2(1, 1), Vec2(11, 7), {}, Vec2(12, 8)), std::hypot(10.0, 6.0), 1e-12);
  const std::vector<Rect> closed{{Vec2(5.9, -1.0), Vec2(6.1, 9.0)}};
  EXPECT_FALSE(std::isfinite(shortest2d(Vec2(1, 1), Vec2(11, 7), closed, Vec2(12, 8))));
}

// One corridor: every run of the default within 0.5% of the optimum.
TEST(DrawnStraightEdge, OneCorridorEverySeedWithinHalfAPercent) {
  const std::vector<double> e = excessesOver(false, drawn::drawnWorlds(24));
  ASSERT_FALSE(e.empty());
  std::printf("one corridor, %zu runs: worst %.3f%% above the optimum\n", e.size(),
              100.0 * e.back());
  EXPECT_LE(e.back(), 0.005);
}

// Corners that only a leg holds: a corner just off an obstacle, whose leg grazes an edge a few
// centimetres from it, where every move the corner's own obstacle suggests turns the leg into
// the edge (worlds 54 and 70 of the one-corridor kind, beyond the default count: a slot in a thin
// wall, then one through a block, approached at a slant). Sliding the corner along the grazed
// edge frees it. Without that, one seed of world 70 ends 0.68% above the optimum; with the edge
// found from samples along the leg too sparse near the corner, one of world 54 ends 2.8% above.
TEST(DrawnStraightEdge, CornersHeldByALegThatGrazesAnEdge) {
  const std::vector<double> e = excessesOver(false, {54, 70});
  ASSERT_EQ(e.size(), 40u);
  EXPECT_LE(e.back(), 0.005);
}

// Several corridors: over every run, the median within 0.5% of the optimum and the third quartile
// within 1% (the escape finds the best corridor on most seeds of most worlds; the worlds whose
// median is above are printed).
TEST(DrawnStraightEdge, SeveralCorridorsMedianWithinHalfAPercent) {
  const std::vector<double> e = excessesOver(true, drawn::drawnWorlds(16));
  ASSERT_FALSE(e.empty());
  const double median = e[e.size() / 2];
  const double q3 = e[(3 * e.size()) / 4];
  std::printf(
      "several corridors, %zu runs: median %.3f%%, q3 %.3f%%, worst %.3f%% above the "
      "optimum\n",
      e.size(), 100.0 * median, 100.0 * q3, 100.0 * e.back());
  EXPECT_LE(median, 0.005);
  EXPECT_LE(q3, 0.01);
}

}  // namespace
}  // namespace rope::planner
