#pragma once
/// @file
/// The path shorteners the paper compares with rope shortening (Fig. 7): partial shortcut,
/// random node pruning and elastic strips, as free functions on a path, and the planners that
/// run each after RRT-Connect.
///
/// Every shortener checks every segment it introduces with isSegmentFree and never returns a
/// path longer than its input; the endpoints are kept. Their stats (PlannerStats, optional):
/// `shortcuts` counts accepted changes (a shortcut, a pruned node, a moved waypoint) and
/// `shorten_passes` the attempts (or elastic iterations) made; both are added to.
///
/// Each has an overload taking a TerminationCondition, polled per attempt (or iteration) and
/// inside its checks, evaluated at iteration 0: when it fires the shortener returns the
/// shortest free path it has (never longer than its input).

#include "rope/planner/planner.h"
#include "rope/planner/rng.h"
#include "rope/planner/rrt_connect.h"

#include <cstdint>
#include <string>
#include <vector>

namespace rope::planner {

/// Options of partialShortcut.
struct PartialShortcutOptions {
  std::uint64_t attempts = 500;  ///< random shortcut attempts, > 0
  /// @throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// Partial shortcut (Geraerts & Overmars 2007): each attempt picks two random points on the path
/// (uniform in arc length) and one random coordinate axis, and replaces, between the two points,
/// only that coordinate by its linear interpolation along the arc length (the other coordinates
/// keep their values). The change is kept when every new segment is free and the piece is
/// shorter. The two points become waypoints.
/// @pre path has at least 2 waypoints, each free, every segment free.
/// @par External documentation
/// R. Geraerts, M. H. Overmars, "Creating high-quality paths for motion planning", IJRR 26(8),
/// 2007.
[[nodiscard]] std::vector<Vec3> partialShortcut(const CollisionChecker& checker,
                                                std::vector<Vec3> path,
                                                const PartialShortcutOptions& options,
                                                SplitMix64& rng, PlannerStats* stats = nullptr);
/// partialShortcut honouring `termination`.
[[nodiscard]] std::vector<Vec3> partialShortcut(
    const CollisionChecker& checker, std::vector<Vec3> path, const PartialShortcutOptions& options,
    SplitMix64& rng, const TerminationCondition& termination, PlannerStats* stats = nullptr);

/// Options of randomNodePruning.
struct NodePruningOptions {
  std::uint64_t attempts = 200;  ///< random pruning attempts, > 0
  bool final_sweep = true;       ///< then one deterministic pass over every waypoint in order
  /// @throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// Random node pruning (as used on RRT* paths): each attempt picks a random interior waypoint
/// and removes it when the segment joining its neighbours is free (by the triangle inequality
/// never longer). The final sweep walks the waypoints from the start and removes each one whose
/// neighbours see each other.
/// @pre as for partialShortcut.
[[nodiscard]] std::vector<Vec3> randomNodePruning(const CollisionChecker& checker,
                                                  std::vector<Vec3> path,
                                                  const NodePruningOptions& options,
                                                  SplitMix64& rng, PlannerStats* stats = nullptr);
/// randomNodePruning honouring `termination`.
[[nodiscard]] std::vector<Vec3> randomNodePruning(
    const CollisionChecker& checker, std::vector<Vec3> path, const NodePruningOptions& options,
    SplitMix64& rng, const TerminationCondition& termination, PlannerStats* stats = nullptr);

/// Options of elasticStrips.
struct ElasticStripsOptions {
  double delta_m = 0.2;                ///< waypoint spacing after resampling, > 0
  std::uint64_t iterations = 300;      ///< maximum iterations, > 0
  double contraction_gain = 0.5;       ///< share of the way to the neighbours' midpoint, (0, 1]
  double repulsion_gain = 0.5;         ///< >= 0; times (clearance_threshold_m - clearance)
  double clearance_threshold_m = 0.3;  ///< repulsion acts below this clearance, >= 0
  double gradient_step_m = 0.01;       ///< finite-difference step of the clearance gradient, > 0
  double min_drop_m = 1e-4;            ///< stop once an iteration shortens the path less, >= 0
  /// Cap on the resampled strip's waypoints (>= 2): a longer strip leaves the path unchanged
  /// (stats->node_limit_reached), so a tiny delta_m is a clean refusal, not an allocation.
  std::uint64_t max_waypoints = 1'000'000;
  /// @throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// Elastic strips (Brock & Khatib 2002) as a path smoother: the path is resampled every delta_m
/// (its corners kept), then each iteration visits the interior waypoints in order and moves each
/// by an internal contraction force towards the midpoint of its neighbours plus, where the
/// checker offers clearance_m and it is below clearance_threshold_m, an external repulsion along
/// the clearance gradient (central differences). A move is kept only when both adjacent
/// segments stay free. It stops after `iterations` or once the cost drops by less than
/// min_drop_m in an iteration; the shortest iterate is kept, and its collinear waypoints are
/// removed (each merged segment checked).
/// @pre as for partialShortcut.
/// @par External documentation
/// O. Brock, O. Khatib, "Elastic strips: a framework for motion generation in human
/// environments", IJRR 21(12), 2002.
[[nodiscard]] std::vector<Vec3> elasticStrips(const CollisionChecker& checker,
                                              std::vector<Vec3> path,
                                              const ElasticStripsOptions& options,
                                              PlannerStats* stats = nullptr);
/// elasticStrips honouring `termination` (an interrupted iteration is discarded).
[[nodiscard]] std::vector<Vec3> elasticStrips(const CollisionChecker& checker,
                                              std::vector<Vec3> path,
                                              const ElasticStripsOptions& options,
                                              const TerminationCondition& termination,
                                              PlannerStats* stats = nullptr);

/// Which shortener follows RRT-Connect.
enum class PathShortener {
  kPartialShortcut,  ///< "rrt-connect-partial-shortcut"
  kNodePruning,      ///< "rrt-connect-node-pruning"
  kElasticStrips,    ///< "rrt-connect-elastic-strips"
};

/// Options of ShortenedRrtConnect.
struct ShortenedRrtConnectOptions {
  PathShortener shortener = PathShortener::kPartialShortcut;
  double delta_m = 0.6;    ///< intermediate-node spacing of the search (as RRT-Rope's), > 0
  std::uint64_t seed = 1;  ///< seeds the search and the shortener (re-seeded every solve)
  bool certify = true;     ///< re-check the returned path (certify.h)
  std::uint64_t max_tree_nodes = 1'000'000;  ///< RrtConnectOptions::max_tree_nodes
  PartialShortcutOptions partial_shortcut;
  NodePruningOptions node_pruning;
  ElasticStripsOptions elastic_strips;
  /// @throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// RRT-Connect without epsilon (RRT-Rope's search, growRrtConnect) followed by one of the
/// shorteners above on the raw path. Stats as RrtRope's: find_s the search, shorten_s the
/// shortening and certification, shortcuts / shorten_passes from the shortener.
class ShortenedRrtConnect final : public Planner {
 public:
  /// @throws std::invalid_argument on bad options.
  explicit ShortenedRrtConnect(ShortenedRrtConnectOptions options, std::string name = "");
  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] PlanResult solve(const CollisionChecker& checker, const Vec3& start,
                                 const Vec3& goal,
                                 const TerminationCondition& termination) override;

 private:
  ShortenedRrtConnectOptions options_;
  std::string name_;
  SplitMix64 rng_;
};

/// The registry name of a shortener's planner ("rrt-connect-partial-shortcut", ...).
[[nodiscard]] std::string toString(PathShortener shortener);

}  // namespace rope::planner
