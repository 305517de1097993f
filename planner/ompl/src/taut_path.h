#pragma once
// The taut step and the escape test of RRTRope (internal to rope::planner_ompl).
//
// pullTaut moves the corners of a rope-shortened path (its ends and the states where it turns)
// to shorten their legs, and splices the changed legs back in with intermediate states every
// delta; every new leg passes checkMotion, whole or piece by piece, so the path passes
// PathGeometric::check() whenever the input did, and it never grows.
//
// - On a plain 3-D RealVectorStateSpace it is the planner library's taut step
//   (ShortenOptions::taut_corners, taut_only) on the space seen as a CollisionChecker
//   (space_checker.h): each corner moves along the pull of its legs, along each leg and, when the
//   validity checker reports a clearance, in the tangent plane of the nearest obstacle and along
//   its edge, keeping more than `clearance`; legs that graze an obstacle get a corner there.
// - On any other space, with OMPL's abstractions only (isValid, checkMotion, the space's
//   distance and interpolate): each corner moves towards two points of the chord between its
//   neighbours (its middle, and the point that splits it as the legs do) and along each of its
//   legs, the largest valid step of each line found by bisection, the shortest result kept; a
//   corner whose neighbours see each other goes. Rounds repeat while one gains more than
//   `convergence_ratio` of the length; a corner is tried again only once it or a neighbour has
//   changed.
//
// The termination condition is polled before every motion check; when it fires the input path
// is kept.

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>

#include <cstdint>

namespace rope::geometric::detail {

struct TautOptions {
  double delta = 0.0;      // spacing of intermediate states on new legs, > 0
  double min_gain = 0.0;   // R^3: corners bending less go in the library's first round, >= 0
  double clearance = 0.0;  // R^3 with a clearance only: corners keep more than this, > 0
  double convergence_ratio = 1e-4;
  std::uint32_t max_rounds = 200;
  int halvings = 4;  // bisection steps of each line
};

struct TautStats {
  std::uint64_t motion_checks = 0;
  bool library = false;     // the planner library's taut step ran (plain R^3)
  bool terminated = false;  // the termination condition fired
};

// Pulls `path` taut (see file comment); true when it changed (and is shorter).
// @pre path.check(); the path's SpaceInformation is set up.
bool pullTaut(ompl::geometric::PathGeometric& path,
              const ompl::base::PlannerTerminationCondition& ptc, const TautOptions& options,
              TautStats& stats);

// The planner library's escape test (escape_gate.h, escapeCanPay: whether the path wraps an
// obstacle whose far side is near enough for another corridor to be shorter; point lookups) on
// `path`. @pre isPlainR3(*path.getSpaceInformation()) (space_checker.h).
[[nodiscard]] bool escapeCanPay(const ompl::geometric::PathGeometric& path,
                                const ompl::base::PlannerTerminationCondition& ptc);

}  // namespace rope::geometric::detail
