#pragma once
// The conformance suite of the narrow collision-checker interface (rope/planner/collision_checker.h):
// properties every CollisionChecker must have, whatever it adapts, checked on seeded random
// points and segments with the checker's own answers only.
//
// A point counts as certified free when the checker says so: isFree(p), or clearance_m(p) > 0
// (a positive lower bound on the distance to blocked space). A conservative checker may call
// free space blocked; it may never call blocked space free. The properties:
//   1. bounds() is valid();
//   2. points outside bounds() are not free, and no segment with an end outside is free;
//   3. every point of a segment that isSegmentFree accepts is certified free (dense samples,
//      ends included): the interface asks for exact or conservative segment checks, not a
//      sampling at a resolution;
//   4. (for checkers whose clearance is exact, such as the analytic worlds and the mesh) every
//      point within clearance_m(p) of p is free by isFree;
//   5. answers from two threads at once are the answers of one thread;
//   6. nothing within blockedRadius_m(p) of p is free, nor any segment through it;
//   7. blockedBall(p) is such a ball, and holds p's own when that is not empty;
//   8. checkSegment answers as isSegmentFree, and a refusal it locates is a blocked point of
//      the segment.
// Each property is a function returning a Verdict (ok, and the first counter-example), so that
// a test can also show that the suite rejects a broken checker. Instantiate the suite with
// INSTANTIATE_TEST_SUITE_P(Name, CheckerConformance, ::testing::Values(CheckerCase{...}, ...)).

#include "rope/planner/collision_checker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace rope::planner::test {

struct ConformanceOptions {
  std::size_t points = 2000;     ///< random points (properties 2 and 4)
  std::size_t segments = 1500;   ///< random segments (property 3), half long, half short
  double sample_step_m = 0.01;   ///< spacing of the samples along a free segment
  double short_segment_m = 1.0;  ///< longest of the short segments
  bool exact_clearance = false;  ///< property 4 applies
  bool blocked_radius = false;   ///< the checker gives blocked radii: property 6 must find some
  std::uint32_t seed = 1;        ///< test-local engine
};

struct Verdict {
  bool ok = true;
  std::string failure;    ///< the first counter-example
  std::size_t cases = 0;  ///< how many cases were exercised (e.g. free segments)
};

namespace conformance {

inline std::string str(const Vec3& p) {
  std::ostringstream s;
  s.precision(9);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

inline bool certifiedFree(const CollisionChecker& c, const Vec3& p) {
  if (c.isFree(p)) return true;
  const double clearance = c.clearance_m(p);
  return std::isfinite(clearance) && clearance > 0.0;
}

// Three draws z, y, x in statements of their own (a constructor's argument order is
// unspecified): every compiler draws the same points.
template <class Draw>
Vec3 drawZyx(Draw&& draw) {
  const double z = draw();
  const double y = draw();
  return {draw(), y, z};
}

inline Vec3 uniformIn(std::mt19937& rng, const Vec3& lo, const Vec3& hi) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return lo + drawZyx([&] { return u(rng); }).cwiseProduct(hi - lo);
}

inline Vec3 unitVector(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const auto draw = [&] { return n(rng); };
  Vec3 v = drawZyx(draw);
  while (v.norm() < 1e-9) v = drawZyx(draw);
  return v.normalized();
}

// Random segments inside the bounds: long ones between uniform points, short ones from a uniform
// point in a random direction.
inline std::vector<std::pair<Vec3, Vec3>> segments(const CollisionChecker& c,
                                                   const ConformanceOptions& o) {
  std::mt19937 rng(o.seed);
  const Bounds b = c.bounds();
  std::uniform_real_distribution<double> len(0.0, o.short_segment_m);
  std::vector<std::pair<Vec3, Vec3>> out;
  for (std::size_t k = 0; k < o.segments; ++k) {
    const Vec3 a = uniformIn(rng, b.min_m, b.max_m);
    Vec3 e = k % 2 == 0 ? uniformIn(rng, b.min_m, b.max_m) : Vec3(a + len(rng) * unitVector(rng));
    e = e.cwiseMax(b.min_m).cwiseMin(b.max_m);
    out.emplace_back(a, e);
  }
  return out;
}

// Four random points of the ball (centre, radius) and a random short segment through each: ""
// when none of them is free, else what was free.
inline std::string freeInBall(const CollisionChecker& c, const ConformanceOptions& o,
                              std::mt19937& rng, const Vec3& centre, double radius) {
  const Bounds b = c.bounds();
  for (int j = 0; j < 4; ++j) {
    const double r = std::uniform_real_distribution<double>(0.0, 0.999)(rng) * radius;
    const Vec3 q = centre + r * unitVector(rng);
    const Vec3 u = unitVector(rng);
    const double half = std::uniform_real_distribution<double>(0.0, o.short_segment_m)(rng);
    const Vec3 from = q - half * u, to = q + half * u;
    const bool segment = b.contains(from) && b.contains(to) && c.isSegmentFree(from, to);
    if (c.isFree(q) || segment) {
      return str(q) + " at " + std::to_string(r) + " m is free" +
             (segment ? " on the free segment " + str(from) + " - " + str(to) : std::string());
    }
  }
  return {};
}

}  // namespace conformance

/// Property 1.
inline Verdict boundsAreValid(const CollisionChecker& c) {
  Verdict v;
  v.cases = 1;
  const Bounds b = c.bounds();
  if (!b.valid()) {
    v.ok = false;
    v.failure = "bounds " + conformance::str(b.min_m) + " .. " + conformance::str(b.max_m) +
                " are not valid";
  }
  return v;
}

/// Property 2.
inline Verdict outsideIsBlocked(const CollisionChecker& c, const ConformanceOptions& o) {
  std::mt19937 rng(o.seed + 1);
  const Bounds b = c.bounds();
  const Vec3 size = b.size_m();
  Verdict v;
  for (std::size_t k = 0; k < o.points; ++k) {
    // A point beyond one face (up to half the size out), anywhere across the others.
    Vec3 p = conformance::uniformIn(rng, b.min_m, b.max_m);
    const auto axis = static_cast<int>(k % 3);
    const double out = std::uniform_real_distribution<double>(1e-6, 0.5)(rng) * size[axis];
    p[axis] = (k / 3) % 2 == 0 ? b.min_m[axis] - out : b.max_m[axis] + out;
    const Vec3 inside = conformance::uniformIn(rng, b.min_m, b.max_m);
    ++v.cases;
    if (c.isFree(p)) {
      v.ok = false;
      v.failure = "isFree" + conformance::str(p) + " outside the bounds";
      return v;
    }
    if (c.isSegmentFree(inside, p) || c.isSegmentFree(p, inside)) {
      v.ok = false;
      v.failure = "isSegmentFree" + conformance::str(inside) + conformance::str(p) +
                  " with an end outside the bounds";
      return v;
    }
  }
  return v;
}

/// Property 3. v.cases counts the free segments (the suite asks for some).
inline Verdict freeSegmentsAreFreeEverywhere(const CollisionChecker& c,
                                             const ConformanceOptions& o) {
  Verdict v;
  for (const auto& [a, e] : conformance::segments(c, o)) {
    if (!c.isSegmentFree(a, e)) continue;
    ++v.cases;
    const double length = (e - a).norm();
    const auto n = static_cast<std::size_t>(std::ceil(length / o.sample_step_m));
    for (std::size_t k = 0; k <= n; ++k) {
      const double t = n == 0 ? 0.0 : static_cast<double>(k) / static_cast<double>(n);
      const Vec3 p = a + t * (e - a);
      if (!conformance::certifiedFree(c, p)) {
        v.ok = false;
        v.failure = "isSegmentFree" + conformance::str(a) + conformance::str(e) +
                    " is true, but the point at t = " + std::to_string(t) + ", " +
                    conformance::str(p) + ", is not free";
        return v;
      }
    }
  }
  return v;
}

/// Property 4. v.cases counts the points with a positive clearance.
inline Verdict clearanceBallsAreFree(const CollisionChecker& c, const ConformanceOptions& o) {
  std::mt19937 rng(o.seed + 2);
  const Bounds b = c.bounds();
  Verdict v;
  for (std::size_t k = 0; k < o.points; ++k) {
    const Vec3 p = conformance::uniformIn(rng, b.min_m, b.max_m);
    const double clearance = c.clearance_m(p);
    if (!std::isfinite(clearance) || clearance <= 0.0) continue;
    ++v.cases;
    for (int j = 0; j < 4; ++j) {
      const double r = std::uniform_real_distribution<double>(0.0, 0.999)(rng) * clearance;
      const Vec3 q = p + r * conformance::unitVector(rng);
      // isFree alone: the clearance under test must not vouch for itself.
      if (!c.isFree(q)) {
        v.ok = false;
        v.failure = "clearance_m" + conformance::str(p) + " = " + std::to_string(clearance) +
                    ", but " + conformance::str(q) + " at " + std::to_string(r) + " m is not free";
        return v;
      }
    }
  }
  return v;
}

/// Property 5.
inline Verdict answersAreThreadSafe(const CollisionChecker& c, const ConformanceOptions& o) {
  const auto segs = conformance::segments(c, o);
  auto answer = [&](std::vector<int>& out) {
    out.clear();
    for (const auto& [a, e] : segs) {
      out.push_back((c.isFree(a) ? 1 : 0) + (c.isSegmentFree(a, e) ? 2 : 0));
    }
  };
  std::vector<int> alone;
  answer(alone);
  std::vector<int> first;
  std::vector<int> second;
  std::thread t1([&] { answer(first); });
  std::thread t2([&] { answer(second); });
  t1.join();
  t2.join();
  Verdict v;
  v.cases = segs.size();
  for (std::size_t k = 0; k < segs.size(); ++k) {
    if (first[k] != alone[k] || second[k] != alone[k]) {
      v.ok = false;
      v.failure = "segment " + std::to_string(k) + " answered differently from two threads";
      return v;
    }
  }
  return v;
}

/// Property 6: within blockedRadius_m(p) of p nothing is free, and no segment through such a
/// point is free. v.cases counts the points with a positive radius.
inline Verdict blockedBallsAreBlocked(const CollisionChecker& c, const ConformanceOptions& o) {
  std::mt19937 rng(o.seed + 4);
  const Bounds b = c.bounds();
  Verdict v;
  for (std::size_t k = 0; k < o.points; ++k) {
    const Vec3 p = conformance::uniformIn(rng, b.min_m, b.max_m);
    const double radius = c.blockedRadius_m(p);
    if (!(radius > 0.0)) continue;
    ++v.cases;
    const std::string free = conformance::freeInBall(c, o, rng, p, radius);
    if (!free.empty()) {
      v.ok = false;
      v.failure = "blockedRadius_m" + conformance::str(p) + " = " + std::to_string(radius) +
                  ", but " + free;
      return v;
    }
  }
  return v;
}

/// Property 7: blockedBall(p) is a ball of blocked space (as property 6) that holds p's own
/// ball when that has a positive radius. v.cases counts the balls with a positive radius.
inline Verdict blockedBallsHoldTheirPoint(const CollisionChecker& c, const ConformanceOptions& o) {
  std::mt19937 rng(o.seed + 5);
  const Bounds b = c.bounds();
  Verdict v;
  for (std::size_t k = 0; k < o.points; ++k) {
    const Vec3 p = conformance::uniformIn(rng, b.min_m, b.max_m);
    const CollisionChecker::BlockedBall ball = c.blockedBall(p);
    if (!(ball.radius_m > 0.0)) continue;
    ++v.cases;
    const double own = c.blockedRadius_m(p);
    if (own > 0.0 && (p - ball.centre).norm() + own > ball.radius_m * (1.0 + 1e-9) + 1e-12) {
      v.ok = false;
      v.failure = "blockedBall" + conformance::str(p) + " = " + conformance::str(ball.centre) +
                  ", " + std::to_string(ball.radius_m) + " does not hold the point's own ball (" +
                  std::to_string(own) + ")";
      return v;
    }
    const std::string free = conformance::freeInBall(c, o, rng, ball.centre, ball.radius_m);
    if (!free.empty()) {
      v.ok = false;
      v.failure = "blockedBall" + conformance::str(p) + " = " + conformance::str(ball.centre) +
                  ", " + std::to_string(ball.radius_m) + ", but " + free;
      return v;
    }
  }
  return v;
}

/// Property 8: checkSegment answers as isSegmentFree, and a refusal it locates is a point of
/// the segment that isFree refuses. v.cases counts the located refusals.
inline Verdict segmentRefusalsAreLocatedOnTheSegment(const CollisionChecker& c,
                                                     const ConformanceOptions& o) {
  Verdict v;
  for (const auto& [a, e] : conformance::segments(c, o)) {
    const CollisionChecker::SegmentVerdict s = c.checkSegment(a, e);
    if (s.free != c.isSegmentFree(a, e)) {
      v.ok = false;
      v.failure = "checkSegment" + conformance::str(a) + conformance::str(e) +
                  " disagrees with isSegmentFree";
      return v;
    }
    if (s.free || !s.located) continue;
    ++v.cases;
    const Vec3 ab = e - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((s.blocked_at - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double off = (a + t * ab - s.blocked_at).norm();
    if (off > 1e-9 * (1.0 + std::sqrt(len2)) || c.isFree(s.blocked_at)) {
      v.ok = false;
      v.failure = "checkSegment" + conformance::str(a) + conformance::str(e) + " located " +
                  conformance::str(s.blocked_at) +
                  (off > 1e-9 ? " off the segment" : ", which is free");
      return v;
    }
  }
  return v;
}

/// One instance of the suite: a name, a factory (called once per test) and the options.
struct CheckerCase {
  std::string name;
  std::function<std::shared_ptr<const CollisionChecker>()> make;
  ConformanceOptions options;
};

inline std::ostream& operator<<(std::ostream& os, const CheckerCase& c) { return os << c.name; }

class CheckerConformance : public ::testing::TestWithParam<CheckerCase> {
 protected:
  void SetUp() override { checker_ = GetParam().make(); }
  const CollisionChecker& checker() const { return *checker_; }
  const ConformanceOptions& options() const { return GetParam().options; }

 private:
  std::shared_ptr<const CollisionChecker> checker_;
};

TEST_P(CheckerConformance, BoundsAreValid) {
  const Verdict v = boundsAreValid(checker());
  EXPECT_TRUE(v.ok) << v.failure;
}

TEST_P(CheckerConformance, OutsideTheBoundsNothingIsFree) {
  const Verdict v = outsideIsBlocked(checker(), options());
  EXPECT_TRUE(v.ok) << v.failure;
}

TEST_P(CheckerConformance, EveryPointOfAFreeSegmentIsFree) {
  const Verdict v = freeSegmentsAreFreeEverywhere(checker(), options());
  EXPECT_TRUE(v.ok) << v.failure;
  EXPECT_GT(v.cases, 0U) << "no free segment was drawn: the property was not exercised";
}

TEST_P(CheckerConformance, EveryPointWithinTheClearanceIsFree) {
  if (!options().exact_clearance) GTEST_SKIP() << "clearance is a loose lower bound here";
  const Verdict v = clearanceBallsAreFree(checker(), options());
  EXPECT_TRUE(v.ok) << v.failure;
  EXPECT_GT(v.cases, 0U) << "no point with a positive clearance was drawn";
}

TEST_P(CheckerConformance, NothingWithinTheBlockedRadiusIsFree) {
  const Verdict v = blockedBallsAreBlocked(checker(), options());
  EXPECT_TRUE(v.ok) << v.failure;
  if (options().blocked_radius) {
    EXPECT_GT(v.cases, 0U) << "no point with a positive blocked radius was drawn";
  } else {
    EXPECT_EQ(v.cases, 0U) << "the checker gives blocked radii: set blocked_radius";
  }
}

TEST_P(CheckerConformance, ABlockedBallHoldsItsPointAndNothingFree) {
  const Verdict v = blockedBallsHoldTheirPoint(checker(), options());
  EXPECT_TRUE(v.ok) << v.failure;
  if (options().blocked_radius) {
    EXPECT_GT(v.cases, 0U) << "no blocked ball was drawn";
  }
}

TEST_P(CheckerConformance, ALocatedSegmentRefusalIsABlockedPointOfTheSegment) {
  const Verdict v = segmentRefusalsAreLocatedOnTheSegment(checker(), options());
  EXPECT_TRUE(v.ok) << v.failure;
  if (options().blocked_radius) {
    EXPECT_GT(v.cases, 0U) << "no refusal was located";
  }
}

TEST_P(CheckerConformance, AnswersAreTheSameFromTwoThreads) {
  const Verdict v = answersAreThreadSafe(checker(), options());
  EXPECT_TRUE(v.ok) << v.failure;
}

}  // namespace rope::planner::test
