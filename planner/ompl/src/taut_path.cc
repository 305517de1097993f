#include "taut_path.h"

#include "motion_chain.h"
#include "space_checker.h"

// The planner library's private escape test (planner/src, on this target's private include
// path): one implementation for both planners.
#include "escape_gate.h"

#include "rope/planner/rope_shortener.h"
#include "rope/planner/termination.h"

#include <algorithm>
#include <optional>
#include <vector>

namespace rope::geometric::detail {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using rope::planner::Vec3;

constexpr std::size_t kMoved = static_cast<std::size_t>(-1);

// A state of the taut path: a state of the input (at its index) or a new one (kMoved).
struct Node {
  std::size_t at;
  const ob::State* state;
};

// The path through `nodes`, newly allocated. A leg between two input states that follow each
// other among the input's corners (next_original[a] == b) keeps the input's states between them;
// any other leg must pass checkMotion: split every delta when each piece passes, else whole.
// nullopt when a leg fails or ptc fires.
std::optional<std::vector<ob::State*>> assemble(
    const ob::SpaceInformation& si, const std::vector<ob::State*>& input,
    const std::vector<Node>& nodes, const std::vector<std::size_t>& next_original, double delta,
    const ob::PlannerTerminationCondition& ptc, TautStats& stats) {
  MotionChecker checker(si);
  std::vector<ob::State*> out{si.cloneState(input.front())};
  auto fail = [&] {
    freeStates(si, out);
    return std::optional<std::vector<ob::State*>>{};
  };
  for (std::size_t k = 0; k + 1 < nodes.size(); ++k) {
    const Node& p = nodes[k];
    const Node& q = nodes[k + 1];
    if (p.at != kMoved && q.at != kMoved && next_original[p.at] == q.at) {
      for (std::size_t i = p.at + 1; i <= q.at; ++i) out.push_back(si.cloneState(input[i]));
      continue;
    }
    if (ptc()) {
      stats.terminated = true;
      return fail();
    }
    if (q.at == kMoved && !si.isValid(q.state)) return fail();
    const std::size_t pieces = pieceCount(si.distance(p.state, q.state), delta);
    if (pieces >= 2) {
      const ChainCheck c = checker.checkChain(p.state, q.state, pieces, ptc, stats.motion_checks);
      if (c == ChainCheck::kStopped) {
        stats.terminated = true;
        return fail();
      }
      if (c == ChainCheck::kValid) {
        const std::vector<ob::State*> inner = checker.takeInner();
        out.insert(out.end(), inner.begin(), inner.end());
        out.push_back(si.cloneState(q.state));
        continue;
      }
    }
    ++stats.motion_checks;
    if (!checker.checkMotion(p.state, q.state)) return fail();
    out.push_back(si.cloneState(q.state));
  }
  return out;
}

double lengthOf(const ob::SpaceInformation& si, const std::vector<ob::State*>& states) {
  double l = 0.0;
  for (std::size_t k = 1; k < states.size(); ++k) l += si.distance(states[k - 1], states[k]);
  return l;
}

// Replaces the states of `path` by `states` when shorter; true when it did.
bool replaceIfShorter(og::PathGeometric& path, std::vector<ob::State*> states) {
  const ob::SpaceInformation& si = *path.getSpaceInformation();
  std::vector<ob::State*>& old = path.getStates();
  if (!(lengthOf(si, states) < lengthOf(si, old))) {
    freeStates(si, states);
    return false;
  }
  freeStates(si, old);
  old = std::move(states);
  return true;
}

// On a plain R^3 space: the planner library's taut step (see file comment).
bool tautWithLibrary(og::PathGeometric& path, const ob::PlannerTerminationCondition& ptc,
                     const TautOptions& opt, TautStats& stats) {
  const ob::SpaceInformation& si = *path.getSpaceInformation();
  const std::vector<ob::State*>& states = path.getStates();
  SpaceChecker checker(si);
  std::vector<Vec3> in;
  in.reserve(states.size());
  for (const ob::State* s : states) in.push_back(SpaceChecker::toVec(s));
  planner::ShortenOptions o;
  // New legs come back whole (no leg is longer than the extent): assemble() splits them, each
  // piece checked as PathGeometric::check() will check it.
  o.delta_m = 2.0 * si.getMaximumExtent() + 1.0;
  o.taut_corners = true;
  o.taut_only = true;
  o.certify_pieces = false;  // pieces by checkMotion in assemble(), not by a clearance walk
  o.min_gain_m = opt.min_gain;
  o.taut_clearance_m = opt.clearance;
  o.taut_convergence_ratio = opt.convergence_ratio;
  o.taut_max_rounds = opt.max_rounds;
  o.taut_halvings = opt.halvings;
  const auto tc =
      planner::TerminationCondition::fromFunction([&ptc](std::uint64_t) { return ptc(); });
  planner::ShortenStats ss;
  const std::vector<Vec3> out = planner::shortenPath(checker, in, o, tc, &ss);
  stats.library = true;
  stats.motion_checks += checker.motionChecks();
  stats.terminated = ss.stopped;
  if (ss.stopped || ss.taut_splices == 0) return false;
  // The input's states kept as they were (bit for bit), the moved corners made anew.
  std::vector<ob::State*> made;
  std::vector<Node> nodes;
  std::size_t from = 0;
  for (const Vec3& p : out) {
    const auto it = std::find(in.begin() + static_cast<std::ptrdiff_t>(from), in.end(), p);
    if (it != in.end()) {
      const auto at = static_cast<std::size_t>(it - in.begin());
      nodes.push_back({at, states[at]});
      from = at + 1;
      continue;
    }
    ob::State* s = si.allocState();
    SpaceChecker::set(s, p);
    made.push_back(s);
    nodes.push_back({kMoved, s});
  }
  std::vector<std::size_t> next(in.size());
  for (std::size_t k = 0; k < next.size(); ++k) next[k] = k + 1;
  auto assembled = assemble(si, states, nodes, next, opt.delta, ptc, stats);
  freeStates(si, made);
  return assembled && replaceIfShorter(path, std::move(*assembled));
}

// On any space: corners moved with OMPL's abstractions only (see file comment).
class GenericTaut {
 public:
  GenericTaut(const ob::SpaceInformation& si, const ob::PlannerTerminationCondition& ptc,
              const TautOptions& opt, TautStats& stats)
      : si_(si),
        ptc_(ptc),
        opt_(opt),
        stats_(stats),
        checker_(si),
        y_(si.allocState()),
        best_(si.allocState()),
        target_(si.allocState()) {}
  ~GenericTaut() {
    for (ob::State* s : {y_, best_, target_}) si_.freeState(s);
    freeStates(si_, c_);
  }
  GenericTaut(const GenericTaut&) = delete;
  GenericTaut& operator=(const GenericTaut&) = delete;

  bool run(og::PathGeometric& path);

 private:
  void collect(const std::vector<ob::State*>& states);
  [[nodiscard]] double bend(std::size_t k) const {
    return si_.distance(c_[k - 1], c_[k]) + si_.distance(c_[k], c_[k + 1]) -
           si_.distance(c_[k - 1], c_[k + 1]);
  }
  [[nodiscard]] double length() const { return lengthOf(si_, c_); }
  [[nodiscard]] bool stale(std::size_t k) const {
    return tried_at_[k] > std::max({changed_at_[k - 1], changed_at_[k], changed_at_[k + 1]});
  }
  void touch(std::size_t k) {
    if (k < c_.size()) changed_at_[k] = ++clock_;
  }
  bool motionValid(const ob::State* a, const ob::State* b);
  bool feasible(const ob::State* a, const ob::State* y, const ob::State* b);
  bool drop(std::size_t k);
  void tryLine(std::size_t k, const ob::State* target, double t_max, double& best_gain);
  double move(std::size_t k);

  const ob::SpaceInformation& si_;
  const ob::PlannerTerminationCondition& ptc_;
  const TautOptions& opt_;
  TautStats& stats_;
  MotionChecker checker_;
  ob::State* y_;  // scratch: the trial corner, the best so far, a line's target
  ob::State* best_;
  ob::State* target_;
  std::vector<ob::State*> c_;          // the corners (owned), the ends included
  std::vector<std::size_t> at_;        // each corner's input index, or kMoved
  std::vector<std::size_t> original_;  // the input's corners, by index
  std::vector<std::uint64_t> changed_at_, tried_at_;
  std::uint64_t clock_ = 1;
  bool stopped_ = false;
};

void GenericTaut::collect(const std::vector<ob::State*>& states) {
  const double tiny = 1e-9 * si_.getMaximumExtent();
  at_.push_back(0);
  for (std::size_t k = 1; k + 1 < states.size(); ++k) {
    const double b = si_.distance(states[k - 1], states[k]) +
                     si_.distance(states[k], states[k + 1]) -
                     si_.distance(states[k - 1], states[k + 1]);
    if (b > tiny) at_.push_back(k);
  }
  at_.push_back(states.size() - 1);
  original_ = at_;
  for (const std::size_t k : at_) c_.push_back(si_.cloneState(states[k]));
  changed_at_.assign(c_.size(), 1);
  tried_at_.assign(c_.size(), 0);
}

bool GenericTaut::motionValid(const ob::State* a, const ob::State* b) {
  if (ptc_()) stopped_ = true;
  if (stopped_) return false;
  ++stats_.motion_checks;
  return checker_.checkMotion(a, b);
}

bool GenericTaut::feasible(const ob::State* a, const ob::State* y, const ob::State* b) {
  return !stopped_ && si_.isValid(y) && motionValid(a, y) && motionValid(y, b);
}

// Corner k goes when its neighbours see each other (always shorter: the triangle inequality).
bool GenericTaut::drop(std::size_t k) {
  if (!motionValid(c_[k - 1], c_[k + 1])) return false;
  si_.freeState(c_[k]);
  const auto at = static_cast<std::ptrdiff_t>(k);
  c_.erase(c_.begin() + at);
  at_.erase(at_.begin() + at);
  changed_at_.erase(changed_at_.begin() + at);
  tried_at_.erase(tried_at_.begin() + at);
  touch(k - 1);
  touch(k);
  return true;
}

// The corner k moved along the line from it to `target`, at t_max or at the largest valid step
// below it that bisection finds: kept in best_ when it gains more than best_gain.
void GenericTaut::tryLine(std::size_t k, const ob::State* target, double t_max, double& best_gain) {
  const ob::State* a = c_[k - 1];
  const ob::State* x = c_[k];
  const ob::State* b = c_[k + 1];
  const double f0 = si_.distance(a, x) + si_.distance(x, b);
  const auto gainAt = [&](double t) {
    si_.getStateSpace()->interpolate(x, target, t, y_);
    return f0 - si_.distance(a, y_) - si_.distance(y_, b);
  };
  if (!(gainAt(t_max) > best_gain)) return;  // the line cannot beat the best
  double t = t_max;
  if (!feasible(a, y_, b)) {
    double ok = 0.0;
    double bad = t_max;
    for (int it = 0; it < opt_.halvings && !stopped_; ++it) {
      if (!(gainAt(bad) > best_gain)) break;
      const double mid = 0.5 * (ok + bad);
      gainAt(mid);
      if (feasible(a, y_, b)) {
        ok = mid;
      } else {
        bad = mid;
      }
    }
    if (ok == 0.0 || stopped_) return;
    t = ok;
  }
  const double gain = gainAt(t);
  if (gain > best_gain) {
    best_gain = gain;
    si_.copyState(best_, y_);
  }
}

// Moves corner k along the best of its lines (see file comment); returns the gain.
double GenericTaut::move(std::size_t k) {
  const ob::State* a = c_[k - 1];
  const ob::State* b = c_[k + 1];
  const double la = si_.distance(a, c_[k]);
  const double lb = si_.distance(c_[k], b);
  if (!(la > 0.0) || !(lb > 0.0)) return 0.0;
  double best_gain = 1e-12 * si_.getMaximumExtent();
  const double floor = best_gain;
  for (const double split : {0.5, la / (la + lb)}) {
    si_.getStateSpace()->interpolate(a, b, split, target_);
    tryLine(k, target_, 1.0, best_gain);
  }
  // Half way at most: a corner slid onto its neighbour would be lost, not moved.
  tryLine(k, a, 0.5, best_gain);
  tryLine(k, b, 0.5, best_gain);
  if (!(best_gain > floor) || stopped_) return 0.0;
  si_.copyState(c_[k], best_);
  return best_gain;
}

bool GenericTaut::run(og::PathGeometric& path) {
  const std::vector<ob::State*>& states = path.getStates();
  collect(states);
  if (c_.size() < 3) return false;
  const double tol = opt_.convergence_ratio * length();
  for (std::uint32_t round = 0; round < opt_.max_rounds && !stopped_; ++round) {
    double gain = 0.0;
    for (std::size_t k = 1; k + 1 < c_.size() && !stopped_; ++k) {
      if (stale(k)) continue;
      const double b = bend(k);
      if (drop(k)) {
        gain += b;
        --k;
        continue;
      }
      const double g = move(k);
      if (g > 0.0) {
        gain += g;
        at_[k] = kMoved;
        touch(k);
      } else {
        tried_at_[k] = ++clock_;
      }
    }
    if (!(gain > tol)) break;
  }
  stats_.terminated = stopped_;
  if (stopped_) return false;
  std::vector<Node> nodes;
  for (std::size_t k = 0; k < c_.size(); ++k) nodes.push_back({at_[k], c_[k]});
  std::vector<std::size_t> next(states.size(), kMoved);
  for (std::size_t k = 0; k + 1 < original_.size(); ++k) next[original_[k]] = original_[k + 1];
  auto assembled = assemble(si_, states, nodes, next, opt_.delta, ptc_, stats_);
  return assembled && replaceIfShorter(path, std::move(*assembled));
}

}  // namespace

bool pullTaut(og::PathGeometric& path, const ob::PlannerTerminationCondition& ptc,
              const TautOptions& options, TautStats& stats) {
  if (path.getStateCount() < 3) return false;
  if (isPlainR3(*path.getSpaceInformation())) return tautWithLibrary(path, ptc, options, stats);
  GenericTaut taut(*path.getSpaceInformation(), ptc, options, stats);
  return taut.run(path);
}

bool escapeCanPay(const og::PathGeometric& path, const ob::PlannerTerminationCondition& ptc) {
  const SpaceChecker checker(*path.getSpaceInformation());
  std::vector<Vec3> points;
  for (std::size_t k = 0; k < path.getStateCount(); ++k) {
    points.push_back(SpaceChecker::toVec(path.getState(k)));
  }
  const auto tc =
      planner::TerminationCondition::fromFunction([&ptc](std::uint64_t) { return ptc(); });
  planner::TerminationPoll poll(tc);
  return planner::detail::escapeCanPay(checker, points, poll);
}

}  // namespace rope::geometric::detail
