// A seeded property test of every planner rope::planner offers: on drawn worlds (random boxes
// and walls, a large open cavern, narrow shafts, a field of balls behind a LambdaChecker), drawn
// endpoints, deltas drawn log-uniformly over the accepted range [1e-4, 100] m and drawn seeds,
// each run returns a certified path (from the start to the goal, every waypoint and segment free
// per the checker) or a documented failure status with no path, and never throws or crashes.
// Runs are bounded by an iteration cap and a short wall-clock limit; the property holds whenever
// a condition fires, so the limits only decide how much of each run is exercised.
// ROPE_PROPERTY_TRIALS=<n> in the environment runs n trials instead of the default.

#include "rope/planner/a_star.h"
#include "rope/planner/analytic_world.h"
#include "rope/planner/certify.h"
#include "rope/planner/path_shorteners.h"
#include "rope/planner/rng.h"
#include "rope/planner/rrt.h"
#include "rope/planner/rrt_rope.h"
#include "rope/planner/rrt_rope_auto.h"
#include "rope/planner/rrt_star.h"
#include "test_worlds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace rope::planner {
namespace {

constexpr double kMinDelta_m = 1e-4;  // the accepted range of delta (rope_plan's --delta)
constexpr double kMaxDelta_m = 100.0;

double logUniform(SplitMix64& rng, double lo, double hi) {
  return std::exp(rng.uniform(std::log(lo), std::log(hi)));
}

std::uint64_t below(SplitMix64& rng, std::uint64_t n) { return rng.next() % n; }

Vec3 uniformIn(const Bounds& b, SplitMix64& rng) {
  return {rng.uniform(b.min_m.x(), b.max_m.x()), rng.uniform(b.min_m.y(), b.max_m.y()),
          rng.uniform(b.min_m.z(), b.max_m.z())};
}

// A free point of `region` by rejection; the last draw when none is found (then possibly
// blocked: a documented invalid endpoint).
Vec3 freeIn(const CollisionChecker& c, const Bounds& region, SplitMix64& rng) {
  Vec3 p = uniformIn(region, rng);
  for (int k = 0; k < 400 && !c.isFree(p); ++k) p = uniformIn(region, rng);
  return p;
}

struct World {
  std::string kind;
  std::unique_ptr<CollisionChecker> checker;
  // Where the endpoints are drawn most of the time (a narrow shaft's two chambers).
  Bounds start_region;
  Bounds goal_region;
};

// A wall across `axis` from `at` to `at + t` with the hole [h_lo, h_hi] in the other two axes,
// as the four boxes around the hole (an empty hole: a sealed wall).
void addWallWithHole(AnalyticWorld& w, const Bounds& b, int axis, double at, double t,
                     const Vec3& h_lo, const Vec3& h_hi) {
  const int u = (axis + 1) % 3;
  const int v = (axis + 2) % 3;
  const Vec3 out_lo = b.min_m - Vec3::Constant(1.0);
  const Vec3 out_hi = b.max_m + Vec3::Constant(1.0);
  const auto box = [&](double u0, double u1, double v0, double v1) {
    if (!(u0 < u1) || !(v0 < v1)) return;
    Vec3 lo;
    Vec3 hi;
    lo[axis] = at;
    hi[axis] = at + t;
    lo[u] = u0;
    hi[u] = u1;
    lo[v] = v0;
    hi[v] = v1;
    w.addBox(lo, hi);
  };
  const double hu0 = std::clamp(h_lo[u], out_lo[u], out_hi[u]);
  const double hu1 = std::clamp(h_hi[u], hu0, out_hi[u]);
  const double hv0 = std::clamp(h_lo[v], out_lo[v], out_hi[v]);
  const double hv1 = std::clamp(h_hi[v], hv0, out_hi[v]);
  if (!(hu0 < hu1) || !(hv0 < hv1)) {
    box(out_lo[u], out_hi[u], out_lo[v], out_hi[v]);
    return;
  }
  box(out_lo[u], hu0, out_lo[v], out_hi[v]);
  box(hu1, out_hi[u], out_lo[v], out_hi[v]);
  box(hu0, hu1, out_lo[v], hv0);
  box(hu0, hu1, hv1, out_hi[v]);
}

World boxesAndWalls(SplitMix64& rng) {
  const Vec3 size{rng.uniform(3, 30), rng.uniform(3, 30), rng.uniform(3, 30)};
  const Bounds b{Vec3::Zero(), size};
  auto w = std::make_unique<AnalyticWorld>(b);
  const std::uint64_t boxes = below(rng, 13);
  for (std::uint64_t k = 0; k < boxes; ++k) {
    const Vec3 lo = uniformIn(b, rng);
    const Vec3 ext(logUniform(rng, 0.05, size.x() / 2), logUniform(rng, 0.05, size.y() / 2),
                   logUniform(rng, 0.05, size.z() / 2));
    w->addBox(lo, lo + ext);
  }
  const std::uint64_t walls = below(rng, 3);
  for (std::uint64_t k = 0; k < walls; ++k) {
    const int axis = static_cast<int>(below(rng, 3));
    const double at = rng.uniform(0.2, 0.8) * size[axis];
    const double t = logUniform(rng, 0.02, 1.0);
    const Vec3 h_lo = uniformIn(b, rng);
    // One wall in four is sealed: no path.
    const double hole = below(rng, 4) == 0 ? 0.0 : logUniform(rng, 0.05, 3.0);
    addWallWithHole(*w, b, axis, at, t, h_lo, h_lo + Vec3::Constant(hole));
  }
  return {"boxes-and-walls", std::move(w), b, b};
}

// A large open cavern: test::caveShaft (two drifts, a floor shaft) one time in two, else a
// hall of 40-120 m with a few pillars.
World cavern(SplitMix64& rng) {
  if (below(rng, 2) == 0) {
    test::Scene s = test::caveShaft();
    const Bounds b = s.world->bounds();
    return {"cave-shaft", std::move(s.world), b, b};
  }
  const Vec3 size{rng.uniform(40, 120), rng.uniform(40, 120), rng.uniform(30, 100)};
  const Bounds b{Vec3::Zero(), size};
  auto w = std::make_unique<AnalyticWorld>(b);
  const std::uint64_t pillars = below(rng, 5);
  for (std::uint64_t k = 0; k < pillars; ++k) {
    const Vec3 c = uniformIn(b, rng);
    const double half = logUniform(rng, 0.3, 8.0);
    w->addBox(Vec3(c.x() - half, c.y() - half, -1), Vec3(c.x() + half, c.y() + half, size.z() + 1));
  }
  return {"open-cavern", std::move(w), b, b};
}

// Two chambers joined by a narrow vertical shaft (0.02-1.5 m wide, 2-20 m long) through a slab
// of rock; one time in two a second slab makes a dog-leg with its own shaft elsewhere.
World narrowShaft(SplitMix64& rng) {
  const double width = rng.uniform(4, 15);
  const double lower = rng.uniform(2, 8);
  const double rock = rng.uniform(2, 20);
  const double upper = rng.uniform(2, 8);
  const bool dogleg = below(rng, 2) == 0;
  const double gap = dogleg ? rng.uniform(0.5, 3) : 0.0;
  const double rock2 = dogleg ? rng.uniform(1, 6) : 0.0;
  const double height = lower + rock + gap + rock2 + upper;
  const Bounds b{Vec3::Zero(), Vec3(width, width, height)};
  auto w = std::make_unique<AnalyticWorld>(b);
  auto slab = [&](double z0, double z1) {
    const double shaft = logUniform(rng, 0.02, 1.5);
    const Vec3 at{rng.uniform(0, width - shaft), rng.uniform(0, width - shaft), 0.0};
    addWallWithHole(*w, b, 2, z0, z1 - z0, at, at + Vec3(shaft, shaft, 0));
  };
  slab(lower, lower + rock);
  if (dogleg) slab(lower + rock + gap, lower + rock + gap + rock2);
  const Bounds bottom{Vec3::Zero(), Vec3(width, width, lower)};
  const Bounds top{Vec3(0, 0, height - upper), Vec3(width, width, height)};
  return {"narrow-shaft", std::move(w), bottom, top};
}

// Balls behind a LambdaChecker whose segments are checked by stepping along the exact clearance
// (no isSegmentFree of its own, no blocked balls).
World ballField(SplitMix64& rng) {
  const Vec3 size{rng.uniform(5, 25), rng.uniform(5, 25), rng.uniform(5, 25)};
  const Bounds b{Vec3::Zero(), size};
  struct Ball {
    Vec3 c;
    double r;
  };
  std::vector<Ball> balls;
  const std::uint64_t n = 1 + below(rng, 20);
  for (std::uint64_t k = 0; k < n; ++k) {
    balls.push_back({uniformIn(b, rng), logUniform(rng, 0.05, size.minCoeff() / 3)});
  }
  auto clearance = [balls, b](const Vec3& p) {
    double d = std::min((p - b.min_m).minCoeff(), (b.max_m - p).minCoeff());
    for (const Ball& ball : balls) d = std::min(d, (p - ball.c).norm() - ball.r);
    return d;
  };
  auto is_free = [clearance](const Vec3& p) { return clearance(p) > 0.0; };
  auto w = std::make_unique<LambdaChecker>(b, is_free, nullptr, clearance);
  return {"ball-field", std::move(w), b, b};
}

struct Endpoints {
  Vec3 start;
  Vec3 goal;
};

Endpoints drawEndpoints(const World& w, SplitMix64& rng) {
  const CollisionChecker& c = *w.checker;
  const Bounds b = c.bounds();
  const std::uint64_t mode = below(rng, 20);
  if (mode < 12) return {freeIn(c, w.start_region, rng), freeIn(c, w.goal_region, rng)};
  if (mode < 14) return {uniformIn(b, rng), uniformIn(b, rng)};  // possibly blocked
  if (mode < 15) {                                               // the same point
    const Vec3 p = freeIn(c, b, rng);
    return {p, p};
  }
  if (mode < 16) {  // the goal outside the bounds
    return {freeIn(c, b, rng), b.max_m + Vec3::Constant(rng.uniform(0.01, 5))};
  }
  // Close to each other (1 mm to 1 m), both free.
  const Vec3 s = freeIn(c, b, rng);
  Vec3 g = s + Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)}.normalized() *
                   logUniform(rng, 1e-3, 1.0);
  return {s, g};
}

struct PlannerCase {
  std::string name;
  bool anytime = false;  // runs until the condition: given fewer iterations
  std::function<std::unique_ptr<Planner>(double delta_m, std::uint64_t seed)> make;
};

// Every planner of rope::planner, configured as planner_registry.cc (rope::planner_ompl) builds
// the registered names from PlannerConfig{delta_m, seed}, and the auto-delta chooser.
std::vector<PlannerCase> plannerCases() {
  std::vector<PlannerCase> out;
  const auto rope = [](const std::string& name,
                       std::function<void(RrtRopeOptions&)> adjust) -> PlannerCase {
    return {name, false, [name, adjust](double delta_m, std::uint64_t seed) {
              RrtRopeOptions o;
              o.delta_m = delta_m;
              o.epsilon_m = delta_m;
              o.seed = seed;
              adjust(o);
              return std::unique_ptr<Planner>(std::make_unique<RrtRope>(o, name));
            }};
  };
  out.push_back(
      rope("rrt-rope", [](RrtRopeOptions& o) { o = RrtRopeOptions::standard(o.delta_m, o.seed); }));
  out.push_back(rope("rrt-rope-fast", [](RrtRopeOptions&) {}));
  out.push_back(rope("rrt-rope-paper",
                     [](RrtRopeOptions& o) { o = RrtRopeOptions::paper(o.delta_m, o.seed); }));
  out.push_back(
      rope("rrt-rope-informed", [](RrtRopeOptions& o) { o.informed_continuation = true; }));
  out.push_back(rope("rrt-rope-escape", [](RrtRopeOptions& o) {
    o.restarts = 3;
    o.informed_continuation = true;
    o.shortening.taut_corners = true;
    o.shortening.taut_clearance_m = 0.1;
  }));
  out.push_back(rope("rrt-rope-eps", [](RrtRopeOptions& o) { o.use_epsilon = true; }));
  out.push_back(rope("rrt-connect", [](RrtRopeOptions& o) { o.shorten = false; }));
  out.push_back(rope("rrt-connect-eps", [](RrtRopeOptions& o) {
    o.shorten = false;
    o.use_epsilon = true;
  }));
  out.push_back({"rrt-rope-auto", false, [](double delta_m, std::uint64_t seed) {
                   RrtRopeAutoOptions a;
                   a.rope.seed = seed;
                   a.rope.informed_continuation = true;
                   a.candidates_m = {delta_m, std::min(kMaxDelta_m, 2.0 * delta_m)};
                   if (delta_m * 2.0 > kMaxDelta_m) a.candidates_m = {delta_m, delta_m / 2.0};
                   return std::unique_ptr<Planner>(std::make_unique<RrtRopeAuto>(a));
                 }});
  out.push_back({"rrt", false, [](double delta_m, std::uint64_t seed) {
                   RrtOptions r;
                   r.epsilon_m = delta_m;
                   r.seed = seed;
                   return std::unique_ptr<Planner>(std::make_unique<Rrt>(r));
                 }});
  for (const char* name : {"rrt-star", "informed-rrt-star", "informed-rrt-star-noeps"}) {
    const std::string n = name;
    out.push_back({n, true, [n](double delta_m, std::uint64_t seed) {
                     RrtStarOptions r;
                     r.epsilon_m = delta_m;
                     r.seed = seed;
                     r.informed = n != "rrt-star";
                     r.use_epsilon = n != "informed-rrt-star-noeps";
                     return std::unique_ptr<Planner>(std::make_unique<RrtStar>(r, n));
                   }});
  }
  out.push_back({"a-star", false, [](double, std::uint64_t) {
                   AStarOptions a;
                   a.coarsen_to_fit = true;
                   a.max_cells = 200'000;  // the registry's 20 M: the same code, a slower test
                   return std::unique_ptr<Planner>(std::make_unique<AStar>(a));
                 }});
  for (const PathShortener k : {PathShortener::kPartialShortcut, PathShortener::kNodePruning,
                                PathShortener::kElasticStrips}) {
    out.push_back({toString(k), false, [k](double delta_m, std::uint64_t seed) {
                     ShortenedRrtConnectOptions r;
                     r.shortener = k;
                     r.delta_m = delta_m;
                     r.seed = seed;
                     return std::unique_ptr<Planner>(std::make_unique<ShortenedRrtConnect>(r));
                   }});
  }
  return out;
}

// The property of one run: a certified path from start to goal, or a documented failure with
// no path (an invalid endpoint only when it is one).
void expectCertifiedOrDocumented(const CollisionChecker& c, const Vec3& start, const Vec3& goal,
                                 const PlanResult& r) {
  const Bounds b = c.bounds();
  const bool start_ok = b.contains(start) && c.isFree(start);
  const bool goal_ok = b.contains(goal) && c.isFree(goal);
  switch (r.status) {
    case PlannerStatus::kExact: {
      ASSERT_TRUE(start_ok && goal_ok);
      ASSERT_GE(r.path.size(), 1U);
      EXPECT_EQ(r.path.front(), start);
      EXPECT_EQ(r.path.back(), goal);
      for (const Vec3& p : r.path) EXPECT_TRUE(c.isFree(p)) << p.transpose();
      for (std::size_t i = 0; i + 1 < r.path.size(); ++i) {
        EXPECT_TRUE(c.isSegmentFree(r.path[i], r.path[i + 1])) << "segment " << i;
      }
      EXPECT_EQ(firstUncertifiedSegment(c, r.path), -1);
      EXPECT_TRUE(std::isfinite(r.stats.cost_m));
      EXPECT_NEAR(r.stats.cost_m, pathCost_m(r.path), 1e-9 * (1.0 + r.stats.cost_m));
      EXPECT_GE(r.stats.cost_m, (goal - start).norm() * (1.0 - 1e-12) - 1e-12);
      return;
    }
    case PlannerStatus::kInvalidStart:
      EXPECT_FALSE(start_ok);
      break;
    case PlannerStatus::kInvalidGoal:
      EXPECT_TRUE(start_ok);
      EXPECT_FALSE(goal_ok);
      break;
    case PlannerStatus::kTimeout:
    case PlannerStatus::kUncertified:
      EXPECT_TRUE(start_ok && goal_ok);
      break;
    default:
      ADD_FAILURE() << "undocumented status " << static_cast<int>(r.status);
  }
  EXPECT_TRUE(r.path.empty());
}

std::uint64_t trials() {
  if (const char* t = std::getenv("ROPE_PROPERTY_TRIALS")) {
    const long n = std::strtol(t, nullptr, 10);
    if (n > 0) return static_cast<std::uint64_t>(n);
  }
  return 48;
}

TEST(PlannerProperty, EveryPlannerCertifiesOrFailsAsDocumentedOnDrawnWorlds) {
  const std::vector<PlannerCase> planners = plannerCases();
  SplitMix64 rng(20240601);
  std::uint64_t exact = 0;
  std::uint64_t runs = 0;
  std::array<std::uint64_t, 5> by_status{};  // indexed by PlannerStatus
  const std::uint64_t n = trials();
  for (std::uint64_t trial = 0; trial < n; ++trial) {
    World w = [&] {
      switch (trial % 4) {
        case 0:
          return boxesAndWalls(rng);
        case 1:
          return cavern(rng);
        case 2:
          return narrowShaft(rng);
        default:
          return ballField(rng);
      }
    }();
    const Endpoints e = drawEndpoints(w, rng);
    const double delta = logUniform(rng, kMinDelta_m, kMaxDelta_m);
    const std::uint64_t seed = rng.next();
    for (const PlannerCase& pc : planners) {
      SCOPED_TRACE("trial " + std::to_string(trial) + " " + w.kind + " " + pc.name + " delta " +
                   std::to_string(delta) + " seed " + std::to_string(seed));
      const auto termination = TerminationCondition::afterIterations(pc.anytime ? 400 : 5000) ||
                               TerminationCondition::afterSeconds(0.03);
      PlanResult r;
      try {
        std::unique_ptr<Planner> planner = pc.make(delta, seed);
        r = planner->solve(*w.checker, e.start, e.goal, termination);
      } catch (const std::exception& ex) {
        ADD_FAILURE() << "threw: " << ex.what();
        continue;
      }
      ++runs;
      expectCertifiedOrDocumented(*w.checker, e.start, e.goal, r);
      if (r.status == PlannerStatus::kExact) ++exact;
      ++by_status[static_cast<std::size_t>(r.status)];
    }
  }
  std::printf("%llu runs:", static_cast<unsigned long long>(runs));
  for (std::size_t k = 0; k < by_status.size(); ++k) {
    std::printf(" %s %llu", toString(static_cast<PlannerStatus>(k)),
                static_cast<unsigned long long>(by_status[k]));
  }
  std::printf("\n");
  // The draws are not all failures: most runs find a path.
  EXPECT_GT(exact, runs / 3) << exact << " of " << runs;
}

// The drawn deltas at the ends of the accepted range, where the search makes a node every
// 0.1 mm or one branch across the whole world, in the open cavern around the straight rope.
TEST(PlannerProperty, TheEndsOfTheDeltaRangeInTheCaveShaft) {
  const std::vector<PlannerCase> planners = plannerCases();
  const test::Scene s = test::caveShaft();
  for (const double delta : {kMinDelta_m, 0.5, 0.52, 0.55, kMaxDelta_m}) {
    for (const PlannerCase& pc : planners) {
      SCOPED_TRACE(pc.name + " delta " + std::to_string(delta));
      const auto termination = TerminationCondition::afterIterations(pc.anytime ? 400 : 5000) ||
                               TerminationCondition::afterSeconds(0.03);
      PlanResult r;
      try {
        r = pc.make(delta, 1)->solve(*s.world, s.start, s.goal, termination);
      } catch (const std::exception& ex) {
        ADD_FAILURE() << "threw: " << ex.what();
        continue;
      }
      expectCertifiedOrDocumented(*s.world, s.start, s.goal, r);
    }
  }
}

}  // namespace
}  // namespace rope::planner
