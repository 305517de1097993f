#pragma once
/// @file
/// Exact (conservative) certification of segments and paths, independent of how a checker
/// implements isSegmentFree.

#include "rope/planner/collision_checker.h"
#include "rope/planner/termination.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace rope::planner {

/// Outcome of a certification.
enum class [[nodiscard]] Certification{
    kFree,         ///< every point of the closed segment is proven free
    kBlocked,      ///< a point is blocked, or freedom could not be proven (clearance too small)
    kUnavailable,  ///< the checker offers no clearance (clearance_m returned NaN)
};

/// Certifies the closed segment [a, b] by stepping along it by the clearance: at a point p with
/// clearance c the ball of radius c around p is free, so the walk advances by c. Exact when
/// clearance_m is a true lower bound on the distance to blocked space; it never samples at a
/// fixed resolution, so a taut segment grazing an obstacle between samples is still caught.
/// @param min_clearance_m a point whose clearance is at or below this is treated as blocked
///        (makes the walk finite near contact; default 1 micrometre).
/// @param max_steps the walk gives up (kBlocked, conservative) after this many steps.
Certification certifySegmentByClearance(const CollisionChecker& checker, const Vec3& a,
                                        const Vec3& b, double min_clearance_m = 1e-6,
                                        std::size_t max_steps = 1'000'000);

/// The same, polling `poll` once per step of the walk: when it fires the walk stops with
/// kBlocked (conservative; the caller tells a stop from a failure by poll.fired()).
Certification certifySegmentByClearance(const CollisionChecker& checker, const Vec3& a,
                                        const Vec3& b, TerminationPoll& poll,
                                        double min_clearance_m = 1e-6,
                                        std::size_t max_steps = 1'000'000);

/// Certifies every segment of a polyline: by clearance stepping when the checker offers a
/// clearance (a walk from either end is a proof; failing both, the halves are tried, to depth 3),
/// else by its (exact or conservative) isSegmentFree. Returns the index of the first
/// segment that fails ([i, i+1]), or -1 when all are free. Every waypoint must also be free.
[[nodiscard]] long firstUncertifiedSegment(const CollisionChecker& checker,
                                           const std::vector<Vec3>& path);

/// Certifies `path` like firstUncertifiedSegment, repairing what a lower-bound clearance cannot
/// prove piecewise: a checker's clearance_m is only a lower bound and need not be continuous, so
/// a piece of a segment that was proven free as a whole may fail on its own (its end may sit
/// where the bound is loose). For a failing piece [k, k+1], the fewest waypoints around it (at
/// most four, waypoints k and k+1 among them unless they are the path's ends) are dropped such
/// that the merged segment certifies (which only shortens the path, by the triangle
/// inequality). Returns true when every segment of the (possibly thinned) path is certified.
[[nodiscard]] bool certifyPathRepairing(const CollisionChecker& checker, std::vector<Vec3>& path);

/// The same, honouring a termination condition: `poll` is polled once per check and per step
/// of every clearance walk. Returns false when it fired before every segment was certified (the
/// path is then partly repaired and must not be used as certified).
[[nodiscard]] bool certifyPathRepairing(const CollisionChecker& checker, std::vector<Vec3>& path,
                                        TerminationPoll& poll);

/// How much certification a path found before the termination condition fired may still do
/// once it has fired: units of work of certifyPathRepairing's poll (a clearance step or a check,
/// one or two checker queries each).
inline constexpr std::uint32_t kCertifyGraceUnits = 16384;

/// What certifyFoundPath did.
enum class [[nodiscard]] FoundPathCertification{
    kCertified,           ///< certified before the condition fired
    kCertifiedAfterStop,  ///< the condition fired first; certified within the grace
    kStopped,             ///< the condition fired and the grace did not suffice (no path)
    kFailed,              ///< a segment could not be certified (kUncertified)
};

/// certifyPathRepairing for a path the planner found before the condition fired (a search that
/// ended, a shortening that a deadline cut short: every piece of it was checked). When `poll`
/// fires before the certification is done, it resumes at the segment where it stopped, under a
/// budget of its own, kCertifyGraceUnits, so that a deadline during the shortening or the
/// certification does not throw away a path found in time; the overrun past the condition is
/// bounded by that budget.
/// @param grace_units when not null, set to the units the grace used (0 when none was needed).
FoundPathCertification certifyFoundPath(const CollisionChecker& checker, std::vector<Vec3>& path,
                                        TerminationPoll& poll,
                                        std::uint32_t* grace_units = nullptr);

}  // namespace rope::planner
