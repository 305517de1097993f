#include "motion_chain.h"

#include <ompl/base/DiscreteMotionValidator.h>

#include <algorithm>
#include <cmath>
#include <typeinfo>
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
    si.getStateSpace()->interpolate(from, to, static_cast<double>(k) / static_cast<double>(pieces),
                                    s);
    inner.push_back(s);
  }
  return inner;
}

MotionChecker::MotionChecker(const ob::SpaceInformation& si)
    : si_(si), space_(*si.getStateSpace()), test_(si.allocState()) {
  const ob::MotionValidator* mv = si.getMotionValidator().get();
  // Exactly OMPL's class: a subclass may check other states.
  exact_ = mv != nullptr && typeid(*mv) == typeid(ob::DiscreteMotionValidator);
}

MotionChecker::~MotionChecker() {
  si_.freeState(test_);
  freeStates(si_, pool_);
}

bool MotionChecker::checkMotion(const ob::State* a, const ob::State* b) {
  if (!exact_) return si_.checkMotion(a, b);
  // DiscreteMotionValidator::checkMotion(s1, s2): s2, then the states j / nd in bisection order.
  if (!si_.isValid(b)) return false;
  const unsigned nd = space_.validSegmentCount(a, b);  // 0 when a == b
  if (nd < 2) return true;
  std::vector<std::pair<std::size_t, std::size_t>>& work = ranges_;
  work.assign(1, {1, nd - 1});
  for (std::size_t r = 0; r < work.size(); ++r) {
    const auto [lo, hi] = work[r];
    const std::size_t mid = (lo + hi) / 2;
    space_.interpolate(a, b, static_cast<double>(mid) / static_cast<double>(nd), test_);
    if (!si_.isValid(test_)) return false;
    if (lo < mid) work.emplace_back(lo, mid - 1);
    if (hi > mid) work.emplace_back(mid + 1, hi);
  }
  return true;
}

bool MotionChecker::checkMotion(const ob::State* a, const ob::State* b,
                                std::pair<ob::State*, double>& last_valid) {
  if (!exact_) return si_.checkMotion(a, b, last_valid);
  // DiscreteMotionValidator::checkMotion(s1, s2, lastValid): the states j / nd in order, then s2.
  const unsigned nd = std::max(1U, space_.validSegmentCount(a, b));
  auto stop = [&](unsigned valid_steps) {
    last_valid.second = static_cast<double>(valid_steps) / static_cast<double>(nd);
    if (last_valid.first != nullptr) space_.interpolate(a, b, last_valid.second, last_valid.first);
    return false;
  };
  for (unsigned j = 1; j < nd; ++j) {
    space_.interpolate(a, b, static_cast<double>(j) / static_cast<double>(nd), test_);
    if (!si_.isValid(test_)) return stop(j - 1);
  }
  if (!si_.isValid(b)) return stop(nd - 1);
  return true;
}

const ob::State* MotionChecker::node(std::size_t k) {
  if (k == 0) return from_;
  if (k == pieces_) return to_;
  if (node_ready_[k] == 0) {
    space_.interpolate(from_, to_, static_cast<double>(k) / static_cast<double>(pieces_),
                       pool_[k - 1]);
    node_ready_[k] = 1;
  }
  return pool_[k - 1];
}

ChainCheck MotionChecker::checkChain(const ob::State* from, const ob::State* to, std::size_t pieces,
                                     const ob::PlannerTerminationCondition& ptc,
                                     std::uint64_t& motion_checks) {
  if (ptc()) return ChainCheck::kStopped;
  from_ = from;
  to_ = to;
  pieces_ = std::max<std::size_t>(pieces, 1);
  while (pool_.size() + 1 < pieces_) pool_.push_back(si_.allocState());
  node_ready_.assign(pieces_ + 1, 0);  // nodes are interpolated when first needed
  counts_.resize(pieces_);
  ++motion_checks;
  if (exact_) return checkChainExact(ptc);
  return checkChainPieces(ptc, motion_checks);
}

ChainCheck MotionChecker::checkChainExact(const ob::PlannerTerminationCondition& ptc) {
  // Piece k's states are its end node k + 1 and interpolate(node k, node k + 1, m / n_k),
  // m = 1 .. n_k - 1, n_k = validSegmentCount(node k, node k + 1). First the inner nodes, in
  // bisection order over the chain (a chain blocked by an obstacle wider than the pieces fails
  // here, after a few nodes); then the pieces' states level by level of each piece's bisection
  // (OMPL's order within a piece), all pieces at one level before the next. Coarse to fine over
  // the whole chain, each state once. The chain's end `to` is a state of the path, valid
  // already.
  std::size_t polled = 0;
  auto poll = [&] { return ++polled % 64 == 0 && ptc(); };
  if (pieces_ >= 2) {
    ranges_.assign(1, {1, pieces_ - 1});
    for (std::size_t r = 0; r < ranges_.size(); ++r) {
      if (poll()) return ChainCheck::kStopped;
      const auto [lo, hi] = ranges_[r];
      const std::size_t mid = (lo + hi) / 2;
      if (!si_.isValid(node(mid))) return ChainCheck::kInvalid;
      if (lo < mid) ranges_.emplace_back(lo, mid - 1);
      if (hi > mid) ranges_.emplace_back(mid + 1, hi);
    }
  }
  // One level of (piece, lo, hi) ranges of state indices within the pieces.
  level_.clear();
  for (std::size_t k = 0; k < pieces_; ++k) {
    counts_[k] = space_.validSegmentCount(node(k), node(k + 1));
    if (counts_[k] >= 2) level_.push_back({k, 1, counts_[k] - 1});
  }
  while (!level_.empty()) {
    next_.clear();
    for (const PieceRange& r : level_) {
      if (poll()) return ChainCheck::kStopped;
      const std::size_t mid = (r.lo + r.hi) / 2;
      space_.interpolate(node(r.piece), node(r.piece + 1),
                         static_cast<double>(mid) / static_cast<double>(counts_[r.piece]), test_);
      if (!si_.isValid(test_)) return ChainCheck::kInvalid;
      if (r.lo < mid) next_.push_back({r.piece, r.lo, mid - 1});
      if (r.hi > mid) next_.push_back({r.piece, mid + 1, r.hi});
    }
    std::swap(level_, next_);
  }
  return ChainCheck::kValid;
}

ChainCheck MotionChecker::checkChainPieces(const ob::PlannerTerminationCondition& ptc,
                                           std::uint64_t& motion_checks) {
  // The whole motion first: its states are checked in bisection order over its length, so a
  // blocked motion is usually rejected after a few states. A valid one is then certified piece
  // by piece (the pieces' states are not the whole's).
  if (!si_.checkMotion(from_, to_)) return ChainCheck::kInvalid;
  if (pieces_ < 2) return ChainCheck::kValid;
  // Piece k runs from node k to node k + 1. Bisection order over [lo, hi) ranges of pieces.
  ranges_.assign(1, {0, pieces_});
  for (std::size_t r = 0; r < ranges_.size(); ++r) {
    const auto [lo, hi] = ranges_[r];
    const std::size_t mid = lo + (hi - lo) / 2;
    if (r % 32 == 31 && ptc()) return ChainCheck::kStopped;
    ++motion_checks;
    if (!si_.checkMotion(node(mid), node(mid + 1))) return ChainCheck::kInvalid;
    if (lo < mid) ranges_.emplace_back(lo, mid);
    if (mid + 1 < hi) ranges_.emplace_back(mid + 1, hi);
  }
  return ChainCheck::kValid;
}

std::vector<ob::State*> MotionChecker::takeInner() {
  const auto n = static_cast<std::ptrdiff_t>(pieces_ > 0 ? pieces_ - 1 : 0);
  for (std::size_t k = 1; k < pieces_; ++k) {
    static_cast<void>(node(k));  // all made already when the chain is valid
  }
  std::vector<ob::State*> inner(pool_.begin(), pool_.begin() + n);
  pool_.erase(pool_.begin(), pool_.begin() + n);
  pieces_ = 0;
  return inner;
}

void freeStates(const ob::SpaceInformation& si, std::vector<ob::State*>& states) {
  for (ob::State* s : states) si.freeState(s);
  states.clear();
}

}  // namespace rope::geometric::detail
