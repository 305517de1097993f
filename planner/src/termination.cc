#include "rope/planner/termination.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rope::planner {

TerminationCondition TerminationCondition::never() {
  return TerminationCondition([](std::uint64_t) { return false; });
}

TerminationCondition TerminationCondition::afterIterations(std::uint64_t max_iterations) {
  if (max_iterations == 0) {
    throw std::invalid_argument("TerminationCondition: max_iterations: must be positive (got 0)");
  }
  return TerminationCondition([max_iterations](std::uint64_t i) { return i >= max_iterations; });
}

TerminationCondition TerminationCondition::afterSeconds(double seconds) {
  if (!std::isfinite(seconds) || seconds <= 0.0) {
    throw std::invalid_argument("TerminationCondition: seconds: must be positive and finite (got " +
                                std::to_string(seconds) + ")");
  }
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(seconds));
  return TerminationCondition(
      [deadline](std::uint64_t) { return std::chrono::steady_clock::now() >= deadline; });
}

TerminationCondition operator||(TerminationCondition a, TerminationCondition b) {
  return TerminationCondition(
      [a = std::move(a.fn_), b = std::move(b.fn_)](std::uint64_t i) { return a(i) || b(i); });
}

TerminationCondition operator&&(TerminationCondition a, TerminationCondition b) {
  return TerminationCondition(
      [a = std::move(a.fn_), b = std::move(b.fn_)](std::uint64_t i) { return a(i) && b(i); });
}

}  // namespace rope::planner
