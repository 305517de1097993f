#include "rope/planner/rope_shortener.h"

#include "rope/planner/certify.h"
#include "rope/planner/plan_result.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace rope::planner {

void ShortenOptions::validate() const {
  if (!std::isfinite(delta_m) || delta_m <= 0.0) {
    throw std::invalid_argument("ShortenOptions: delta_m: must be positive and finite (got " +
                                std::to_string(delta_m) + ")");
  }
  if (max_passes == 0) throw std::invalid_argument("ShortenOptions: max_passes: must be >= 1");
  if (!std::isfinite(min_gain_m) || min_gain_m < 0.0) {
    throw std::invalid_argument("ShortenOptions: min_gain_m: must be >= 0 and finite (got " +
                                std::to_string(min_gain_m) + ")");
  }
}

namespace {

constexpr std::int8_t kNoTree = -1;

struct Elem {
  Vec3 p;
  std::int8_t tree;  // kNoTree, 0 (A) or 1 (B)
  std::int32_t idx;  // node index in its tree
  std::uint32_t uid; // unique per path element ever created, for the blocked-pair memory
};

class Shortener {
 public:
  Shortener(const CollisionChecker& checker, Forest* forest, const ShortenOptions& options,
            ShortenStats& stats)
      : checker_(checker), forest_(forest), opt_(options), stats_(stats) {}

  void initFromForest() {
    const auto a = forest_->a.pathToRoot(forest_->connect_a);
    for (auto it = a.rbegin(); it != a.rend(); ++it) {
      path_.push_back({forest_->a.node(static_cast<std::size_t>(*it)).position_m, 0, *it, uid_++});
    }
    const auto b = forest_->b.pathToRoot(forest_->connect_b);
    for (std::size_t k = 1; k < b.size(); ++k) {
      path_.push_back(
          {forest_->b.node(static_cast<std::size_t>(b[k])).position_m, 1, b[k], uid_++});
    }
  }

  void initFromPath(const std::vector<Vec3>& path) {
    for (const auto& p : path) path_.push_back({p, kNoTree, -1, uid_++});
  }

  std::vector<Vec3> run() {
    recomputeLengths(0);
    for (std::uint32_t round = 0; round <= opt_.max_refine_rounds; ++round) {
      for (std::uint32_t pass = 0; pass < opt_.max_passes; ++pass) {
        ++stats_.passes;
        const bool improved = ropePass();
        stats_.cost_after_pass_m.push_back(len_.back());
        if (!improved || !opt_.converge) break;
      }
      if (!opt_.refine_corners || !opt_.converge) break;
      if (!refineCorners()) break;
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

 private:
  void recomputeLengths(std::size_t from) {
    len_.resize(path_.size());
    if (from == 0) {
      len_[0] = 0.0;
      from = 1;
    }
    for (std::size_t k = from; k < path_.size(); ++k) {
      len_[k] = len_[k - 1] + (path_[k].p - path_[k - 1].p).norm();
    }
  }

  static std::uint64_t key(const Elem& a, const Elem& b) {
    return (static_cast<std::uint64_t>(a.uid) << 32) | b.uid;
  }

  bool segmentFree(const Elem& a, const Elem& b) {
    const std::uint64_t k = key(a, b);
    if (blocked_.count(k) != 0) {
      ++stats_.cached_blocked_hits;
      return false;
    }
    if (acceptable(a.p, b.p)) return true;
    blocked_.insert(k);
    return false;
  }

  // isSegmentFree, then (for accepted segments only, when the checker offers a clearance) the
  // clearance walk of certify.h, so that a taut shortcut grazing an obstacle closer than the
  // walk can prove is refused here rather than failing the final certification.
  bool acceptable(const Vec3& a, const Vec3& b) {
    ++stats_.segment_checks;
    if (!checker_.isSegmentFree(a, b)) return false;
    if (!opt_.certify_shortcuts) return true;
    return certifySegmentByClearance(checker_, a, b) != Certification::kBlocked;
  }

  // One pass of Algorithm 1's loop: for each i from the start, the farthest j that is visible
  // and shortens the path. Returns whether any shortcut was applied.
  bool ropePass() {
    bool improved = false;
    for (std::size_t i = 0; i + 2 < path_.size(); ++i) {
      for (std::size_t j = path_.size() - 1; j >= i + 2; --j) {
        const double dist = (path_[j].p - path_[i].p).norm();
        // The gain is non-decreasing in j (triangle inequality): once the subpath from i is
        // straight up to j, it is straight for every nearer j too.
        if (len_[j] - len_[i] - dist <= opt_.min_gain_m) break;
        if (!segmentFree(path_[i], path_[j])) continue;
        std::vector<Vec3> between;
        const auto pieces =
            std::max<long>(1, static_cast<long>(std::ceil(dist / opt_.delta_m)));
        for (long k = 1; k < pieces; ++k) {
          between.push_back(path_[i].p + (path_[j].p - path_[i].p) *
                                             (static_cast<double>(k) / static_cast<double>(pieces)));
        }
        splice(i, j, between);
        improved = true;
        break;
      }
    }
    return improved;
  }

  // Cuts each remaining corner by the largest free chord among fractions 1/2, 1/4, ... of the
  // shorter neighbouring segment.
  bool refineCorners() {
    bool improved = false;
    for (std::size_t k = 1; k + 1 < path_.size(); ++k) {
      const Vec3 prev = path_[k - 1].p;
      const Vec3 cur = path_[k].p;
      const Vec3 next = path_[k + 1].p;
      const double s1 = (cur - prev).norm();
      const double s2 = (next - cur).norm();
      if (len_[k + 1] - len_[k - 1] - (next - prev).norm() <= opt_.min_gain_m) continue;
      const double s = std::min(s1, s2);
      for (double f = 0.5; f * s > 1e-4; f *= 0.5) {
        const Vec3 u = cur + (prev - cur) * (f * s / s1);
        const Vec3 w = cur + (next - cur) * (f * s / s2);
        const double gain = (u - cur).norm() + (w - cur).norm() - (w - u).norm();
        if (gain <= opt_.min_gain_m) break;
        if (acceptable(u, w)) {
          splice(k - 1, k + 1, {u, w});
          ++k;  // the new w is at k + 1; continue after it
          improved = true;
          break;
        }
      }
    }
    return improved;
  }

  // Replaces the elements strictly between i and j by new points, rewiring the trees.
  void splice(std::size_t i, std::size_t j, const std::vector<Vec3>& between) {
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
    path_.erase(path_.begin() + static_cast<long>(i) + 1, path_.begin() + static_cast<long>(j));
    path_.insert(path_.begin() + static_cast<long>(i) + 1, fresh.begin(), fresh.end());
    recomputeLengths(i + 1);
  }

  const CollisionChecker& checker_;
  Forest* forest_;
  const ShortenOptions& opt_;
  ShortenStats& stats_;
  std::vector<Elem> path_;
  std::vector<double> len_;
  std::unordered_set<std::uint64_t> blocked_;
  std::uint32_t uid_ = 0;
};

}  // namespace

std::vector<Vec3> shortenTrees(const CollisionChecker& checker, Forest& forest,
                               const ShortenOptions& options, ShortenStats* stats) {
  options.validate();
  ShortenStats local;
  ShortenStats& s = stats != nullptr ? *stats : local;
  Shortener shortener(checker, &forest, options, s);
  shortener.initFromForest();
  return shortener.run();
}

std::vector<Vec3> shortenPath(const CollisionChecker& checker, const std::vector<Vec3>& path,
                              const ShortenOptions& options, ShortenStats* stats) {
  options.validate();
  if (path.size() < 3) return path;
  ShortenStats local;
  ShortenStats& s = stats != nullptr ? *stats : local;
  Shortener shortener(checker, nullptr, options, s);
  shortener.initFromPath(path);
  return shortener.run();
}

}  // namespace rope::planner
