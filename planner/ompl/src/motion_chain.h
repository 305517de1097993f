#pragma once
// Motion checks for RRTRope and ropeShortcutPath (internal to rope::planner_ompl): single
// motions, and chains of pieces every delta on a motion, each piece certified as
// PathGeometric::check() will check it.
//
// When the SpaceInformation's motion validator is OMPL's own DiscreteMotionValidator (the
// default), its checks are reproduced here state for state: checkMotion(s1, s2) of that class
// checks s2 and the states interpolate(s1, s2, j / n), j = 1 .. n - 1, with
// n = validSegmentCount(s1, s2), through the SpaceInformation's isValid, so the same states give
// the same answer, without its per-call allocations (a std::queue and a state). A chain of P
// pieces is then checked as the union of its pieces' states in one coarse-to-fine order over the
// whole motion (the inner nodes first, then the pieces' states level by level): a blocked chain
// is rejected about as fast as the whole motion would be, and a valid one is certified piece by
// piece with each state checked once. With any other motion
// validator (continuous collision checking, a user's class), the SpaceInformation's checkMotion
// is called: a chain is first checked whole, then piece by piece.

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>

#include <cstdint>
#include <utility>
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

// Not copyable (owns scratch states); not thread-safe (one per planner or simplifier call).
class MotionChecker {
 public:
  explicit MotionChecker(const ompl::base::SpaceInformation& si);
  ~MotionChecker();
  MotionChecker(const MotionChecker&) = delete;
  MotionChecker& operator=(const MotionChecker&) = delete;

  // True when OMPL's DiscreteMotionValidator is reproduced (see file comment).
  [[nodiscard]] bool reproducesValidator() const { return exact_; }

  // The answer of si.checkMotion(a, b) (a is assumed valid, as OMPL does).
  [[nodiscard]] bool checkMotion(const ompl::base::State* a, const ompl::base::State* b);

  // The answer of si.checkMotion(a, b, last_valid): on false, last_valid.second is the fraction
  // of the motion known valid and last_valid.first (when not null) that state.
  [[nodiscard]] bool checkMotion(const ompl::base::State* a, const ompl::base::State* b,
                                 std::pair<ompl::base::State*, double>& last_valid);

  // Checks the motion from -> to cut into `pieces` equal pieces (the nodes are the space's
  // interpolate at k / pieces, as innerStates makes them): kValid when every piece passes
  // checkMotion on its own. `from` and `to` must be valid (states of a valid path): they are
  // not checked again. `ptc` is polled before the check and every 64 states (32 pieces
  // with another validator): kStopped when it fired. `motion_checks` counts the motions checked
  // (the chain once, plus its pieces with another validator).
  [[nodiscard]] ChainCheck checkChain(const ompl::base::State* from, const ompl::base::State* to,
                                      std::size_t pieces,
                                      const ompl::base::PlannerTerminationCondition& ptc,
                                      std::uint64_t& motion_checks);

  // After checkChain returned kValid: its pieces - 1 inner nodes, in order, newly owned by the
  // caller (the same states as innerStates would make).
  [[nodiscard]] std::vector<ompl::base::State*> takeInner();

 private:
  // Node k of the last chain (0: from, pieces: to), interpolated when first needed.
  [[nodiscard]] const ompl::base::State* node(std::size_t k);
  ChainCheck checkChainExact(const ompl::base::PlannerTerminationCondition& ptc);
  ChainCheck checkChainPieces(const ompl::base::PlannerTerminationCondition& ptc,
                              std::uint64_t& motion_checks);

  const ompl::base::SpaceInformation& si_;
  const ompl::base::StateSpace& space_;
  bool exact_ = false;
  ompl::base::State* test_;                  // scratch state of the checks
  std::vector<ompl::base::State*> pool_;     // inner nodes of the last chain (owned, reused)
  const ompl::base::State* from_ = nullptr;  // ends of the last chain
  const ompl::base::State* to_ = nullptr;
  std::size_t pieces_ = 0;
  std::vector<unsigned char> node_ready_;  // per node of the last chain: interpolated
  std::vector<std::size_t> counts_;        // per piece: validSegmentCount
  struct PieceRange {
    std::size_t piece;
    std::size_t lo;
    std::size_t hi;
  };
  std::vector<PieceRange> level_;  // the pieces' bisection, one level at a time
  std::vector<PieceRange> next_;
  std::vector<std::pair<std::size_t, std::size_t>> ranges_;  // bisection work list
};

// Frees states allocated from `si` and clears the vector.
void freeStates(const ompl::base::SpaceInformation& si, std::vector<ompl::base::State*>& states);

}  // namespace rope::geometric::detail
