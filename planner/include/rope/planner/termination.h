#pragma once
/// @file
/// When a planner must stop: wall-clock and iteration limits, composable with || and &&, in the
/// manner of OMPL's PlannerTerminationCondition. Tests use iteration limits only.

#include <chrono>
#include <cstdint>
#include <functional>

namespace rope::planner {

/// A copyable predicate over the planner's iteration count. Wall-clock limits start counting
/// when the condition is constructed.
class TerminationCondition {
 public:
  /// Never stops by itself (combine it with something that does).
  static TerminationCondition never();
  /// Stops once `max_iterations` iterations have run. @throws std::invalid_argument if 0.
  static TerminationCondition afterIterations(std::uint64_t max_iterations);
  /// Stops once `seconds` of wall-clock time have passed since this call.
  /// @throws std::invalid_argument if not finite or not positive.
  static TerminationCondition afterSeconds(double seconds);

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

}  // namespace rope::planner
