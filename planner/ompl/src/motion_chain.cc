#include "motion_chain.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace rope::geometric::detail {

namespace ob = ompl::base;

std::size_t pieceCount(double length, double delta) {
  if (!(length > delta)) return 1;
  return static_cast<std::size_t>(std::ceil(length / delta));
}

std::vector<ob::State*> innerStates(const ob::SpaceInformation& si, const ob::State* from,
                                    const ob::State* to, std::size_t pieces) {
  std::vector<ob::State*> inner;
  inner.reserve(pieces > 0 ? pieces - 1 : 0);
  for (std::size_t k = 1; k < pieces; ++k) {
    ob::State* s = si.allocState();
    si.getStateSpace()->interpolate(from, to,
                                    static_cast<double>(k) / static_cast<double>(pieces), s);
    inner.push_back(s);
  }
  return inner;
}

ChainChecker::ChainChecker(const ob::SpaceInformation& si)
    : si_(si), a_(si.allocState()), b_(si.allocState()) {}

ChainChecker::~ChainChecker() {
  si_.freeState(a_);
  si_.freeState(b_);
}

ChainCheck ChainChecker::check(const ob::State* from, const ob::State* to, std::size_t pieces,
                               bool reversed, const ob::PlannerTerminationCondition& ptc,
                               std::uint64_t& motion_checks) {
  const ob::StateSpace& space = *si_.getStateSpace();
  auto node = [&](std::size_t k, ob::State* scratch) -> const ob::State* {
    if (k == 0) return from;
    if (k == pieces) return to;
    space.interpolate(from, to, static_cast<double>(k) / static_cast<double>(pieces), scratch);
    return scratch;
  };
  // The whole motion first: its states are checked in bisection order over its length, so a
  // blocked motion is usually rejected after a few states. A valid one is then certified piece
  // by piece (the pieces' states are not the whole's).
  if (ptc()) return ChainCheck::kStopped;
  ++motion_checks;
  if (!(reversed ? si_.checkMotion(to, from) : si_.checkMotion(from, to))) {
    return ChainCheck::kInvalid;
  }
  if (pieces < 2) return ChainCheck::kValid;
  // Piece k runs from node k to node k + 1. Bisection order over [lo, hi) ranges of pieces.
  ranges_.assign(1, {0, pieces});
  for (std::size_t r = 0; r < ranges_.size(); ++r) {
    const auto [lo, hi] = ranges_[r];
    const std::size_t mid = lo + (hi - lo) / 2;
    if (r % 16 == 15 && ptc()) return ChainCheck::kStopped;
    ++motion_checks;
    const ob::State* p = node(mid, a_);
    const ob::State* q = node(mid + 1, b_);
    if (!(reversed ? si_.checkMotion(q, p) : si_.checkMotion(p, q))) return ChainCheck::kInvalid;
    if (lo < mid) ranges_.emplace_back(lo, mid);
    if (mid + 1 < hi) ranges_.emplace_back(mid + 1, hi);
  }
  return ChainCheck::kValid;
}

void freeStates(const ob::SpaceInformation& si, std::vector<ob::State*>& states) {
  for (ob::State* s : states) si.freeState(s);
  states.clear();
}

}  // namespace rope::geometric::detail
