#pragma once
// Private: the rope shortener behind rope_shortener.h, one class whose passes live in files of
// their own:
//   shortener_passes.cc   the rounds and the rope passes of Algorithms 1-2
//   shortener_blocked.cc  blocked-segment probes, witnesses and the blocked-pair memory
//   shortener_corners.cc  corner refinement and sliding
//   shortener_taut.cc     taut corners
//   shortener_wraps.cc    wrap shifts, resampling and splicing (with the trees' rewiring)

#include "pieces.h"
#include "rope/planner/rope_shortener.h"

#include <cstdint>
#include <optional>
#include <unordered_set>
#include <vector>

namespace rope::planner::detail {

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
  std::int8_t tree;   // kNoTree, 0 (A) or 1 (B)
  std::int32_t idx;   // node index in its tree
  std::uint32_t uid;  // unique per path element ever created, for the blocked-pair memory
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
      : checker_(checker),
        forest_(forest),
        opt_(options),
        stats_(stats),
        budget_(budget),
        reference_length_m_(reference_length_m) {}

  // The path to shorten: the forest's (its elements are tree nodes, rewired by the splices), or
  // a given one.
  void initFromForest();
  void initFromPath(const std::vector<Vec3>& path);
  // Shortens the path (rounds of passes and refinement, then taut corners and wrap shifts as
  // the options ask); recomputes the forest's costs.
  std::vector<Vec3> run();

 private:
  // A ball of blocked space (CollisionChecker::blockedBall) by its centre and squared radius
  // (ShortenOptions::witnesses).
  struct Witness {
    Vec3 p;
    double radius2_m2;
  };

  // The corners being pulled taut (tautCorners): their positions, where each came from in
  // path_ (kMoved once it has moved), and which were just put at a contact.
  struct TautCorners {
    static constexpr std::size_t kMoved = static_cast<std::size_t>(-1);
    std::vector<std::size_t> at;        // path index of each corner, or kMoved
    std::vector<Vec3> c;                // the corners, the path's ends included
    std::vector<std::size_t> original;  // `at` before any change
    std::vector<bool> fresh;            // put at a contact, not yet moved
    // When each corner last changed (moved, put, or a neighbour dropped), and when its single and
    // pair moves (with the corner after it) last found nothing, on one clock: a move is tried
    // again only once a corner it depends on has changed since (a tight corner costs nothing).
    std::vector<std::uint64_t> changed_at, single_tried_at, pair_tried_at;
    std::uint64_t clock = 1;
    std::size_t lossy_merges_left = 0;  // bounds the merges that cost length
    bool has_clearance = false;         // the checker offers clearance_m
    void touch(std::size_t k) {
      if (k < c.size()) changed_at[k] = ++clock;
    }
    void erase(std::size_t k);                                 // drops corner k
    void insert(std::size_t k, const Vec3& x, bool is_fresh);  // puts x before slot k
    [[nodiscard]] bool singleStale(std::size_t k) const;       // nothing it depends on changed
    [[nodiscard]] bool pairStale(std::size_t k) const;
  };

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
  // Nodes this shortener has taken from the budget.
  [[nodiscard]] std::uint64_t nodesTaken() const { return taken_; }
  // Whether the path turns at element k by more than a negligible amount.
  [[nodiscard]] bool turnsAt(std::size_t k) const {
    return len_[k + 1] - len_[k - 1] - (path_[k + 1].p - path_[k - 1].p).norm() > 1e-5;
  }
  static std::uint64_t key(const Elem& a, const Elem& b) {
    return (static_cast<std::uint64_t>(a.uid) << 32) | b.uid;
  }
  // Whether [a, b] (ab = b - a, len2 = |ab|^2) passes strictly within w's radius of it. The
  // nearest point of the segment is a, b, or the foot of the perpendicular, whose squared
  // distance is |d x ab|^2 / |ab|^2 (no cancellation, unlike |d|^2 - s^2 / |ab|^2).
  static bool blocks(const Witness& w, const Vec3& a, const Vec3& b, const Vec3& ab, double len2) {
    const Vec3 d = w.p - a;
    const double s = d.dot(ab);
    if (s <= 0.0 || !(len2 > 0.0)) return d.squaredNorm() < w.radius2_m2;
    if (s >= len2) return (w.p - b).squaredNorm() < w.radius2_m2;
    return d.cross(ab).squaredNorm() < w.radius2_m2 * len2;
  }

  // shortener_passes.cc
  void recomputeLengths(std::size_t from);
  bool ropePass();

  // shortener_blocked.cc
  bool probedBlocked(const Vec3& a, const Vec3& b, std::size_t i = kNoSpan,
                     std::size_t j = kNoSpan);
  void rememberBlock(const Vec3& q);
  bool hintsBlock(const Vec3& a, const Vec3& b);
  bool probeBlocked(const Vec3& q);
  bool cornersBlock(const Vec3& a, const Vec3& b, std::size_t i, std::size_t j);
  void rememberWitness(const Vec3& q);
  bool witnessBlocks(const Vec3& a, const Vec3& b);
  bool segmentFree(const Vec3& a, const Vec3& b);
  bool piecesCertified(const Vec3& from, const std::vector<Vec3>& via, const Vec3& to);
  bool shortcutFree(std::size_t i, std::size_t j, std::vector<Vec3>& between);
  bool chainFree(const Vec3& from, const std::vector<Vec3>& via, const Vec3& to);

  // shortener_corners.cc
  bool refineCorners();
  bool slideCorner(std::size_t k, const Vec3& prev, const Vec3& cur, const Vec3& next, double s);

  // shortener_taut.cc
  bool tautFeasible(const Vec3& a, const Vec3& y, const Vec3& b, bool has_clearance);
  bool tautLegFree(const Vec3& p, const Vec3& q, bool has_clearance);
  Vec3 clearanceGradient(const Vec3& x, double clr);
  bool tautGroupFeasible(const std::vector<Vec3>& c, std::size_t k, std::size_t m, const Vec3& v,
                         bool has_clearance);
  Vec3 edgeDirection(const Vec3& x, const Vec3& n, const Vec3& along, double clr);
  std::optional<Vec3> pulledEdge(const Vec3& x, const Vec3& n, const Vec3& pull, double clr);
  double tautMove(std::vector<Vec3>& c, std::size_t k, std::size_t m, bool has_clearance);
  std::optional<Vec3> legContact(const Vec3& p, const Vec3& q);
  bool tautReseat(std::vector<Vec3>& c, std::size_t k, double& gain);
  std::optional<Vec3> legGraze(const Vec3& x, const Vec3& end, double* lowest_s = nullptr);
  std::optional<Vec3> pushedOff(Vec3 x, bool has_clearance, const Vec3& away = Vec3::Zero());
  double extrapolate(std::vector<Vec3>& c, const std::vector<Vec3>& prev, bool has_clearance);
  bool tautCorners();
  bool tautCollect(TautCorners& t);
  void tautRound(TautCorners& t, std::uint32_t round, double& gain, bool& merged);
  bool tautDrop(TautCorners& t, std::size_t k, std::uint32_t round, double& gain);
  bool tautMerge(TautCorners& t, std::size_t k, std::uint32_t round, double& gain, bool& merged);
  void tautPairs(TautCorners& t, double& gain);
  bool tautInsertContacts(TautCorners& t);
  bool tautSplice(const TautCorners& t, double before);

  // shortener_wraps.cc
  void shiftWraps();
  std::optional<std::vector<Vec3>> resampled(const std::vector<Vec3>& pts);
  void splice(std::size_t i, std::size_t j, const std::vector<Vec3>& between);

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
  std::size_t last_hit_ = 0;        // the witness tried first (witnessBlocks)
  bool witness_refused_ = false;    // the last witnessBlocks was true
  std::vector<std::size_t> turns_;  // the turning elements, ascending (cornersBlock)
  std::vector<Vec3> hints_;         // the last exact refusals (rememberBlock), a ring
  std::size_t next_hint_ = 0;
  bool turns_dirty_ = true;  // path_ changed since turns_ was built
  std::vector<Vec3> between_;
  std::uint32_t uid_ = 0;
  double reference_length_m_;
};

}  // namespace rope::planner::detail
