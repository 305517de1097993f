// The rope shortener's rounds and its rope passes (Algorithms 1-2; see rope_shortener.h).

#include "shortener.h"

#include <algorithm>

namespace rope::planner::detail {

void Shortener::initFromForest() {
  const auto a = forest_->a.pathToRoot(forest_->connect_a);
  for (auto it = a.rbegin(); it != a.rend(); ++it) {
    path_.push_back({forest_->a.node(static_cast<std::size_t>(*it)).position_m, 0, *it, uid_++});
  }
  const auto b = forest_->b.pathToRoot(forest_->connect_b);
  for (std::size_t k = 1; k < b.size(); ++k) {
    path_.push_back({forest_->b.node(static_cast<std::size_t>(b[k])).position_m, 1, b[k], uid_++});
  }
}

void Shortener::initFromPath(const std::vector<Vec3>& path) {
  for (const auto& p : path) path_.push_back({p, kNoTree, -1, uid_++});
}

std::vector<Vec3> Shortener::run() {
  recomputeLengths(0);
  // A pass or a round that gains less than this has converged.
  const double reference = reference_length_m_ > 0.0 ? reference_length_m_ : len_.back();
  const double tol = opt_.convergence_ratio * reference;
  const double refine_tol = opt_.refine_convergence_ratio * reference;
  // With taut_only the path is a rope already: straight to the taut step.
  const bool rounds = !(opt_.taut_only && opt_.taut_corners);
  for (std::uint32_t round = 0; rounds && round <= opt_.max_refine_rounds && !stopped(); ++round) {
    const double before_round = len_.back();
    for (std::uint32_t pass = 0; pass < opt_.max_passes && !stopped(); ++pass) {
      ++stats_.passes;
      const double before = len_.back();
      const bool improved = ropePass();
      stats_.cost_after_pass_m.push_back(len_.back());
      // After the first pass the wraps are few corners: cheap to move (see shiftWraps).
      if (round == 0 && pass == 0 && opt_.shift_wraps_m > 0.0 && opt_.converge &&
          !opt_.shift_when_converged) {
        shiftWraps();
        stats_.cost_after_pass_m.push_back(len_.back());
      }
      if (!improved || !opt_.converge || before - len_.back() <= tol) break;
    }
    if (!opt_.refine_corners || !opt_.converge) break;
    // Corner refinement is local and cheap: it runs to a tighter tolerance.
    for (std::uint32_t r = 0; r < opt_.refine_rounds_per_pass && !stopped(); ++r) {
      const double before = len_.back();
      const bool improved = refineCorners();
      stats_.cost_after_pass_m.push_back(len_.back());
      if (!improved || before - len_.back() <= refine_tol) break;
    }
    // Another round only if this one (passes and refinement) gained more than the tolerance.
    if (before_round - len_.back() <= tol) break;
  }
  if (opt_.taut_corners && opt_.converge && !stopped()) {
    // A taut step that moved the path a long way is run again on its own result (at most
    // kTautRuns in all): its rounds stop on the first round that gains little, and after long
    // moves that is often a round in which most corners wait for a neighbour to change, which a
    // fresh run moves again (planner_drawn_straight_edge_test has such a world).
    constexpr int kTautRuns = 3;
    constexpr double kTautRerunGain = 0.01;  // share of the length gained
    for (int run = 0; run < kTautRuns && !stopped(); ++run) {
      const double before_taut = len_.back();
      if (!tautCorners()) break;
      stats_.cost_after_pass_m.push_back(len_.back());
      if (before_taut - len_.back() <= kTautRerunGain * before_taut) break;
    }
  }
  if (rounds && opt_.shift_when_converged && opt_.shift_wraps_m > 0.0 && opt_.converge &&
      !stopped()) {
    shiftWraps();
    stats_.cost_after_pass_m.push_back(len_.back());
  }
  if (forest_ != nullptr) {
    forest_->a.recomputeCosts();
    forest_->b.recomputeCosts();
  }
  std::vector<Vec3> out;
  out.reserve(path_.size());
  for (const auto& e : path_) out.push_back(e.p);
  return out;
}

void Shortener::recomputeLengths(std::size_t from) {
  len_.resize(path_.size());
  if (from == 0) {
    len_[0] = 0.0;
    from = 1;
  }
  for (std::size_t k = from; k < path_.size(); ++k) {
    len_[k] = len_[k - 1] + (path_[k].p - path_[k - 1].p).norm();
  }
}

// One pass of Algorithm 1's loop: for each i from the start, the farthest j that is visible
// and shortens the path. Returns whether any shortcut was applied.
// With restart_after_shortcut, the scan starts again at i = 0 after each shortcut (line 16).
bool Shortener::ropePass() {
  bool improved = false;
  for (std::size_t i = 0; i + 2 < path_.size() && !stopped();) {
    bool cut = false;
    for (std::size_t j = path_.size() - 1; j >= i + 2; --j) {
      if (tick()) return improved;
      // The gain is non-decreasing in j (triangle inequality): once the subpath from i is
      // straight up to j, it is straight for every nearer j too. Compared squared: the
      // chord's length is never taken (gain <= g  <=>  dist >= sub - g).
      const double sub = len_[j] - len_[i];
      const double dist2 = (path_[j].p - path_[i].p).squaredNorm();
      const double keep = sub - std::max(opt_.min_gain_m, kStraightRatio * sub);
      if (!(keep > 0.0) || dist2 >= keep * keep) break;
      // Too little for its span (min_gain_ratio): go on to nearer j, whose gain may pass.
      const double keep_ratio = sub * (1.0 - opt_.min_gain_ratio);
      if (dist2 >= keep_ratio * keep_ratio) continue;
      if (!shortcutFree(i, j, between_)) {
        // The witnesses that refused j usually hide a run of nearer j as well: those are
        // passed over on the witness test alone (each is refused, whatever its gain; a break
        // due within the run is taken at its end, the gain being monotone in j).
        if (witness_refused_) {
          while (j > i + 2 && witnessBlocks(path_[i].p, path_[j - 1].p)) {
            --j;
            ++stats_.witness_hits;
            if (tick()) return improved;
          }
        }
        continue;
      }
      const std::vector<Vec3> between = between_;
      splice(i, j, between);
      improved = true;
      cut = true;
      break;
    }
    i = cut && opt_.restart_after_shortcut ? 0 : i + 1;
  }
  return improved;
}

}  // namespace rope::planner::detail
