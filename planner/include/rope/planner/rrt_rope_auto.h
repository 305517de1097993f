#pragma once
/// @file
/// RRT-Rope with delta chosen at plan time ("delta: auto"): from a model
/// fitted offline (DeltaModel), or by a short search over a few candidate deltas, one RRT-Rope
/// query each on the same checker with the same seed, keeping the path that minimises the
/// query's g_t (Petit & Lussier Desbiens, SMC 2021, eq. 7:
/// g_t = c / v + t, c the path cost, v the UAV speed, t the processing time).
///
/// Which t. Once the candidates have run, the query has spent the time of all of them whichever
/// path it keeps, so its real g_t = c_k / v + sum_i t_i is least for the shortest path: the
/// default selection (kShortest) keeps the shortest certified path (ties within a micrometre:
/// the earlier candidate), and does not depend on the clock, so a query is deterministic by
/// seed unless the termination condition fires. kOwnTime instead minimises each candidate's own g_t,
/// c_i / v + t_i (what delta i would have given as a fixed delta, the figure a model fitted
/// offline would minimise); it weighs measured wall-clock times, so near ties may go either way
/// from run to run. Every candidate's figures are kept (DeltaSelection) either way.

#include "rope/planner/planner.h"
#include "rope/planner/rrt_rope.h"

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace rope::planner {

/// How RrtRopeAuto picks among its candidates' paths.
enum class DeltaScore {
  kShortest,  ///< least c_k (= least real g_t of the query, every candidate's t being spent)
  kOwnTime,   ///< least c_i / v + t_i, t_i the candidate's own wall-clock time
};

/// delta* fitted offline: the delta that minimised the mean g_t of the
/// experiment's seeds, for queries of a given start-goal distance flown at a given speed
/// (rope_paper writes one, `delta_model.json`, from its delta experiment; the committed
/// `worlds/delta_model.json` is read by sim/delta_model.h).
struct DeltaModel {
  struct Point {
    double distance_m = 0.0;  ///< the query's start-goal distance, > 0
    double speed_mps = 0.0;   ///< v of g_t, > 0
    double delta_m = 0.0;     ///< delta* there
  };
  std::vector<Point> points;  ///< empty: no model
  [[nodiscard]] bool empty() const { return points.empty(); }
  /// delta* for a query: at each distance of the model, delta* interpolated linearly in
  /// log(speed) between the two nearest speeds (held beyond the first and last); then
  /// linearly in distance between the two nearest distances (held beyond them).
  /// Deterministic; needs a valid, non-empty model.
  [[nodiscard]] double deltaFor(double distance_m, double speed_mps) const;
  /// @throws std::invalid_argument naming the point and field: a value not finite or <= 0, a
  ///         delta outside RRT-Rope's range, two points at one (distance, speed).
  void validate() const;
};

/// Options of RrtRopeAuto.
struct RrtRopeAutoOptions {
  /// The candidate deltas, run in this order, > 0 each, 1 to 32 of them, no repeats; the usual
  /// 0.6 m first, so that a deadline during the search leaves the plain rrt-rope answer.
  std::vector<double> candidates_m = {0.6, 0.3, 0.9, 1.2, 1.5};
  double speed_mps = 2.0;  ///< v of g_t, > 0 (the speed the path is flown at)
  DeltaScore score = DeltaScore::kShortest;
  /// Not empty: no search; each query runs RRT-Rope once, at model.deltaFor(|goal - start|,
  /// speed_mps) (candidates_m unused), and its g_t is that delta's own.
  DeltaModel model{};
  /// Every candidate's RRT-Rope options; delta_m and epsilon_m are set to the candidate's
  /// delta, the seed is the same for every candidate.
  RrtRopeOptions rope;
  /// @throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// One candidate of a query.
struct DeltaCandidate {
  double delta_m = 0.0;
  bool ran = false;  ///< false: the termination condition fired before its turn
  PlannerStatus status = PlannerStatus::kTimeout;
  double cost_m = std::numeric_limits<double>::infinity();  ///< +inf unless kExact
  double time_s = 0.0;                                   ///< wall-clock time of its RRT-Rope query
  double g_s = std::numeric_limits<double>::infinity();  ///< cost_m / v + time_s
};

/// What the search over deltas did in one query.
struct DeltaSelection {
  std::vector<DeltaCandidate> candidates;  ///< in the order run
  int chosen = -1;                         ///< index into candidates; -1: no certified path
  double chosen_delta_m = 0.0;             ///< 0 when chosen < 0
  bool by_model = false;   ///< the delta came from RrtRopeAutoOptions::model (one candidate)
  double speed_mps = 0.0;  ///< v used for g
  double total_s = 0.0;    ///< wall-clock time of the whole query, every candidate included
  /// The query's real g_t: the chosen cost / v + total_s (+inf without a path).
  double g_s = std::numeric_limits<double>::infinity();
};

/// RRT-Rope at each candidate delta, the best path kept (see the file comment for "best").
///
/// The termination condition bounds the whole query, every candidate included: its iteration
/// count runs on from one candidate to the next, a wall-clock limit counts from its creation,
/// and once it fires the remaining candidates are not run (the best certified path so far is
/// returned, kExact, or the last candidate's status when there is none). Stats: those of the
/// chosen candidate's query (path, cost, nodes, waypoints), except iterations, samples, the
/// check counts, find_s and shorten_s, which add up every candidate's, so that find_s +
/// shorten_s is the query's planning time; cost_over_time holds the best cost after each
/// candidate that improved it.
class RrtRopeAuto final : public Planner {
 public:
  /// @throws std::invalid_argument on bad options.
  explicit RrtRopeAuto(RrtRopeAutoOptions options, std::string name = "rrt-rope-auto");
  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] PlanResult solve(const CollisionChecker& checker, const Vec3& start,
                                 const Vec3& goal,
                                 const TerminationCondition& termination) override;

  /// A later candidate replaces the best only when it is better by more than this (metres of
  /// cost with kShortest; with kOwnTime, the same in seconds of g): paths equal but for rounding
  /// (the straight line at every delta) keep the earlier candidate.
  static constexpr double kTie_m = 1e-6;

  /// The candidates of the last solve() (empty before the first).
  [[nodiscard]] const DeltaSelection& lastSelection() const { return selection_; }
  /// The chosen candidate's planner after the last solve() (its trees and first path, for the
  /// renders); nullptr when none was chosen.
  [[nodiscard]] const RrtRope* lastChosen() const { return chosen_.get(); }

 private:
  RrtRopeAutoOptions options_;
  std::string name_;
  DeltaSelection selection_;
  std::unique_ptr<RrtRope> chosen_;
};

}  // namespace rope::planner
