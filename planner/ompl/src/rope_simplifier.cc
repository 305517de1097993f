#include "rope/geometric/rope_simplifier.h"

#include "motion_chain.h"

#include <bit>
#include <cmath>
#include <initializer_list>
#include <utility>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace rope::geometric {
namespace {

namespace ob = ompl::base;
using detail::ChainCheck;

// A set of pairs of state ids (open addressing, linear probing): the pairs found blocked. A
// pass looks up every candidate pair, so this is on the hot path; std::unordered_set allocated a
// node per pair.
class PairSet {
 public:
  [[nodiscard]] bool contains(std::uint64_t key) const {
    if (slots_.empty()) return false;
    for (std::size_t s = slot(key);; s = (s + 1) & (slots_.size() - 1)) {
      if (slots_[s] == kEmpty) return false;
      if (slots_[s] == key) return true;
    }
  }
  void insert(std::uint64_t key) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    std::size_t s = slot(key);
    for (; slots_[s] != kEmpty; s = (s + 1) & (slots_.size() - 1)) {
      if (slots_[s] == key) return;
    }
    slots_[s] = key;
    ++size_;
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // ids are < 2^32 - 1
  [[nodiscard]] std::size_t slot(std::uint64_t key) const {
    // Fibonacci hashing: the top bits of the product depend on every bit of the key.
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> shift_);
  }
  void grow() {
    std::vector<std::uint64_t> old = std::move(slots_);
    slots_.assign(old.empty() ? 1024 : 2 * old.size(), kEmpty);
    shift_ = 64 - static_cast<unsigned>(std::countr_zero(slots_.size()));
    size_ = 0;
    for (std::uint64_t k : old) {
      if (k != kEmpty) insert(k);
    }
  }
  std::vector<std::uint64_t> slots_;  // a power of two of them
  unsigned shift_ = 64;
  std::size_t size_ = 0;
};

// The path as states (owned), stable ids (a state never moves) and cumulative lengths.
class Rope {
 public:
  Rope(const ob::SpaceInformation& si, std::vector<ob::State*>& states, double delta,
       double min_gain, const ob::PlannerTerminationCondition& ptc, RopeSimplifierStats& stats)
      : si_(si),
        states_(states),
        delta_(delta),
        min_gain_(min_gain),
        ptc_(ptc),
        stats_(stats),
        checker_(si) {
    for (std::size_t k = 0; k < states_.size(); ++k) ids_.push_back(next_id_++);
    recompute();
  }

  [[nodiscard]] double length() const { return cum_.empty() ? 0.0 : cum_.back(); }
  [[nodiscard]] bool stopped() const { return stopped_; }

  // Step 1: states every delta on each segment whose pieces are all valid.
  void densify() {
    for (std::size_t k = 0; k + 1 < states_.size() && !stopped_; ++k) {
      const double d = si_.distance(states_[k], states_[k + 1]);
      const std::size_t pieces = detail::pieceCount(d, delta_);
      if (pieces < 2) continue;
      const ChainCheck c =
          checker_.checkChain(states_[k], states_[k + 1], pieces, ptc_, stats_.motion_checks);
      if (c != ChainCheck::kValid) {
        stopped_ = c == ChainCheck::kStopped;
        continue;
      }
      splice(k, k + 1, checker_.takeInner());
      k += pieces - 1;
    }
    recompute();
  }

  // Step 2: one rope pass, farthest first. True when a shortcut was applied. With
  // `corners_only`, only the path's corners (and its ends) are tried as shortcut ends: the
  // states between them are intermediate states on straight runs, and a first pass over the
  // corners removes most of a raw path's detours at a fraction of the checks.
  bool pass(bool corners_only = false) {
    ++stats_.passes;
    bool changed = false;
    for (std::size_t i = 0; i + 2 < states_.size() && !stopped_; ++i) {
      if (corners_only && !isCorner(i)) continue;
      for (std::size_t j = states_.size() - 1; j >= i + 2; --j) {
        if (corners_only && !isCorner(j)) continue;
        const double d = si_.distance(states_[i], states_[j]);
        if (d >= cum_[j] - cum_[i] - min_gain_) continue;  // (nearly) straight already
        const std::uint64_t key = (ids_[i] << 32U) | ids_[j];
        if (blocked_.contains(key)) continue;
        const std::size_t pieces = detail::pieceCount(d, delta_);
        const ChainCheck c =
            checker_.checkChain(states_[i], states_[j], pieces, ptc_, stats_.motion_checks);
        if (c == ChainCheck::kStopped) {
          stopped_ = true;
          break;
        }
        if (c == ChainCheck::kInvalid) {
          blocked_.insert(key);
          continue;
        }
        splice(i, j, checker_.takeInner());
        recompute();
        ++stats_.shortcuts;
        changed = true;
        break;
      }
    }
    return changed;
  }

  // Step 3: one round of corner cuts. True when a corner was cut.
  bool refineCorners() {
    bool changed = false;
    ob::State* p = si_.allocState();
    ob::State* q = si_.allocState();
    for (std::size_t k = 1; k + 1 < states_.size() && !stopped_; ++k) {
      const ob::State* a = states_[k - 1];
      const ob::State* c = states_[k];
      const ob::State* b = states_[k + 1];
      const double dac = si_.distance(a, c);
      const double dcb = si_.distance(c, b);
      if (dac + dcb - si_.distance(a, b) <= min_gain_) continue;
      const double shorter = std::min(dac, dcb);
      for (double f = 0.5; f > 0.03; f *= 0.5) {
        si_.getStateSpace()->interpolate(c, a, f * shorter / dac, p);
        si_.getStateSpace()->interpolate(c, b, f * shorter / dcb, q);
        const double gain = si_.distance(p, c) + si_.distance(c, q) - si_.distance(p, q);
        if (gain <= min_gain_) break;  // smaller cuts gain less
        // The new chord first: it is the piece that fails, when one does.
        const ChainCheck r = checkMotions({{p, q}, {a, p}, {q, b}});
        if (r == ChainCheck::kStopped) break;
        if (r == ChainCheck::kInvalid) continue;
        std::vector<ob::State*> cut{p, q};
        si_.freeState(states_[k]);
        states_.erase(states_.begin() + static_cast<std::ptrdiff_t>(k));
        ids_.erase(ids_.begin() + static_cast<std::ptrdiff_t>(k));
        states_.insert(states_.begin() + static_cast<std::ptrdiff_t>(k), cut.begin(), cut.end());
        ids_.insert(ids_.begin() + static_cast<std::ptrdiff_t>(k), {next_id_, next_id_ + 1});
        next_id_ += 2;
        p = si_.allocState();
        q = si_.allocState();
        ++stats_.corner_cuts;
        changed = true;
        ++k;  // q's corner is the next one
        break;
      }
    }
    si_.freeState(p);
    si_.freeState(q);
    recompute();
    return changed;
  }

 private:
  // The ends, and every state where the path turns by more than min_gain.
  [[nodiscard]] bool isCorner(std::size_t k) const {
    if (k == 0 || k + 1 == states_.size()) return true;
    return cum_[k + 1] - cum_[k - 1] - si_.distance(states_[k - 1], states_[k + 1]) > min_gain_;
  }

  ChainCheck checkMotions(
      std::initializer_list<std::pair<const ob::State*, const ob::State*>> motions) {
    for (const auto& [from, to] : motions) {
      if (ptc_()) {
        stopped_ = true;
        return ChainCheck::kStopped;
      }
      ++stats_.motion_checks;
      if (!checker_.checkMotion(from, to)) return ChainCheck::kInvalid;
    }
    return ChainCheck::kValid;
  }

  // Replaces the states strictly between i and j by `inner` (taking ownership).
  void splice(std::size_t i, std::size_t j, const std::vector<ob::State*>& inner) {
    for (std::size_t k = i + 1; k < j; ++k) si_.freeState(states_[k]);
    const auto first = static_cast<std::ptrdiff_t>(i + 1);
    const auto last = static_cast<std::ptrdiff_t>(j);
    states_.erase(states_.begin() + first, states_.begin() + last);
    ids_.erase(ids_.begin() + first, ids_.begin() + last);
    states_.insert(states_.begin() + first, inner.begin(), inner.end());
    std::vector<std::uint64_t> new_ids;
    for (std::size_t k = 0; k < inner.size(); ++k) new_ids.push_back(next_id_++);
    ids_.insert(ids_.begin() + first, new_ids.begin(), new_ids.end());
  }

  void recompute() {
    cum_.assign(states_.size(), 0.0);
    for (std::size_t k = 1; k < states_.size(); ++k) {
      cum_[k] = cum_[k - 1] + si_.distance(states_[k - 1], states_[k]);
    }
  }

  const ob::SpaceInformation& si_;
  std::vector<ob::State*>& states_;
  std::vector<std::uint64_t> ids_;
  std::vector<double> cum_;
  PairSet blocked_;
  std::uint64_t next_id_ = 0;
  double delta_;
  double min_gain_;
  const ob::PlannerTerminationCondition& ptc_;
  RopeSimplifierStats& stats_;
  detail::MotionChecker checker_;
  bool stopped_ = false;
};

void require(bool ok, const std::string& field, double value, const char* what) {
  if (!ok) {
    throw std::invalid_argument("RopeSimplifierOptions: " + field + ": " + what + " (got " +
                                std::to_string(value) + ")");
  }
}

}  // namespace

void RopeSimplifierOptions::validate() const {
  require(std::isfinite(delta), "delta", delta, "must be finite");
  require(std::isfinite(min_gain), "min_gain", min_gain, "must be finite");
  require(convergence_ratio >= 0.0 && convergence_ratio < 1.0, "convergence_ratio",
          convergence_ratio, "must be in [0, 1)");
  require(max_rounds >= 1, "max_rounds", max_rounds, "must be at least 1");
}

double defaultDelta(const ob::StateSpace& space) { return 0.05 * space.getMaximumExtent(); }

bool ropeShortcutPath(ompl::geometric::PathGeometric& path,
                      const ob::PlannerTerminationCondition& ptc,
                      const RopeSimplifierOptions& options, RopeSimplifierStats* stats) {
  options.validate();
  RopeSimplifierStats local;
  RopeSimplifierStats& st = stats != nullptr ? *stats : local;
  st = RopeSimplifierStats{};
  if (path.getStateCount() < 2) return false;
  const ob::SpaceInformation& si = *path.getSpaceInformation();
  const double extent = si.getStateSpace()->getMaximumExtent();
  const double delta = options.delta > 0.0 ? options.delta : defaultDelta(*si.getStateSpace());
  const double min_gain = options.min_gain >= 0.0 ? options.min_gain : 1e-4 * extent;

  Rope rope(si, path.getStates(), delta, min_gain, ptc, st);
  const double input = rope.length();
  rope.densify();
  if (options.corner_pass) rope.pass(true);
  const double tolerance = options.convergence_ratio * input;
  for (std::uint32_t round = 0; round < options.max_rounds && !rope.stopped(); ++round) {
    const double before = rope.length();
    for (;;) {
      const double pass_before = rope.length();
      const bool corners_only = options.later_rounds_corners_only && round > 0;
      if (!rope.pass(corners_only) || rope.stopped() || pass_before - rope.length() <= tolerance) {
        break;
      }
    }
    if (options.refine_corners) {
      for (int r = 0; r < 4 && !rope.stopped(); ++r) {
        const double refine_before = rope.length();
        if (!rope.refineCorners() || refine_before - rope.length() <= tolerance) break;
      }
    }
    if (before - rope.length() <= tolerance) break;
  }
  st.terminated = rope.stopped();
  return rope.length() < input;
}

bool ropeShortcutPath(ompl::geometric::PathGeometric& path, const RopeSimplifierOptions& options,
                      RopeSimplifierStats* stats) {
  return ropeShortcutPath(path, ob::plannerNonTerminatingCondition(), options, stats);
}

}  // namespace rope::geometric
