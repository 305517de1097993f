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
  using Clock = std::chrono::steady_clock;
  const auto now = Clock::now();
  // The room left on the clock's integer tick count, in seconds; a limit at or beyond it (less a
  // margin for the double's rounding) saturates instead of overflowing the conversion.
  const double room_s = std::chrono::duration<double>(Clock::time_point::max() - now).count() * 0.5;
  if (!(seconds < room_s)) {
    return TerminationCondition([](std::uint64_t) { return false; });
  }
  const auto deadline =
      now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  return TerminationCondition([deadline](std::uint64_t) { return Clock::now() >= deadline; });
}

TerminationCondition TerminationCondition::fromFunction(std::function<bool(std::uint64_t)> fn) {
  if (!fn) throw std::invalid_argument("TerminationCondition: fn: empty function");
  return TerminationCondition(std::move(fn));
}

TerminationCondition operator||(TerminationCondition a, TerminationCondition b) {
  return TerminationCondition(
      [a = std::move(a.fn_), b = std::move(b.fn_)](std::uint64_t i) { return a(i) || b(i); });
}

TerminationCondition operator&&(TerminationCondition a, TerminationCondition b) {
  return TerminationCondition(
      [a = std::move(a.fn_), b = std::move(b.fn_)](std::uint64_t i) { return a(i) && b(i); });
}

TerminationPoll::TerminationPoll(const TerminationCondition& condition,
                                 const std::uint64_t* iterations, std::uint32_t stride)
    : condition_(condition),
      iterations_(iterations),
      stride_(stride == 0 ? 1 : stride),
      since_(stride_ - 1) {}  // the first unit evaluates

bool TerminationPoll::stopNow() {
  since_ = 0;
  if (!fired_) fired_ = condition_.shouldStop(iterations_ != nullptr ? *iterations_ : 0);
  return fired_;
}

}  // namespace rope::planner
