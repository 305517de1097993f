#pragma once
// Chains of states every delta on a motion, and their validity piece by piece (internal to
// rope::planner_ompl: shared by RRTRope and ropeShortcutPath).

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>

#include <cstdint>
#include <vector>

namespace rope::geometric::detail {

enum class ChainCheck { kValid, kInvalid, kStopped };

// Number of pieces of at most `delta` on a motion of length `length` (>= 1).
[[nodiscard]] std::size_t pieceCount(double length, double delta);

// The states strictly between `from` and `to` that cut the motion into `pieces` equal pieces
// (the space's interpolate), newly allocated; the caller owns them.
[[nodiscard]] std::vector<ompl::base::State*> innerStates(const ompl::base::SpaceInformation& si,
                                                          const ompl::base::State* from,
                                                          const ompl::base::State* to,
                                                          std::size_t pieces);

// Checks a motion cut into `pieces` equal pieces (the space's interpolate): first the whole
// motion with checkMotion (a blocked motion is usually rejected after a few states), then every
// piece on its own, middle piece first (then the middles of the halves, ...); the piece
// endpoints are interpolated into two scratch states, so nothing is allocated per call.
// `reversed` checks in the direction to -> from (then `to` must be valid already; otherwise
// `from` must). `ptc` is polled before the whole check and every 16 pieces: kStopped when it
// fired. `motion_checks` counts
// checkMotion calls. Not copyable (owns its scratch states).
class ChainChecker {
 public:
  explicit ChainChecker(const ompl::base::SpaceInformation& si);
  ~ChainChecker();
  ChainChecker(const ChainChecker&) = delete;
  ChainChecker& operator=(const ChainChecker&) = delete;

  [[nodiscard]] ChainCheck check(const ompl::base::State* from, const ompl::base::State* to,
                                 std::size_t pieces, bool reversed,
                                 const ompl::base::PlannerTerminationCondition& ptc,
                                 std::uint64_t& motion_checks);

 private:
  const ompl::base::SpaceInformation& si_;
  ompl::base::State* a_;
  ompl::base::State* b_;
  std::vector<std::pair<std::size_t, std::size_t>> ranges_;
};

// Frees states allocated from `si` and clears the vector.
void freeStates(const ompl::base::SpaceInformation& si, std::vector<ompl::base::State*>& states);

}  // namespace rope::geometric::detail
