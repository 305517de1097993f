#include "rope/planner/rope_shortener.h"

#include "pieces.h"
#include "rope/planner/certify.h"
#include "rope/planner/plan_result.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <optional>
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
  if (refine_rounds_per_pass == 0) {
    throw std::invalid_argument("ShortenOptions: refine_rounds_per_pass: must be >= 1");
  }
  if (!(refine_convergence_ratio >= 0.0 && refine_convergence_ratio < 1.0)) {
    throw std::invalid_argument("ShortenOptions: refine_convergence_ratio: must be in [0, 1) (got " +
                                std::to_string(refine_convergence_ratio) + ")");
  }
  if (!(convergence_ratio >= 0.0 && convergence_ratio < 1.0)) {
    throw std::invalid_argument("ShortenOptions: convergence_ratio: must be in [0, 1) (got " +
                                std::to_string(convergence_ratio) + ")");
  }
  if (!std::isfinite(shift_wraps_m) || shift_wraps_m < 0.0) {
    throw std::invalid_argument("ShortenOptions: shift_wraps_m: must be >= 0 and finite (got " +
                                std::to_string(shift_wraps_m) + ")");
  }
  if (!std::isfinite(wrap_gap_m) || wrap_gap_m <= 0.0) {
    throw std::invalid_argument("ShortenOptions: wrap_gap_m: must be positive and finite (got " +
                                std::to_string(wrap_gap_m) + ")");
  }
  if (witnesses > 1024) {
    throw std::invalid_argument("ShortenOptions: witnesses: must be in [0, 1024] (got " +
                                std::to_string(witnesses) + ")");
  }
  if (taut_max_rounds == 0) throw std::invalid_argument("ShortenOptions: taut_max_rounds: must be >= 1");
  if (taut_halvings < 1) {
    throw std::invalid_argument("ShortenOptions: taut_halvings: must be >= 1 (got " +
                                std::to_string(taut_halvings) + ")");
  }
  if (!(taut_convergence_ratio >= 0.0 && taut_convergence_ratio < 1.0)) {
    throw std::invalid_argument("ShortenOptions: taut_convergence_ratio: must be in [0, 1) (got " +
                                std::to_string(taut_convergence_ratio) + ")");
  }
  if (!std::isfinite(taut_min_move_gain_m) || taut_min_move_gain_m < 0.0) {
    throw std::invalid_argument("ShortenOptions: taut_min_move_gain_m: must be >= 0 and finite (got " +
                                std::to_string(taut_min_move_gain_m) + ")");
  }
  if (!std::isfinite(taut_clearance_m) || taut_clearance_m <= 0.0) {
    throw std::invalid_argument("ShortenOptions: taut_clearance_m: must be positive and finite (got " +
                                std::to_string(taut_clearance_m) + ")");
  }
  if (max_new_nodes == 0 || max_new_nodes > kMaxNewNodes) {
    throw std::invalid_argument("ShortenOptions: max_new_nodes: must be in [1, " +
                                std::to_string(kMaxNewNodes) + "] (got " +
                                std::to_string(max_new_nodes) + ")");
  }
  if (!std::isfinite(min_gain_m) || min_gain_m < 0.0) {
    throw std::invalid_argument("ShortenOptions: min_gain_m: must be >= 0 and finite (got " +
                                std::to_string(min_gain_m) + ")");
  }
  if (!(min_gain_ratio >= 0.0 && min_gain_ratio < 1.0)) {
    throw std::invalid_argument("ShortenOptions: min_gain_ratio: must be in [0, 1) (got " +
                                std::to_string(min_gain_ratio) + ")");
  }
}

ShortenOptions ShortenOptions::paperExact(double delta_m) {
  ShortenOptions o;
  o.delta_m = delta_m;
  o.converge = false;
  o.max_passes = 1;
  o.min_gain_m = 0.0;
  o.min_gain_ratio = 0.0;
  o.defer_piece_certification = false;
  o.refine_corners = false;
  o.slide_corners = false;
  o.shift_wraps_m = 0.0;
  o.shift_when_converged = false;
  o.taut_corners = false;
  o.restart_after_shortcut = true;
  return o;
}

namespace {

constexpr std::int8_t kNoTree = -1;
// A subpath whose length exceeds its chord by at most this share of itself is straight (the
// paper's bypass, with a rounding margin; see ShortenOptions::paperExact). Far below any
// min_gain_m > 0 on paths shorter than a million kilometres, so it only matters at 0.
constexpr double kStraightRatio = 1e-9;
// A span given to probedBlocked when the segment's ends are not path elements.
constexpr std::size_t kNoSpan = static_cast<std::size_t>(-1);
// Cap on the turning elements whose nearest chord points are probed first (cornersBlock).
constexpr int kCornerProbes = 8;
// The exact refusals remembered as probe hints, and how near a chord must pass one to be probed
// there (hintsBlock).
constexpr std::size_t kHints = 4;
constexpr double kHintReach_m = 1.0;

struct Elem {
  Vec3 p;
  std::int8_t tree;  // kNoTree, 0 (A) or 1 (B)
  std::int32_t idx;  // node index in its tree
  std::uint32_t uid; // unique per path element ever created, for the blocked-pair memory
};

// What a shortening may still spend: the poll of the termination condition and the nodes it may
// still insert (shared by the sub-shortenings of the wrap shifts).
struct Budget {
  TerminationPoll& poll;
  std::uint64_t nodes_left;
  bool node_limit_reached = false;
  [[nodiscard]] bool exhausted() const { return node_limit_reached || poll.fired(); }
};

class Shortener {
 public:
  // reference_length_m: the length the convergence ratios refer to (0: the given path's).
  Shortener(const CollisionChecker& checker, Forest* forest, const ShortenOptions& options,
            ShortenStats& stats, Budget& budget, double reference_length_m = 0.0)
      : checker_(checker), forest_(forest), opt_(options), stats_(stats), budget_(budget),
        reference_length_m_(reference_length_m) {}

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
    // A pass or a round that gains less than this has converged.
    const double reference = reference_length_m_ > 0.0 ? reference_length_m_ : len_.back();
    const double tol = opt_.convergence_ratio * reference;
    const double refine_tol = opt_.refine_convergence_ratio * reference;
    for (std::uint32_t round = 0; round <= opt_.max_refine_rounds && !stopped(); ++round) {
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
      if (tautCorners()) stats_.cost_after_pass_m.push_back(len_.back());
    }
    if (opt_.shift_when_converged && opt_.shift_wraps_m > 0.0 && opt_.converge && !stopped()) {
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

 private:
  [[nodiscard]] bool stopped() const { return budget_.exhausted(); }
  // One unit of work; true when the shortening must stop.
  [[nodiscard]] bool tick() { return budget_.node_limit_reached || budget_.poll.stop(); }
  // A unit of tens of queries (a taut move's feasibility, a leg's contact search): the
  // condition is evaluated now.
  [[nodiscard]] bool heavyTick() { return budget_.node_limit_reached || budget_.poll.stopNow(); }
  // Takes `pieces - 1` new nodes from the budget; false (and the shortening stops) when short.
  bool takeNodes(std::uint64_t pieces) {
    if (pieces - 1 > budget_.nodes_left) {
      budget_.node_limit_reached = true;
      return false;
    }
    budget_.nodes_left -= pieces - 1;
    taken_ += pieces - 1;
    return true;
  }
  // The piece count of a new segment, within what the budget allows; nullopt (and the
  // shortening stops) when the budget cannot pay for it.
  std::optional<std::uint64_t> piecesWithin(double dist) {
    const auto n = detail::piecesOf(dist, opt_.delta_m, budget_.nodes_left + 1);
    if (!n) budget_.node_limit_reached = true;
    return n;
  }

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

  // Early exit for blocked segments. First the witnesses (no lookup), then isFree where the
  // segment passes the hints of the last exact refusals (hintsBlock) and, for a chord between
  // path elements i < j, the turning elements between them (cornersBlock); then at the
  // midpoint, the quarter points, the eighths and the sixteenths (at most 15 points, no closer
  // than 0.25 m). One blocked point proves the segment blocked, for a few lookups instead of a
  // clearance walk; when all are free the exact check decides. (On the env2 map, 15 points
  // were faster than 7: many blocked pairs pass the coarser probe and cost a walk.) A segment
  // longer than 4 m that passes them is probed near its ends too, at 1/8, 1/4, 1/2, 1, ... m
  // from each end up to a sixteenth of its length: a long candidate to a rope corner on a wall
  // is blocked just before the corner, and the exact walk from the far end took 20-120 us on
  // stope-depth-200 to get there.
  bool probedBlocked(const Vec3& a, const Vec3& b, std::size_t i = kNoSpan,
                     std::size_t j = kNoSpan) {
    witness_refused_ = false;
    if (!opt_.probe_blocked) return false;
    if (tick()) return true;  // blocked as far as a stopping caller cares
    if (witnessBlocks(a, b)) {
      ++stats_.witness_hits;
      return true;
    }
    if (hintsBlock(a, b)) return true;
    if (i != kNoSpan && cornersBlock(a, b, i, j)) return true;
    const double length = (b - a).norm();
    for (int level = 1; level <= 4; ++level) {
      const int n = 1 << level;
      if (level > 1 && length / n < 0.25) break;
      for (int k = 1; k < n; k += 2) {
        if (probeBlocked(a + (b - a) * (static_cast<double>(k) / n))) return true;
      }
    }
    if (length > 4.0) {
      const Vec3 u = (b - a) / length;
      for (double s = 0.125; s < length / 16.0; s *= 2.0) {
        if (probeBlocked(b - s * u) || probeBlocked(a + s * u)) return true;
      }
    }
    return false;
  }

  // Where an exact check refused a segment (CollisionChecker::checkSegment): a witness when it
  // has a blocked radius, and a hint either way.
  void rememberBlock(const Vec3& q) {
    rememberWitness(q);
    if (hints_.size() < kHints) {
      hints_.push_back(q);
    } else {
      hints_[next_hint_] = q;
    }
    next_hint_ = (next_hint_ + 1) % kHints;
  }

  // The chord [a, b] probed first at its points nearest to the hints that it passes within
  // kHintReach_m of: the candidates of a pass run in fans from one element, and a chord the
  // exact walk refused is usually refused at about the same place as its neighbours. On
  // stope-depth-200 the exact refusals were most of the shortening's time (600 walks of some
  // 100 m each per solve).
  bool hintsBlock(const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double len2 = ab.squaredNorm();
    if (!(len2 > 0.0)) return false;
    for (const Vec3& h : hints_) {
      const double t = (h - a).dot(ab) / len2;
      if (!(t > 0.0 && t < 1.0)) continue;
      const Vec3 q = a + t * ab;
      if ((q - h).squaredNorm() < kHintReach_m * kHintReach_m && probeBlocked(q)) return true;
    }
    return false;
  }

  // One probe point: whether isFree refuses it (then its blocked ball becomes a witness).
  // Each lookup is a unit of work: a candidate may take a few dozen.
  bool probeBlocked(const Vec3& q) {
    if (tick()) return true;  // blocked as far as a stopping caller cares
    ++stats_.probe_points;
    if (checker_.isFree(q)) return false;
    rememberWitness(q);
    return true;
  }

  // The chord [a, b] of path elements i < j, probed first where it passes the turning elements
  // between them (the points of the chord nearest to them, at most kCornerProbes, from i on): a
  // rope bends round what holds it, so a chord across a bend meets the obstacle there. On the
  // env2 map, after the first pass, these points prove blocked nearly every chord that the
  // witnesses do not, in one or two lookups where the midpoint-first probe took about eight.
  bool cornersBlock(const Vec3& a, const Vec3& b, std::size_t i, std::size_t j) {
    if (turns_dirty_) {
      turns_.clear();
      for (std::size_t k = 1; k + 1 < path_.size(); ++k) {
        if (turnsAt(k)) turns_.push_back(k);
      }
      turns_dirty_ = false;
    }
    const Vec3 ab = b - a;
    const double len2 = ab.squaredNorm();
    if (!(len2 > 0.0)) return false;
    auto it = std::upper_bound(turns_.begin(), turns_.end(), i);
    for (int n = 0; it != turns_.end() && *it < j && n < kCornerProbes; ++it, ++n) {
      const double t = (path_[*it].p - a).dot(ab) / len2;
      if (t > 0.0 && t < 1.0 && probeBlocked(a + t * ab)) return true;
    }
    return false;
  }

  // A ball of blocked space (CollisionChecker::blockedBall) by its centre and squared radius
  // (ShortenOptions::witnesses).
  struct Witness {
    Vec3 p;
    double radius2_m2;
  };

  void rememberWitness(const Vec3& q) {
    if (opt_.witnesses == 0) return;
    const auto [centre, r] = checker_.blockedBall(q);
    if (!(r > 0.0)) return;
    if (witnesses_.size() < opt_.witnesses) witnesses_.emplace_back();
    witnesses_[next_witness_].p = centre;
    witnesses_[next_witness_].radius2_m2 = r * r;
    last_hit_ = next_witness_;  // the newest is the likeliest to block the next candidates
    next_witness_ = (next_witness_ + 1) % opt_.witnesses;
  }

  // Whether [a, b] passes strictly within a witness's radius of it (then it is blocked). The
  // witness that proved the last candidate blocked is tried first: a pass's candidates from one
  // node run along the path, and one obstacle hides many of them in a row.
  bool witnessBlocks(const Vec3& a, const Vec3& b) {
    witness_refused_ = false;
    if (witnesses_.empty()) return false;
    const Vec3 ab = b - a;
    const double len2 = ab.squaredNorm();
    if (!blocks(witnesses_[last_hit_], a, b, ab, len2)) {
      std::size_t k = 0;
      for (; k < witnesses_.size(); ++k) {
        if (k != last_hit_ && blocks(witnesses_[k], a, b, ab, len2)) break;
      }
      if (k == witnesses_.size()) return false;
      last_hit_ = k;
    }
    witness_refused_ = true;
    return true;
  }

  // Whether [a, b] (ab = b - a, len2 = |ab|^2) passes strictly within w's radius of it. The
  // nearest point of the segment is a, b, or the foot of the perpendicular, whose squared
  // distance is |d x ab|^2 / |ab|^2 (no cancellation, unlike |d|^2 - s^2 / |ab|^2).
  static bool blocks(const Witness& w, const Vec3& a, const Vec3& b, const Vec3& ab,
                     double len2) {
    const Vec3 d = w.p - a;
    const double s = d.dot(ab);
    if (s <= 0.0 || !(len2 > 0.0)) return d.squaredNorm() < w.radius2_m2;
    if (s >= len2) return (w.p - b).squaredNorm() < w.radius2_m2;
    return d.cross(ab).squaredNorm() < w.radius2_m2 * len2;
  }

  bool segmentFree(const Vec3& a, const Vec3& b) {
    if (probedBlocked(a, b) || tick()) return false;
    ++stats_.segment_checks;
    return checker_.isSegmentFree(a, b);
  }

  // The pieces a shortcut will leave in the path, each certified on its own (see
  // ShortenOptions::certify_pieces) unless that is left to the certification of the returned
  // path (ShortenOptions::defer_piece_certification).
  bool piecesCertified(const Vec3& from, const std::vector<Vec3>& via, const Vec3& to) {
    // Cheap guard first: every intermediate node must itself be free.
    for (const auto& p : via) {
      if (tick()) return false;
      ++stats_.probe_points;
      if (!checker_.isFree(p)) return false;
    }
    if (!opt_.certify_pieces || opt_.defer_piece_certification || via.empty()) return true;
    Vec3 prev = from;
    for (std::size_t k = 0; k <= via.size(); ++k) {
      const Vec3& next = k < via.size() ? via[k] : to;
      ++stats_.piece_certifications;
      if (certifySegmentByClearance(checker_, prev, next, budget_.poll) == Certification::kBlocked) {
        return false;
      }
      prev = next;
    }
    return !stopped();
  }

  // Whether the shortcut between path elements a and b may be taken (blocked pairs are
  // remembered: node positions never move).
  // The probe runs first: it is about as cheap as the memory lookup and settles most pairs;
  // only pairs that needed the exact check are remembered.
  bool shortcutFree(std::size_t i, std::size_t j, std::vector<Vec3>& between) {
    const Elem& a = path_[i];
    const Elem& b = path_[j];
    if (probedBlocked(a.p, b.p, i, j)) return false;
    const std::uint64_t k = key(a, b);
    if (blocked_.count(k) != 0) {
      ++stats_.cached_blocked_hits;
      return false;
    }
    // The nodes the shortcut would insert must fit the budget before anything is checked.
    const auto pieces = piecesWithin((b.p - a.p).norm());
    if (!pieces) return false;
    ++stats_.segment_checks;
    const CollisionChecker::SegmentVerdict verdict = checker_.checkSegment(a.p, b.p);
    if (verdict.located) rememberBlock(verdict.blocked_at);
    if (verdict.free) {
      between.clear();
      const auto count = static_cast<double>(*pieces);
      for (std::uint64_t n = 1; n < *pieces; ++n) {
        if (tick()) return false;
        between.push_back(a.p + (b.p - a.p) * (static_cast<double>(n) / count));
      }
      if (piecesCertified(a.p, between, b.p)) return takeNodes(*pieces);
    }
    if (stopped()) return false;  // a stopped check proves nothing: not remembered
    blocked_.insert(k);
    return false;
  }

  // Every piece of from -> via... -> to (and each certified, as piecesCertified).
  bool chainFree(const Vec3& from, const std::vector<Vec3>& via, const Vec3& to) {
    Vec3 prev = from;
    for (std::size_t k = 0; k <= via.size(); ++k) {
      const Vec3& next = k < via.size() ? via[k] : to;
      if (!segmentFree(prev, next)) return false;
      if (opt_.certify_pieces && !opt_.defer_piece_certification &&
          !std::isnan(checker_.clearance_m(prev)) &&
          certifySegmentByClearance(checker_, prev, next, budget_.poll) ==
              Certification::kBlocked) {
        return false;
      }
      prev = next;
    }
    return !stopped();
  }

  // One pass of Algorithm 1's loop: for each i from the start, the farthest j that is visible
  // and shortens the path. Returns whether any shortcut was applied.
  // With restart_after_shortcut, the scan starts again at i = 0 after each shortcut (line 16).
  bool ropePass() {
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

  // Cuts each remaining corner by the largest free chord among fractions 1/2, 1/4, ... of the
  // shorter neighbouring segment.
  bool refineCorners() {
    bool improved = false;
    for (std::size_t k = 1; k + 1 < path_.size(); ++k) {
      if (tick()) return improved;
      const Vec3 prev = path_[k - 1].p;
      const Vec3 cur = path_[k].p;
      const Vec3 next = path_[k + 1].p;
      const double s1 = (cur - prev).norm();
      const double s2 = (next - cur).norm();
      if (len_[k + 1] - len_[k - 1] - (next - prev).norm() <= opt_.min_gain_m) continue;
      const double s = std::min(s1, s2);
      if (opt_.slide_corners && slideCorner(k, prev, cur, next, s)) {
        improved = true;
        continue;
      }
      for (double f = 0.5; f * s > 1e-4 && !stopped(); f *= 0.5) {
        const Vec3 u = cur + (prev - cur) * (f * s / s1);
        const Vec3 w = cur + (next - cur) * (f * s / s2);
        const double gain = (u - cur).norm() + (w - cur).norm() - (w - u).norm();
        if (gain <= opt_.min_gain_m) break;
        if (chainFree(prev, {u, w}, next)) {
          if (!takeNodes(3)) return improved;
          splice(k - 1, k + 1, {u, w});
          ++k;  // the new w is at k + 1; continue after it
          improved = true;
          break;
        }
      }
    }
    return improved;
  }

  // Moves corner k along the obstacle: down the gradient of |x - prev| + |x - next| with the
  // component into the obstacle (along the clearance gradient) removed, by the largest of
  // s/2, s/4, ... that keeps both segments free and shortens the path. A corner held on an
  // obstacle's edge can so slide along the edge, which shortcuts between nodes cannot do.
  bool slideCorner(std::size_t k, const Vec3& prev, const Vec3& cur, const Vec3& next, double s) {
    const double c0 = checker_.clearance_m(cur);
    if (std::isnan(c0)) return false;
    const Vec3 g = (cur - prev).normalized() + (cur - next).normalized();
    const double h = std::min(0.1, 0.25 * s);
    Vec3 n;
    for (int a = 0; a < 3; ++a) {
      const Vec3 e = Vec3::Unit(a) * h;
      n[a] = checker_.clearance_m(cur + e) - checker_.clearance_m(cur - e);
    }
    Vec3 d = -g;
    if (n.norm() > 1e-12) {
      n.normalize();
      const double into = d.dot(n);
      if (into < 0.0) d -= into * n;
    }
    if (d.norm() < 1e-9) return false;
    d.normalize();
    const double f0 = (cur - prev).norm() + (next - cur).norm();
    for (double step = 0.5 * s; step > 1e-4 && !stopped(); step *= 0.5) {
      const Vec3 x = cur + step * d;
      if ((x - prev).norm() + (next - x).norm() >= f0 - opt_.min_gain_m) continue;
      if (chainFree(prev, {x}, next)) {
        if (!takeNodes(2)) return false;
        splice(k - 1, k + 1, {x});
        return true;
      }
    }
    return false;
  }

  // ---- Taut corners (ShortenOptions::taut_corners) ----

  // Whether corner y between a and b may be taken: y keeps a clearance above taut_clearance_m
  // and both legs are free (isSegmentFree, exact: no margin on the legs, whose clearance a walk
  // would only sample; the pieces are certified once, when the result is spliced in).
  bool tautFeasible(const Vec3& a, const Vec3& y, const Vec3& b, bool has_clearance) {
    if (heavyTick()) return false;
    if (has_clearance && !(checker_.clearance_m(y) > opt_.taut_clearance_m)) return false;
    if (!checker_.isFree(y)) return false;
    return segmentFree(a, y) && segmentFree(y, b);
  }

  // Whether the leg [p, q] is free (isSegmentFree) and, with certify_pieces and a clearance,
  // each of the pieces it will be resampled into (every delta) is certified from its start.
  bool tautLegFree(const Vec3& p, const Vec3& q, bool has_clearance) {
    if (!segmentFree(p, q)) return false;
    if (!opt_.certify_pieces || !has_clearance) return true;
    const auto pieces = detail::piecesOf((q - p).norm(), opt_.delta_m, budget_.nodes_left + 1);
    if (!pieces) return false;
    const auto count = static_cast<double>(*pieces);
    Vec3 prev = p;
    for (std::uint64_t n = 1; n <= *pieces; ++n) {
      const Vec3 next = n == *pieces ? q : Vec3(p + (q - p) * (static_cast<double>(n) / count));
      ++stats_.piece_certifications;
      if (certifySegmentByClearance(checker_, prev, next, budget_.poll) == Certification::kBlocked) {
        return false;
      }
      prev = next;
    }
    return !stopped();
  }

  // The clearance gradient at x by central differences (zero when flat or unavailable).
  Vec3 clearanceGradient(const Vec3& x, double clr) {
    const double h = std::clamp(0.5 * clr, 1e-7, 1e-2);
    Vec3 n;
    for (int i = 0; i < 3; ++i) {
      const Vec3 e = Vec3::Unit(i) * h;
      n[i] = checker_.clearance_m(x + e) - checker_.clearance_m(x - e);
    }
    if (!n.allFinite() || n.norm() < 1e-12) return Vec3::Zero();
    return n.normalized();
  }

  // Whether the corners c[k..m] moved by v may be taken (the corners keep the clearance, every
  // leg from c[k - 1] to c[m + 1] is free).
  bool tautGroupFeasible(const std::vector<Vec3>& c, std::size_t k, std::size_t m, const Vec3& v,
                         bool has_clearance) {
    if (k == m) return tautFeasible(c[k - 1], c[k] + v, c[k + 1], has_clearance);
    for (std::size_t i = k; i <= m; ++i) {
      if (heavyTick()) return false;
      const Vec3 y = c[i] + v;
      if (has_clearance && !(checker_.clearance_m(y) > opt_.taut_clearance_m)) return false;
      if (!checker_.isFree(y)) return false;
    }
    for (std::size_t i = k - 1; i <= m; ++i) {
      const Vec3 p = i < k ? c[i] : Vec3(c[i] + v);
      const Vec3 q = i + 1 > m ? c[i + 1] : Vec3(c[i + 1] + v);
      if (!segmentFree(p, q)) return false;
    }
    return true;
  }

  // The direction of the obstacle's edge nearest x, when x is near one: the clearance gradient
  // at four points around x in its tangent plane (oriented by `along`) turns about the edge,
  // and the largest cross product with the gradient at x lies along it. Zero when there is no
  // turn (a face, or no obstacle near).
  Vec3 edgeDirection(const Vec3& x, const Vec3& n, const Vec3& along, double clr) {
    const Vec3 tangent = along - along.dot(n) * n;
    if (tangent.norm() < 1e-12) return Vec3::Zero();
    const Vec3 u = tangent.normalized();
    const Vec3 w = n.cross(u);
    // At two scales, so that a corner beside an edge (on a face, near its rim) finds it too.
    // (On a convex obstacle the tangent plane keeps at least the clearance of x.)
    Vec3 e = Vec3::Zero();
    for (const double scale : {2.0, 16.0}) {
      const double s = std::clamp(scale * clr, 1e-6, 1e-2);
      for (const Vec3& step : {u, Vec3(-u), w, Vec3(-w)}) {
        const Vec3 x2 = x + s * step;
        const Vec3 cross = n.cross(clearanceGradient(x2, checker_.clearance_m(x2)));
        if (cross.norm() > e.norm()) e = cross;
      }
      if (e.norm() > 1e-3) break;
    }
    return e.norm() > 1e-3 ? Vec3(e.normalized()) : Vec3::Zero();
  }

  // Moves the corners c[k..m] (one, or two joined by a short leg, which move as one: the two
  // rims of a thin wall) rigidly to lower the length of the outer legs (to c[k - 1] and
  // c[m + 1]), along the best of a few directions: the pull of the legs, each outer leg (the
  // corner slides along it: always a descent direction), the pull in the tangent plane of the
  // nearest obstacle, and the obstacle's edge (see edgeDirection); the pull alone when its
  // minimum is feasible. Along each the length is convex: its minimum t* is in closed form, then
  // the largest feasible step in [0, t*] is found by bisection on tautGroupFeasible. Returns the
  // gain.
  double tautMove(std::vector<Vec3>& c, std::size_t k, std::size_t m, bool has_clearance) {
    const Vec3 a = c[k - 1];
    const Vec3 xa = c[k];
    const Vec3 xb = c[m];
    const Vec3 b = c[m + 1];
    const double la = (xa - a).norm();
    const double lb = (b - xb).norm();
    if (la < 1e-12 || lb < 1e-12) return 0.0;
    const Vec3 pull = -((xa - a) / la + (xb - b) / lb);
    if (pull.norm() < 1e-12) return 0.0;
    const double f0 = la + lb;
    const auto f = [&](double t, const Vec3& d) {
      return (xa + t * d - a).norm() + (b - xb - t * d).norm();
    };
    double best_gain = 0.0;
    Vec3 best = Vec3::Zero();
    // Tries the line x + t d, t in [0, t_max]; returns whether its free minimum was feasible.
    const auto tryLine = [&](const Vec3& d, double t_max) {
      // The minimum of |xa + t d - a| + |b - xb - t d| over the line, in closed form: with
      // a and b at parameters ta, tb and distances ha, hb from the line, the two legs make
      // equal angles with it at (ta hb + tb ha) / (ha + hb). The length is convex in t, so
      // clamping to [0, t_max] gives the minimum there.
      const Vec3 pa = a - xa;
      const Vec3 pb = b - xb;
      const double ta = pa.dot(d);
      const double tb = pb.dot(d);
      const double ha = (pa - ta * d).norm();
      const double hb = (pb - tb * d).norm();
      const double t_free = ha + hb > 1e-15 ? (ta * hb + tb * ha) / (ha + hb) : std::min(ta, tb);
      const double t_star = std::clamp(t_free, 0.0, t_max);
      const double floor = std::max(best_gain, opt_.taut_min_move_gain_m);
      if (f0 - f(t_star, d) <= floor) return false;
      double t = t_star;
      const bool free_minimum = tautGroupFeasible(c, k, m, t * d, has_clearance);
      if (!free_minimum) {
        // Bisection between the feasible 0 and the infeasible t*.
        double ok = 0.0;
        double bad = t_star;
        for (int it = 0; it < opt_.taut_halvings && !stopped(); ++it) {
          if (f0 - f(bad, d) <= floor || f(ok, d) - f(bad, d) <= opt_.taut_min_move_gain_m) break;
          const double mid = 0.5 * (ok + bad);
          if (tautGroupFeasible(c, k, m, mid * d, has_clearance)) {
            ok = mid;
          } else {
            bad = mid;
          }
        }
        t = ok;
      }
      const double gain = f0 - f(t, d);
      if (t > 0.0 && gain > floor) {
        best_gain = gain;
        best = t * d;
      }
      return free_minimum;
    };
    // The pull first: when its minimum is free, the corner goes there.
    if (tryLine(pull.normalized(), la + lb)) {
      for (std::size_t i = k; i <= m; ++i) c[i] += best;
      return best_gain;
    }
    // (Half way at most: a corner slid onto its neighbour would be lost, not moved.)
    tryLine((a - xa) / la, 0.5 * la);
    tryLine((b - xb) / lb, 0.5 * lb);
    if (has_clearance) {
      for (const Vec3& x : {xa, xb}) {
        if (stopped()) break;
        const double clr = checker_.clearance_m(x);
        if (!(clr < 0.25 * std::min(la, lb))) continue;  // no obstacle near enough to hold it
        const Vec3 n = clearanceGradient(x, clr);
        if (n.norm() < 0.5) continue;
        const Vec3 tangent = pull - pull.dot(n) * n;
        if (tangent.norm() > 1e-9 * pull.norm()) tryLine(tangent.normalized(), la + lb);
        Vec3 e = edgeDirection(x, n, pull, clr);
        if (e.dot(pull) < 0.0) e = -e;
        if (e.dot(pull) > 1e-9 * pull.norm()) tryLine(e, la + lb);
        if (k == m) break;
      }
    }
    if (best_gain > 0.0) {
      for (std::size_t i = k; i <= m; ++i) c[i] += best;
    }
    return best_gain;
  }

  // Where the leg [p, q] comes nearest to the obstacles, when that is inside the leg and well
  // below its ends' clearance: the point where a new corner lets the leg bend around the
  // obstacle (the leg, not its ends, is what holds the corners back). Clearance sampled at 16
  // interior points, then refined by golden section around the lowest.
  std::optional<Vec3> legContact(const Vec3& p, const Vec3& q) {
    const double cp = checker_.clearance_m(p);
    const double cq = checker_.clearance_m(q);
    constexpr int kSamples = 16;
    double best_t = 0.0;
    double best_c = std::numeric_limits<double>::infinity();
    for (int k = 1; k <= kSamples; ++k) {
      const double t = static_cast<double>(k) / (kSamples + 1);
      const double c = checker_.clearance_m(p + t * (q - p));
      if (c < best_c) {
        best_c = c;
        best_t = t;
      }
    }
    double lo = std::max(0.0, best_t - 1.0 / (kSamples + 1));
    double hi = std::min(1.0, best_t + 1.0 / (kSamples + 1));
    for (int it = 0; it < 30; ++it) {
      const double t1 = lo + (hi - lo) / 3.0;
      const double t2 = hi - (hi - lo) / 3.0;
      if (checker_.clearance_m(p + t1 * (q - p)) < checker_.clearance_m(p + t2 * (q - p))) {
        hi = t2;
      } else {
        lo = t1;
      }
    }
    const double t = 0.5 * (lo + hi);
    Vec3 x = p + t * (q - p);
    double c = checker_.clearance_m(x);
    const double from_ends = std::min(t, 1.0 - t) * (q - p).norm();
    if (!(c < 0.5 * std::min(cp, cq)) || t < 1e-3 || t > 1.0 - 1e-3 ||
        from_ends < 20.0 * opt_.taut_clearance_m) {
      return std::nullopt;
    }
    // The new corner is pushed off the obstacle, so that it and its legs can move afterwards.
    const auto y = pushedOff(x, true);
    if (!y || !tautFeasible(p, *y, q, true)) return std::nullopt;
    return y;
  }

  // x pushed off the obstacle to twice the corners' clearance, along `away` when it is not
  // zero, else along the clearance gradient (x itself without a clearance); nullopt when that
  // fails.
  std::optional<Vec3> pushedOff(Vec3 x, bool has_clearance, const Vec3& away = Vec3::Zero()) {
    if (!has_clearance) return x;
    const double want = 2.0 * opt_.taut_clearance_m;
    double c = checker_.clearance_m(x);
    for (int it = 0; it < 8 && c < want; ++it) {
      const Vec3 n = away.norm() > 0.1 ? Vec3(away.normalized())
                                       : clearanceGradient(x, std::max(c, opt_.taut_clearance_m));
      if (n.norm() < 0.5) break;
      x += (want - c) * n;
      c = checker_.clearance_m(x);
    }
    if (!(c > opt_.taut_clearance_m)) return std::nullopt;
    return x;
  }

  // Moves the corners c to c + s (c - prev) for the largest s of 1, 2, 4, ... 32 that keeps
  // shortening, every moved corner keeping the clearance and every leg free; returns the gain.
  double extrapolate(std::vector<Vec3>& c, const std::vector<Vec3>& prev, bool has_clearance) {
    std::vector<Vec3> step(c.size());
    for (std::size_t k = 0; k < c.size(); ++k) step[k] = c[k] - prev[k];
    double length = pathCost_m(c);
    const double start = length;
    std::vector<Vec3> trial(c.size());
    for (double s = 1.0; s <= 32.0 && !stopped(); s *= 2.0) {
      if (heavyTick()) break;
      for (std::size_t k = 0; k < c.size(); ++k) trial[k] = c[k] + s * step[k];
      const double trial_length = pathCost_m(trial);
      if (!(trial_length < length - opt_.taut_min_move_gain_m)) break;
      bool ok = true;
      for (std::size_t k = 1; k + 1 < c.size() && ok; ++k) {
        if (step[k].squaredNorm() == 0.0) continue;
        ok = checker_.isFree(trial[k]) &&
             (!has_clearance || checker_.clearance_m(trial[k]) > opt_.taut_clearance_m);
      }
      for (std::size_t k = 0; k + 1 < c.size() && ok; ++k) {
        if (step[k].squaredNorm() == 0.0 && step[k + 1].squaredNorm() == 0.0) continue;
        ok = segmentFree(trial[k], trial[k + 1]);
      }
      if (!ok) break;
      c = trial;
      length = trial_length;
    }
    return start - length;
  }

  // Pulls the corners of the path taut (see ShortenOptions::taut_corners) and splices the
  // result in when it is shorter and every new piece is free and certified. Returns whether it
  // changed the path.
  bool tautCorners() {
    std::vector<std::size_t> at{0};  // path index of each corner, or kMoved
    for (std::size_t k = 1; k + 1 < path_.size(); ++k) {
      if (len_[k + 1] - len_[k - 1] - (path_[k + 1].p - path_[k - 1].p).norm() > 1e-12) {
        at.push_back(k);
      }
    }
    at.push_back(path_.size() - 1);
    if (at.size() < 3) return false;
    std::vector<Vec3> c;
    for (const auto k : at) c.push_back(path_[k].p);
    const std::vector<std::size_t> original = at;
    std::vector<bool> fresh(c.size(), false);  // put at a contact, not yet moved
    std::size_t lossy_merges_left = c.size();     // bounds the merges that cost length
    constexpr std::size_t kMoved = static_cast<std::size_t>(-1);
    const bool has_clearance = !std::isnan(checker_.clearance_m(path_[0].p));
    const double before = pathCost_m(c);
    const double tol = opt_.taut_convergence_ratio * before;
    bool inserted_last = false;
    double length_at_insertion = std::numeric_limits<double>::infinity();
    for (std::uint32_t round = 0; round < opt_.taut_max_rounds && !stopped(); ++round) {
      double gain = 0.0;
      bool merged = false;
      const std::vector<Vec3> before_round = c;
      for (std::size_t k = 1; k + 1 < c.size() && !stopped(); ++k) {
        // A slight corner whose neighbours see each other goes (any in the first round).
        const double bend = (c[k] - c[k - 1]).norm() + (c[k + 1] - c[k]).norm() -
                            (c[k + 1] - c[k - 1]).norm();
        // (A corner just put at a contact is straight; it stays until it has moved once.)
        // So does one with a leg far shorter than the other, which only couples it to its
        // neighbour (two corners on one edge): dropping a corner always shortens the path.
        const double short_leg =
            std::min((c[k] - c[k - 1]).norm(), (c[k + 1] - c[k]).norm());
        if (!fresh[k] &&
            (round == 0 ? bend < opt_.min_gain_m
                        : (bend < 1e-6 || short_leg < 10.0 * opt_.taut_clearance_m)) &&
            segmentFree(c[k - 1], c[k + 1])) {
          gain += bend;
          c.erase(c.begin() + static_cast<long>(k));
          at.erase(at.begin() + static_cast<long>(k));
          fresh.erase(fresh.begin() + static_cast<long>(k));
          --k;
          continue;
        }
        // Two corners closer than that on one edge, neither of which can go alone: one corner
        // in their stead, at their midpoint pushed off the obstacle to twice the clearance.
        if (!fresh[k] && round > 0 && k + 2 < c.size() &&
            (c[k + 1] - c[k]).norm() < 10.0 * opt_.taut_clearance_m) {
          const double old_length = (c[k] - c[k - 1]).norm() + (c[k + 1] - c[k]).norm() +
                                    (c[k + 2] - c[k + 1]).norm();
          // Pushed along the sum of the two corners' clearance gradients (on the two faces of
          // an edge: its bisector).
          Vec3 away = Vec3::Zero();
          if (has_clearance) {
            away = clearanceGradient(c[k], checker_.clearance_m(c[k])) +
                   clearanceGradient(c[k + 1], checker_.clearance_m(c[k + 1]));
          }
          if (const auto y = pushedOff(0.5 * (c[k] + c[k + 1]), has_clearance, away)) {
            const double new_length = (*y - c[k - 1]).norm() + (c[k + 2] - *y).norm();
            // It may cost a little (the new corner is farther off the edge): corners only
            // merge, so this happens a bounded number of times, and it frees them to move.
            const bool lossy = !(new_length < old_length);
            if ((!lossy || (lossy_merges_left > 0 &&
                            new_length < old_length + 10.0 * opt_.taut_clearance_m)) &&
                tautFeasible(c[k - 1], *y, c[k + 2], has_clearance)) {
              gain += std::max(0.0, old_length - new_length);
              if (lossy) {
                --lossy_merges_left;
                merged = true;
              }
              c[k] = *y;
              at[k] = kMoved;
              c.erase(c.begin() + static_cast<long>(k) + 1);
              at.erase(at.begin() + static_cast<long>(k) + 1);
              fresh.erase(fresh.begin() + static_cast<long>(k) + 1);
              continue;
            }
          }
        }
        if (fresh[k]) {  // its neighbours move first
          fresh[k] = false;
          continue;
        }
        if (heavyTick()) break;
        const double g = tautMove(c, k, k, has_clearance);
        if (g > 0.0) {
          gain += g;
          at[k] = kMoved;
        }
      }
      // Pairs joined by a leg shorter than both outer legs move as one: coordinate moves of
      // either alone are held by the other (the rims of a thin wall).
      for (std::size_t k = 1; k + 2 < c.size() && !stopped(); ++k) {
        const double mid = (c[k + 1] - c[k]).norm();
        if (mid >= (c[k] - c[k - 1]).norm() || mid >= (c[k + 2] - c[k + 1]).norm()) continue;
        if (heavyTick()) break;
        const double g = tautMove(c, k, k + 1, has_clearance);
        if (g > 0.0) {
          gain += g;
          at[k] = kMoved;
          at[k + 1] = kMoved;
        }
      }
      // Coordinate moves converge linearly along a chain of corners (each held by its
      // neighbours): the round's displacement is extrapolated, doubling while it shortens.
      if (c.size() == before_round.size() && gain > tol) gain += extrapolate(c, before_round, has_clearance);
      if (gain > tol || merged) {
        inserted_last = false;
        continue;
      }
      // Converged for these corners: give the legs that graze an obstacle a corner where they
      // touch it, and go on; stop when that adds nothing (or just did, to no avail).
      // Each series of insertions must pay: the corners, converged again, must be shorter than
      // before the last one (on a curved surface a sagging leg always has a contact).
      if (!has_clearance || !opt_.taut_contacts || inserted_last) break;
      const double now = pathCost_m(c);
      if (!(now < length_at_insertion - tol)) break;
      length_at_insertion = now;
      bool inserted = false;
      for (std::size_t k = 0; k + 1 < c.size() && !stopped(); ++k) {
        if (heavyTick()) break;
        if (const auto x = legContact(c[k], c[k + 1])) {
          c.insert(c.begin() + static_cast<long>(k) + 1, *x);
          at.insert(at.begin() + static_cast<long>(k) + 1, kMoved);
          fresh.insert(fresh.begin() + static_cast<long>(k) + 1, true);
          ++k;
          inserted = true;
        }
      }
      if (!inserted) break;
      inserted_last = true;
    }
    if (stopped()) return false;
    const double after = pathCost_m(c);
    if (!(after < before - opt_.taut_min_move_gain_m)) return false;
    // The changed span: from the last unchanged corner before the first change to the first
    // unchanged one after the last (removed corners change the legs around them).
    auto unchangedPair = [&](std::size_t s) {  // slots s and s + 1 and the leg between unchanged
      if (at[s] == kMoved || at[s + 1] == kMoved) return false;
      const auto pos = std::find(original.begin(), original.end(), at[s]);
      return pos + 1 != original.end() && *(pos + 1) == at[s + 1];
    };
    std::size_t lo = 0;
    while (lo + 1 < c.size() && unchangedPair(lo)) ++lo;
    std::size_t hi = c.size() - 1;
    while (hi > lo && unchangedPair(hi - 1)) --hi;
    if (lo >= hi) return false;
    const std::vector<Vec3> span(c.begin() + static_cast<long>(lo),
                                 c.begin() + static_cast<long>(hi) + 1);
    std::optional<std::vector<Vec3>> between = resampled(span);
    if (!between) return false;
    const std::size_t i = at[lo];
    const std::size_t j = at[hi];
    const double old_length = len_[j] - len_[i];
    if (!(pathCost_m(span) < old_length - opt_.taut_min_move_gain_m)) return false;
    // Every leg free (as the moves required) and each of its pieces certified by a clearance
    // walk. Not chainFree, which also asks isSegmentFree of every piece: a planning map's
    // isSegmentFree, a walk on a lower-bound clearance, can refuse a piece of a leg it accepts
    // whole (on env3 it threw away nearly every result); the certified pieces are the proof
    // that counts (and RrtRope certifies the returned path again).
    for (std::size_t q = 0; q + 1 < span.size(); ++q) {
      if (!tautLegFree(span[q], span[q + 1], has_clearance)) return false;
    }
    if (!takeNodes(between->size() + 1)) return false;
    splice(i, j, *between);
    ++stats_.taut_splices;
    return true;
  }

  // Whether the path turns at element k by more than a negligible amount.
  bool turnsAt(std::size_t k) const {
    return len_[k + 1] - len_[k - 1] - (path_[k + 1].p - path_[k - 1].p).norm() > 1e-5;
  }

  // Rigid lateral shifts of each wrap (a run of turning elements): the run is moved by s along
  // the normal of the plane of its two legs, re-shortened on its own between the legs' far ends,
  // and kept when the result is shorter. A rope pulled over a rounded edge settles wherever the
  // first path crossed it; shortcuts and corner cuts only tighten it there, and sliding single
  // corners cannot move a wrap made of many. See ShortenOptions::shift_wraps_m.
  void shiftWraps() {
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

  // Nodes this shortener has taken from the budget.
  [[nodiscard]] std::uint64_t nodesTaken() const { return taken_; }

  // The interior points of `pts` with every segment split into pieces of at most delta;
  // nullopt (the shortening stops) when they would not fit the node budget.
  std::optional<std::vector<Vec3>> resampled(const std::vector<Vec3>& pts) {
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
    turns_dirty_ = true;
    path_.erase(path_.begin() + static_cast<long>(i) + 1, path_.begin() + static_cast<long>(j));
    path_.insert(path_.begin() + static_cast<long>(i) + 1, fresh.begin(), fresh.end());
    recomputeLengths(i + 1);
    // A splice moves the whole tail of the path: on a path of many nodes (a tiny delta) it is
    // far heavier than a unit of the poll's stride, so the condition is evaluated after each.
    (void)budget_.poll.stopNow();
  }

  const CollisionChecker& checker_;
  Forest* forest_;
  const ShortenOptions& opt_;
  ShortenStats& stats_;
  Budget& budget_;
  std::uint64_t taken_ = 0;
  std::vector<Elem> path_;
  std::vector<double> len_;
  std::unordered_set<std::uint64_t> blocked_;
  std::vector<Witness> witnesses_;
  std::size_t next_witness_ = 0;
  std::size_t last_hit_ = 0;  // the witness tried first (witnessBlocks)
  bool witness_refused_ = false;  // the last witnessBlocks was true
  std::vector<std::size_t> turns_;  // the turning elements, ascending (cornersBlock)
  std::vector<Vec3> hints_;         // the last exact refusals (rememberBlock), a ring
  std::size_t next_hint_ = 0;
  bool turns_dirty_ = true;         // path_ changed since turns_ was built
  std::vector<Vec3> between_;
  std::uint32_t uid_ = 0;
  double reference_length_m_;
};

}  // namespace

namespace {

std::vector<Vec3> shortenWith(const CollisionChecker& checker, Forest* forest,
                              const std::vector<Vec3>* path, const ShortenOptions& options,
                              const TerminationCondition& termination, ShortenStats* stats) {
  options.validate();
  ShortenStats local;
  ShortenStats& s = stats != nullptr ? *stats : local;
  TerminationPoll poll(termination);
  Budget budget{poll, options.max_new_nodes};
  Shortener shortener(checker, forest, options, s, budget);
  if (forest != nullptr) {
    shortener.initFromForest();
  } else {
    shortener.initFromPath(*path);
  }
  std::vector<Vec3> out = shortener.run();
  s.stopped = poll.fired();
  s.node_limit_reached = budget.node_limit_reached;
  return out;
}

}  // namespace

std::vector<Vec3> shortenTrees(const CollisionChecker& checker, Forest& forest,
                               const ShortenOptions& options, ShortenStats* stats) {
  return shortenWith(checker, &forest, nullptr, options, TerminationCondition::never(), stats);
}

std::vector<Vec3> shortenTrees(const CollisionChecker& checker, Forest& forest,
                               const ShortenOptions& options,
                               const TerminationCondition& termination, ShortenStats* stats) {
  return shortenWith(checker, &forest, nullptr, options, termination, stats);
}

std::vector<Vec3> shortenPath(const CollisionChecker& checker, const std::vector<Vec3>& path,
                              const ShortenOptions& options, ShortenStats* stats) {
  return shortenPath(checker, path, options, TerminationCondition::never(), stats);
}

std::vector<Vec3> shortenPath(const CollisionChecker& checker, const std::vector<Vec3>& path,
                              const ShortenOptions& options,
                              const TerminationCondition& termination, ShortenStats* stats) {
  options.validate();
  if (path.size() < 3) return path;
  return shortenWith(checker, nullptr, &path, options, termination, stats);
}

}  // namespace rope::planner
