// The rope shortener's wrap shifts (ShortenOptions::shift_wraps_m), and the resampling and
// splicing that every change of the path goes through.

#include "shortener.h"

#include "rope/planner/plan_result.h"

namespace rope::planner::detail {

// Rigid lateral shifts of each wrap (a run of turning elements): the run is moved by s along
// the normal of the plane of its two legs, re-shortened on its own between the legs' far ends,
// and kept when the result is shorter. A rope pulled over a rounded edge settles wherever the
// first path crossed it; shortcuts and corner cuts only tighten it there, and sliding single
// corners cannot move a wrap made of many. See ShortenOptions::shift_wraps_m.
void Shortener::shiftWraps() {
  ShortenOptions sub_options = opt_;
  sub_options.shift_wraps_m = 0.0;
  sub_options.taut_corners = false;  // the whole path is pulled taut once, at the end
  // Re-shortened like the path it is compared with: by rope passes alone (max_passes of them)
  // after the first pass, by passes and corner refinement after convergence.
  if (!opt_.shift_when_converged) sub_options.refine_corners = false;
  std::size_t k = 1;
  std::size_t anchor = 0;  // far end of the incoming leg
  while (k + 1 < path_.size() && !stopped()) {
    if (tick()) return;
    if (!turnsAt(k)) {
      ++k;
      continue;
    }
    // The run [p, q]: turning elements, gaps shorter than wrap_gap_m.
    const std::size_t p = k;
    std::size_t q = k;
    for (std::size_t m = k + 1; m + 1 < path_.size(); ++m) {
      if (len_[m] - len_[q] > opt_.wrap_gap_m) break;
      if (turnsAt(m)) q = m;
    }
    std::size_t far = q + 1;
    while (far + 1 < path_.size() && !turnsAt(far)) ++far;
    const std::size_t a = anchor;
    const std::size_t b = far;
    const Vec3 normal = (path_[p].p - path_[a].p).cross(path_[b].p - path_[q].p);
    std::optional<std::size_t> spliced;  // points put between a and b by a kept shift
    if (normal.norm() > 1e-9) {
      const Vec3 e = normal.normalized();
      std::uint32_t trials = 0;
      for (double step = opt_.shift_wraps_m; step >= 0.25 * opt_.shift_wraps_m && !spliced;
           step *= 0.5) {
        for (const double s : {step, -step}) {
          if (trials++ >= opt_.max_shift_trials) break;
          std::vector<Vec3> trial{path_[a].p};
          for (std::size_t m = p; m <= q; ++m) trial.push_back(path_[m].p + s * e);
          trial.push_back(path_[b].p);
          // The trial is not checked: only its re-shortening is, piece by piece (chainFree),
          // before it is kept. A blocked leg that the re-shortening keeps is refused there;
          // one it cuts away costs nothing. (Checking each trial first was about 4% of the
          // env2 map's whole shortening, and left the median costs of env1-3 as they are.)
          ShortenStats sub_stats;
          Shortener sub(checker_, nullptr, sub_options, sub_stats, budget_, len_.back());
          sub.initFromPath(trial);
          const std::vector<Vec3> shorter = sub.run();
          // The sub-shortening's nodes return to the budget; the kept splice pays for its own.
          budget_.nodes_left += sub.nodesTaken();
          stats_.segment_checks += sub_stats.segment_checks;
          stats_.probe_points += sub_stats.probe_points;
          stats_.piece_certifications += sub_stats.piece_certifications;
          stats_.cached_blocked_hits += sub_stats.cached_blocked_hits;
          if (pathCost_m(shorter) >= len_[b] - len_[a] - opt_.min_gain_m) continue;
          if (stopped()) return;
          std::optional<std::vector<Vec3>> between_or = resampled(shorter);
          if (!between_or) return;
          std::vector<Vec3> between = std::move(*between_or);
          if (!chainFree(path_[a].p, between, path_[b].p)) continue;
          if (!takeNodes(between.size() + 1)) return;
          ++stats_.wrap_shifts;
          spliced = between.size();
          splice(a, b, between);
          break;
        }
      }
    }
    if (spliced) {
      // The old b is now at a + 1 + *spliced; the last turning element before it is the next
      // wrap's anchor.
      k = a + 1 + *spliced;
      anchor = k - 1;
      while (anchor > a && !turnsAt(anchor)) --anchor;
      continue;
    }
    anchor = q;
    k = q + 1;
  }
}

// The interior points of `pts` with every segment split into pieces of at most delta;
// nullopt (the shortening stops) when they would not fit the node budget.
std::optional<std::vector<Vec3>> Shortener::resampled(const std::vector<Vec3>& pts) {
  std::vector<Vec3> out;
  for (std::size_t m = 0; m + 1 < pts.size(); ++m) {
    if (m > 0) out.push_back(pts[m]);
    const auto pieces = piecesWithin((pts[m + 1] - pts[m]).norm());
    if (!pieces || out.size() + *pieces > budget_.nodes_left + 1) {
      budget_.node_limit_reached = true;
      return std::nullopt;
    }
    const auto count = static_cast<double>(*pieces);
    for (std::uint64_t n = 1; n < *pieces; ++n) {
      out.push_back(pts[m] + (pts[m + 1] - pts[m]) * (static_cast<double>(n) / count));
    }
  }
  return out;
}

// Replaces the elements strictly between i and j by new points, rewiring the trees.
void Shortener::splice(std::size_t i, std::size_t j, const std::vector<Vec3>& between) {
  ++stats_.shortcuts;
  const Elem ei = path_[i];
  const Elem ej = path_[j];
  std::vector<Elem> fresh(between.size());
  if (forest_ == nullptr) {
    for (std::size_t k = 0; k < between.size(); ++k) {
      fresh[k] = {between[k], kNoTree, -1, uid_++};
    }
  } else if (ei.tree == 0 && ej.tree == 0) {
    // Inside A (lines 9-12): q_j hangs from a chain hanging from q_i.
    std::int32_t last = ei.idx;
    for (std::size_t k = 0; k < between.size(); ++k) {
      last = forest_->a.add(between[k], last);
      fresh[k] = {between[k], 0, last, uid_++};
    }
    forest_->a.setParent(ej.idx, last);
  } else {
    // Inside B, or from A to B (lines 13-15): the chain grows in B from q_j.
    std::int32_t last = ej.idx;
    for (std::size_t k = between.size(); k-- > 0;) {
      last = forest_->b.add(between[k], last);
      fresh[k] = {between[k], 1, last, uid_++};
    }
    if (ei.tree == 1) {
      forest_->b.setParent(ei.idx, last);
    } else {
      forest_->connect_a = ei.idx;
      forest_->connect_b = forest_->b.add(ei.p, last);
    }
  }
  turns_dirty_ = true;
  path_.erase(path_.begin() + static_cast<long>(i) + 1, path_.begin() + static_cast<long>(j));
  path_.insert(path_.begin() + static_cast<long>(i) + 1, fresh.begin(), fresh.end());
  recomputeLengths(i + 1);
  // A splice moves the whole tail of the path: on a path of many nodes (a tiny delta) it is
  // far heavier than a unit of the poll's stride, so the condition is evaluated after each.
  (void)budget_.poll.stopNow();
}

}  // namespace rope::planner::detail
