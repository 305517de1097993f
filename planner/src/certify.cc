#include "rope/planner/certify.h"

#include <algorithm>
#include <cmath>

namespace rope::planner {
namespace {

// The walk of certifySegmentByClearance; `poll` may be null.
Certification walk(const CollisionChecker& checker, const Vec3& a, const Vec3& b,
                   TerminationPoll* poll, double min_clearance_m, std::size_t max_steps) {
  if (!a.allFinite() || !b.allFinite()) return Certification::kBlocked;
  const Vec3 d = b - a;
  const double length = d.norm();
  // Each clearance is asked only as far as the rest of the walk (clearanceAtLeast_m): a bound
  // above that ends the walk as the exact clearance would, and below it the two are equal, so
  // the walk is the one clearance_m would make.
  const double c0 = checker.clearanceAtLeast_m(a, length);
  if (std::isnan(c0)) return Certification::kUnavailable;
  // Walk from a: the ball of radius c around the current point is free, so [t - c, t + c] is.
  double t = 0.0;
  double c = c0;
  for (std::size_t step = 0; step < max_steps; ++step) {
    if (!(c > min_clearance_m)) return Certification::kBlocked;
    if (poll != nullptr && poll->stop()) return Certification::kBlocked;
    t += c;
    if (t >= length) {
      // The last ball covers b; b itself still must be free.
      return checker.clearanceAtLeast_m(b, min_clearance_m) > min_clearance_m
                 ? Certification::kFree
                 : Certification::kBlocked;
    }
    c = checker.clearanceAtLeast_m(a + d * (t / length), length - t);
  }
  return Certification::kBlocked;
}

// A walk from either end is a proof; failing both, the two halves are tried (to depth 3), since
// a walk that lands where a loose bound is zero proves nothing about its neighbourhood.
bool walkEitherWay(const CollisionChecker& checker, const Vec3& a, const Vec3& b, int depth,
                   TerminationPoll* poll) {
  if (walk(checker, a, b, poll, 1e-6, 1'000'000) == Certification::kFree ||
      walk(checker, b, a, poll, 1e-6, 1'000'000) == Certification::kFree) {
    return true;
  }
  if (depth == 0 || (poll != nullptr && poll->fired())) return false;
  const Vec3 m = 0.5 * (a + b);
  return checker.isFree(m) && walkEitherWay(checker, a, m, depth - 1, poll) &&
         walkEitherWay(checker, m, b, depth - 1, poll);
}

bool certified(const CollisionChecker& checker, bool has_clearance, const Vec3& a, const Vec3& b,
               TerminationPoll* poll) {
  if (poll != nullptr && poll->stop()) return false;
  return has_clearance ? walkEitherWay(checker, a, b, 3, poll) : checker.isSegmentFree(a, b);
}

// Every segment before waypoint `*from` (0 when null) is taken as certified: a run that the
// poll stopped sets it to where it stopped (the segments before it are certified), so that a
// later run resumes there.
bool repair(const CollisionChecker& checker, std::vector<Vec3>& path, TerminationPoll* poll,
            std::size_t* from = nullptr) {
  if (path.empty()) return false;
  const bool has_clearance = !std::isnan(checker.clearance_m(path.front()));
  if (!checker.isFree(path.front()) || !checker.isFree(path.back())) return false;
  const auto ok = [&](std::size_t i, std::size_t j) {
    return certified(checker, has_clearance, path[i], path[j], poll);
  };
  const auto erase = [&](std::size_t i, std::size_t n) {
    path.erase(path.begin() + static_cast<long>(i), path.begin() + static_cast<long>(i + n));
  };
  std::size_t k = from != nullptr ? *from : 0;
  const auto stopped = [&] {
    if (poll == nullptr || !poll->fired()) return false;
    if (from != nullptr) *from = k;
    return true;
  };
  while (k + 1 < path.size()) {
    if (ok(k, k + 1)) {
      ++k;
      continue;
    }
    if (stopped()) return false;
    // Drop up to four waypoints around the failing piece when the merged segment certifies
    // (the triangle inequality: the path only gets shorter); the smallest repair first.
    bool repaired = false;
    for (std::size_t span = 2; span <= 5 && !repaired; ++span) {
      for (std::size_t lo = k + 1 >= span ? k + 1 - span : 0; lo <= k && !repaired; ++lo) {
        const std::size_t hi = lo + span;
        if (hi >= path.size() || hi < k + 1) continue;
        if (ok(lo, hi)) {
          erase(lo + 1, span - 1);
          k = lo;
          repaired = true;
        }
        if (stopped()) return false;
      }
    }
    if (!repaired) return false;
  }
  return !stopped();
}

}  // namespace

Certification certifySegmentByClearance(const CollisionChecker& checker, const Vec3& a,
                                        const Vec3& b, double min_clearance_m,
                                        std::size_t max_steps) {
  return walk(checker, a, b, nullptr, min_clearance_m, max_steps);
}

Certification certifySegmentByClearance(const CollisionChecker& checker, const Vec3& a,
                                        const Vec3& b, TerminationPoll& poll,
                                        double min_clearance_m, std::size_t max_steps) {
  return walk(checker, a, b, &poll, min_clearance_m, max_steps);
}

FoundPathCertification certifyFoundPath(const CollisionChecker& checker, std::vector<Vec3>& path,
                                        TerminationPoll& poll, std::uint32_t* grace_units) {
  if (grace_units != nullptr) *grace_units = 0;
  std::size_t from = 0;
  if (repair(checker, path, &poll, &from)) return FoundPathCertification::kCertified;
  if (!poll.fired()) return FoundPathCertification::kFailed;
  // The grace: a poll of its own, evaluated at every unit, that fires after kCertifyGraceUnits.
  // It resumes at the segment where the first run stopped: the segments before it are
  // certified, and a repair only dropped waypoints whose merged segment certified.
  std::uint32_t used = 0;
  const TerminationCondition grace = TerminationCondition::fromFunction(
      [&used](std::uint64_t) { return ++used > kCertifyGraceUnits; });
  TerminationPoll grace_poll(grace, nullptr, 1);
  const bool certified = repair(checker, path, &grace_poll, &from);
  if (grace_units != nullptr) *grace_units = std::min(used, kCertifyGraceUnits);
  if (certified) return FoundPathCertification::kCertifiedAfterStop;
  return grace_poll.fired() ? FoundPathCertification::kStopped : FoundPathCertification::kFailed;
}

long firstUncertifiedSegment(const CollisionChecker& checker, const std::vector<Vec3>& path) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (!checker.isFree(path[i])) return i == 0 ? 0 : static_cast<long>(i - 1);
  }
  const bool has_clearance = !path.empty() && !std::isnan(checker.clearance_m(path.front()));
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const bool ok = certified(checker, has_clearance, path[i], path[i + 1], nullptr);
    if (!ok) return static_cast<long>(i);
  }
  return -1;
}

bool certifyPathRepairing(const CollisionChecker& checker, std::vector<Vec3>& path) {
  return repair(checker, path, nullptr);
}

bool certifyPathRepairing(const CollisionChecker& checker, std::vector<Vec3>& path,
                          TerminationPoll& poll) {
  return repair(checker, path, &poll);
}

}  // namespace rope::planner
