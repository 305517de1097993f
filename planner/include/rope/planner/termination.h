#pragma once
/// @file
/// When a planner must stop: wall-clock and iteration limits, composable with || and &&, in the
/// manner of OMPL's PlannerTerminationCondition, and the poll through which a planner's inner
/// loops (branch checks, node insertion, shortening, certification) honour them. Tests use
/// iteration limits or conditions over counted checks (fromFunction), never wall-clock asserts.

#include <chrono>
#include <cstdint>
#include <functional>

namespace rope::planner {

/// A copyable predicate over the planner's iteration count. Wall-clock limits start counting
/// when the condition is constructed.
///
/// Every planner of this library evaluates it once per search iteration and, through a
/// TerminationPoll, inside every loop that can run long: the per-delta branch checks and node
/// insertion, the k-d tree's indexing of new nodes, every phase of a shortening and the final
/// certification. Outside the search, the iteration count passed is the search's (so an
/// afterIterations condition bounds the search, and a wall-clock one everything).
class TerminationCondition {
 public:
  /// Never stops by itself (combine it with something that does).
  static TerminationCondition never();
  /// Stops once `max_iterations` iterations have run. @throws std::invalid_argument if 0.
  static TerminationCondition afterIterations(std::uint64_t max_iterations);
  /// Stops once `seconds` of wall-clock time have passed since this call. A limit beyond what
  /// the steady clock can represent (about 292 years from its epoch) saturates to "never".
  /// @throws std::invalid_argument if not finite or not positive.
  static TerminationCondition afterSeconds(double seconds);
  /// Stops when `fn(iterations)` returns true. `fn` must be monotone (once true, true for every
  /// later call) and cheap: it is polled from inner loops. For tests, e.g. a condition over the
  /// number of collision checks a counting checker has seen.
  /// @throws std::invalid_argument if fn is empty.
  static TerminationCondition fromFunction(std::function<bool(std::uint64_t)> fn);

  /// True when the planner, having run `iterations` iterations, must stop.
  [[nodiscard]] bool shouldStop(std::uint64_t iterations) const { return fn_(iterations); }

  /// Stops when either stops.
  friend TerminationCondition operator||(TerminationCondition a, TerminationCondition b);
  /// Stops when both stop.
  friend TerminationCondition operator&&(TerminationCondition a, TerminationCondition b);

 private:
  explicit TerminationCondition(std::function<bool(std::uint64_t)> fn) : fn_(std::move(fn)) {}
  std::function<bool(std::uint64_t)> fn_;
};

/// A TerminationCondition polled from a planner's inner loops: each call of stop() counts one
/// unit of work (a point or segment check, a clearance step, a node insertion, a shortcut
/// candidate) and evaluates the condition at the first unit and then every `stride` units.
/// Once the condition has fired the poll stays fired, so every enclosing loop unwinds. The
/// latency is bounded by `stride` units of work, whatever the condition. Not thread-safe.
class TerminationPoll {
 public:
  /// @param iterations the caller's iteration counter, read at each evaluation (nullptr: 0).
  /// @param stride units of work between two evaluations, >= 1 (0 is taken as 1).
  explicit TerminationPoll(const TerminationCondition& condition,
                           const std::uint64_t* iterations = nullptr, std::uint32_t stride = 64);

  /// Counts one unit of work; true when the planner must stop.
  [[nodiscard]] bool stop() {
    if (fired_) return true;
    if (++since_ < stride_) return false;
    return stopNow();
  }
  /// Evaluates the condition now (whatever the stride); true when the planner must stop.
  [[nodiscard]] bool stopNow();
  /// Whether the condition has fired.
  [[nodiscard]] bool fired() const { return fired_; }

 private:
  const TerminationCondition& condition_;
  const std::uint64_t* iterations_;
  std::uint32_t stride_;
  std::uint32_t since_;
  bool fired_ = false;
};

}  // namespace rope::planner
