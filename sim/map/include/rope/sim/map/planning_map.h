#pragma once
/// @file
/// The planner's view of an OctoMap: obstacles and (by default) unknown space enlarged by the UAV
/// radius plus a safety margin, as the paper's section II-A prescribes ("the obstacles in the
/// environment are enlarged offline by the drone radius and a safety factor"), so that the UAV can
/// be planned as a point.

#include "rope/planner/collision_checker.h"
#include "rope/sim/core/limits.h"

#include <octomap/OcTreeKey.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

namespace octomap {
class OcTree;
}

namespace rope::sim {

/// Options of the PlanningMap.
struct PlanningMapOptions {
  double radius_m = 0.4;           ///< UAV radius
  double margin_m = 0.2;           ///< safety margin added to the radius
  bool unknown_is_blocked = true;  ///< unknown space counts as an obstacle
  /// Distances are computed exactly up to this cap (metres; rounded up to (n + 1/2) voxels) and
  /// stored as the cap beyond it, which is still a lower bound. A segment check in open space
  /// steps by at most the cap minus radius + margin; the update of a changed block reaches this
  /// far around it. 0: radius + margin + kAutoCapExtra_m.
  double max_distance_m = 0.0;
  static constexpr double kAutoCapExtra_m = 1.4;
  /// Most 16^3-voxel blocks the tree's known space may name when the map is built (each costs
  /// up to 16.5 KB and its share of the distance transform): a map beyond it is refused with an
  /// InputError naming the limit, before anything is allocated for it. The default,
  /// limits::kMaxPlanningMapBlocks, holds 2.1e6 m3 of known space at 0.2 m.
  std::size_t max_known_blocks = limits::kMaxPlanningMapBlocks;

  /// The cap asked for: max_distance_m, or its automatic value.
  [[nodiscard]] double distanceCap_m() const;

  /// @throws InputError (field "planning_map.<name>") on a negative or non-finite radius or margin,
  ///         or a cap that is negative, not finite, or not 0 and not above radius + margin.
  void validate(const std::string& where = {}) const;
};

/// A planner::CollisionChecker over an OcTree, kept in a sparse grid of 16^3-voxel blocks aligned
/// with the OcTree's keys (the Mapper's change record uses the same blocks). Only blocks holding
/// known space that is not blocked (with unknown_is_blocked: known-free voxels; otherwise: voxels
/// near occupied ones) store distances; every other block is implicitly all blocked (distance 0)
/// or all beyond the cap, so memory follows the known volume, not the bounding box. For every
/// cell centre the grid holds min(exact distance to the nearest blocked voxel box, cap): an exact
/// Euclidean distance transform (Felzenszwalb and Huttenlocher, "Distance transforms of sampled
/// functions", 2012, with a half-cell offset) over each 32^3-voxel cluster of blocks padded by the
/// cap, which is exact within the cap because no box nearer than the cap lies outside the padding.
/// update() re-reads only the blocks the caller names (the Mapper's record of updated blocks),
/// and recomputes only the clusters within the cap of a block whose blocked voxels changed: the
/// stored values are a function of the tree alone, so an updated map answers bit for bit as one
/// built from scratch on the same tree.
///
/// From the grid, obstacleDistance_m(p) is a lower bound on the distance from p to the nearest
/// blocked voxel box: the larger of the centre's distance minus |p - centre| and a corrected
/// trilinear interpolation of the 8 surrounding centres (planning_map.cc proves both; both hold
/// for the capped values, which are themselves lower bounds). The second is smooth across voxel
/// borders and, near a convex obstacle at distance D below the cap, within
/// 3 h^2 / (8 (D - sqrt(3) h)) of the truth (h the resolution; at most 6 cm at h = 0.2 m, D = 0.6 m),
/// where the first loses up to a half-diagonal at every voxel border. Below the cap minus
/// 3 sqrt(3) h / 2 the bound is the one of the uncapped transform. clearance_m(p), as
/// CollisionChecker asks, is that bound minus radius + margin (the distance to the inflated
/// obstacles); a point is free when its clearance exceeds 5% of the resolution (1 cm at 0.2 m).
/// isSegmentFree() steps along the segment by the clearance and asks the same of every step, so
/// it is conservative (it never reports free a segment with a point within radius + margin of a
/// blocked voxel box, and every point of a free segment keeps half that excess), it takes few
/// steps in open space, and a segment grazing the inflated obstacles ends after at most
/// length / (0.05 h) steps. Outside bounds() (the tree's bounding box at the last update) nothing
/// is free; with unknown_is_blocked, the space just outside the bounds counts as blocked too.
///
/// The margin should cover the map's discretisation (a wall lies anywhere inside its occupied
/// voxels): take margin_m >= sqrt(3) * resolution. Between updates every const method is safe to
/// call from many threads; update() and setInflation() must not run during a query (a planner
/// query holds the map immutable). Construction and update() run in parallel (TBB) and give the
/// same map whatever the thread count. Not copyable.
class PlanningMap final : public planner::CollisionChecker {
 public:
  /// Edge of a block in voxels; blocks are aligned on keys that are multiples of it.
  static constexpr int kBlockVoxels = 16;

  /// Reads every known voxel of the tree (the tree may be destroyed afterwards).
  /// @throws InputError on bad options or an empty tree.
  PlanningMap(const octomap::OcTree& tree, PlanningMapOptions options);
  ~PlanningMap() override;
  PlanningMap(const PlanningMap&) = delete;
  PlanningMap& operator=(const PlanningMap&) = delete;

  /// Reads a binary OctoMap (.bt).
  /// @throws InputError (naming the file) when it is missing, unreadable, not a binary OcTree or
  ///         empty, or on bad options.
  static std::unique_ptr<PlanningMap> load(const std::string& bt_path, PlanningMapOptions options);

  /// Brings the map up to date with `tree`, which must be the tree the map was built from (same
  /// resolution) after updates of voxels lying only in the named blocks (any key inside each
  /// block; Mapper::blocksUpdatedSince gives them). Leaves that octomap pruned or expanded without
  /// a change of state need not be named. Cost: reading the named blocks, plus the transform of
  /// the clusters within the cap of those whose blocked voxels changed.
  /// @throws InputError when the tree's resolution differs from the map's.
  void update(const octomap::OcTree& tree, const std::vector<octomap::OcTreeKey>& blocks);

  /// Changes the radius and margin (the distances do not depend on them).
  /// @throws InputError as PlanningMapOptions::validate, with this map's unknown_is_blocked and cap.
  void setInflation(double radius_m, double margin_m);

  [[nodiscard]] planner::Bounds bounds() const override;
  [[nodiscard]] bool isFree(const planner::Vec3& p) const override;
  [[nodiscard]] bool isSegmentFree(const planner::Vec3& a, const planner::Vec3& b) const override;
  /// isSegmentFree's walk; a refused segment is located where the walk stopped, or up to 5 voxels
  /// further along it at the point deepest in the inflated obstacles (largest blockedRadius_m).
  [[nodiscard]] SegmentVerdict checkSegment(const planner::Vec3& a,
                                            const planner::Vec3& b) const override;
  /// From an upper bound on the distance to the blocked voxels (the cell's stored distance,
  /// undone of its rounding, plus p's offset from the cell's centre): radius + margin less
  /// that bound, where positive; 0 in capped cells and outside bounds().
  /// The interpolation is skipped when the cone bound already exceeds enough_m.
  [[nodiscard]] double clearanceAtLeast_m(const planner::Vec3& p, double enough_m) const override;
  [[nodiscard]] double blockedRadius_m(const planner::Vec3& p) const override;
  /// The ball of p's cell centre: p's offset from the centre is what blockedRadius_m(p) gives up,
  /// so that ball holds p's (when p has one) and is larger by the offset.
  [[nodiscard]] BlockedBall blockedBall(const planner::Vec3& p) const override;
  /// Lower bound (metres) on the distance from p to the inflated obstacles: obstacleDistance_m(p)
  /// minus radius + margin; at most 0 where p is blocked (and outside bounds()).
  [[nodiscard]] double clearance_m(const planner::Vec3& p) const override;
  /// Lower bound (metres) on the distance from p to the nearest blocked voxel box, before
  /// inflation, at most the cap (max_distance_m()); 0 outside bounds().
  [[nodiscard]] double obstacleDistance_m(const planner::Vec3& p) const;

  [[nodiscard]] double resolution_m() const { return resolution_m_; }
  [[nodiscard]] const PlanningMapOptions& options() const { return options_; }
  /// The cap actually used: options().max_distance_m rounded up to (n + 1/2) voxels (and a float
  /// rounding below it).
  [[nodiscard]] double max_distance_m() const { return cap_m_; }
  /// Whether the cell containing p was rasterised as blocked (occupied, or unknown when unknown is
  /// blocked). @pre bounds().contains(p).
  [[nodiscard]] bool cellBlocked(const planner::Vec3& p) const;

  /// The stored distance (metres, capped, 0 where blocked) at the centre of the voxel of `key`,
  /// anywhere in the key space (what the unit tests compare).
  [[nodiscard]] float cellDistance_m(const octomap::OcTreeKey& key) const;

  /// What the map holds.
  struct Stats {
    std::size_t known_blocks = 0;     ///< blocks with a stored voxel state
    std::size_t distance_blocks = 0;  ///< blocks with stored distances
    std::size_t bytes = 0;            ///< heap memory of the grid
    std::size_t blocks_read = 0;      ///< by the last build or update
    std::size_t blocks_changed = 0;   ///< of those, blocks whose blocked voxels changed
    std::size_t clusters_computed =
        0;  ///< 32^3-voxel clusters it recomputed (or found all blocked)
  };
  [[nodiscard]] const Stats& stats() const { return stats_; }

 private:
  struct Mask;
  /// A block's stored distances, one float per voxel (localIndex order), followed by isFree's
  /// verdict on each voxel's cell, 2 bits a cell packed into the tail's bytes (see
  /// storeVerdicts): isFree reads those 1 KiB instead of the 16 KiB of floats where the verdict
  /// does not need the cell's position.
  static constexpr int kVerdictFloats = kBlockVoxels * kBlockVoxels * kBlockVoxels / 16;
  using Distances = std::array<float, kBlockVoxels * kBlockVoxels * kBlockVoxels + kVerdictFloats>;

  /// Table slot of a block (block coordinates: key / kBlockVoxels), or -1 outside the table.
  [[nodiscard]] std::ptrdiff_t slot(const Eigen::Vector3i& block) const;
  /// The stored block holding the cell whose key is `key` (inside the table), and the cell's
  /// index in it.
  [[nodiscard]] const float* blockAtKey(const Eigen::Vector3i& key) const;
  [[nodiscard]] static int indexInBlock(const Eigen::Vector3i& key);
  /// Stored distance at the cell whose key is `key`.
  [[nodiscard]] float distanceAtKey(const Eigen::Vector3i& key) const;
  /// Grid cell of p's coordinates g ((p - grid_min_m_) / resolution, >= 0 inside bounds()),
  /// clamped to the bounds' cells; as a key.
  [[nodiscard]] Eigen::Vector3i cellKey(const planner::Vec3& g, Eigen::Vector3i* cell) const;
  /// obstacleDistance_m for a finite p inside bounds(), or any smaller lower bound that still
  /// exceeds enough_m (cheaper: the interpolation is skipped when a cone bound suffices), or 0
  /// when the bound is known to be at most floor_m.
  [[nodiscard]] double lowerBound(const planner::Vec3& p, double enough_m, double floor_m) const;
  /// lowerBound's 8 centres around a point, outside ones read from their mirrors inside the
  /// grid (planning_map_queries.cc).
  void cornersAround(const Eigen::Vector3i& l, std::array<double, 8>& v) const;
  /// isSegmentFree's walk; *stop_t: where it refused the segment (see planning_map.cc).
  [[nodiscard]] bool walkSegment(const planner::Vec3& a, const planner::Vec3& b,
                                 double* stop_t) const;
  /// Grows the block table to hold the blocks [lo, hi] and a ring of reach_blocks_ around them.
  void reserveBlocks(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi);
  /// Reads the named blocks, recomputes the clusters their changes reach, updates the bounds.
  void refresh(const octomap::OcTree& tree, std::vector<Eigen::Vector3i> blocks);
  // The phases of refresh (planning_map.cc).
  struct ClusterScratch;
  /// Reads the blocks (sorted, distinct) from the tree and stores the masks that changed; grows
  /// the known keys' span. Returns the blocks that changed.
  std::vector<Eigen::Vector3i> readBlocks(const octomap::OcTree& tree,
                                          const std::vector<Eigen::Vector3i>& blocks);
  /// The clusters (2 x 2 x 2 aligned blocks) with a block within reach of a changed block,
  /// sorted and distinct.
  [[nodiscard]] std::vector<Eigen::Vector3i> clustersInReach(
      const std::vector<Eigen::Vector3i>& changed) const;
  /// The squared distance transform of a cluster's core into `result` (kC^3 floats); false,
  /// leaving `result` as it was, for a cluster with nothing free when unknown is blocked.
  bool transformCluster(const Eigen::Vector3i& cluster, ClusterScratch& s, float* result) const;
  /// A transformed cluster's eight blocks in metres, with their verdicts, ready to store.
  struct ConvertedCluster;
  /// Converts a cluster's squared distances (all 0 when `skipped`) to its blocks' stored form
  /// (thread-safe: it writes only `out`).
  void convertCluster(const float* result, bool skipped, ConvertedCluster& out) const;
  /// Stores a converted cluster's blocks in the table.
  void storeCluster(const Eigen::Vector3i& cluster, const ConvertedCluster& in);
  /// Writes the verdicts of a block whose distances are final into its tail.
  void storeVerdicts(float* block) const;
  void updateBounds();
  void updateStats();

  PlanningMapOptions options_;
  double resolution_m_ = 0.0;
  double inflation_m_ = 0.0;
  double cap_m_ = 0.0;       ///< stored distance of every cell beyond the cap
  double cap_cells2_ = 0.0;  ///< the cap in squared voxels, (pad - 1/2)^2
  int pad_cells_ = 0;        ///< padding of a cluster's transform
  int reach_blocks_ = 0;     ///< blocks a change reaches: ceil(pad / 16)
  double inv_resolution_ = 0.0;
  double half_diagonal_m_ = 0.0;
  double free_threshold_m_ = 0.0;  ///< isFree: free when the lower bound exceeds this

  // Bounds: the keys of the known voxels span [key_min_, key_max_]; the query grid's cell (0,0,0)
  // is the voxel of key key_min_ - pad (pad 1 with unknown_is_blocked, else 0), its corner at
  // grid_min_m_, and dims_ cells per axis, padding included.
  bool has_known_ = false;
  Eigen::Vector3i key_min_ = Eigen::Vector3i::Zero();
  Eigen::Vector3i key_max_ = Eigen::Vector3i::Zero();
  planner::Bounds bounds_;
  Eigen::Vector3d grid_min_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector3i grid_key0_ = Eigen::Vector3i::Zero();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  int pad_ = 0;

  // The block table: a dense array of pointers over the blocks [table_lo_, table_lo_ + table_n_),
  // each to a block's stored state and distances (shared uniform blocks where nothing is stored).
  Eigen::Vector3i table_lo_ = Eigen::Vector3i::Zero();
  Eigen::Vector3i table_n_ = Eigen::Vector3i::Zero();
  std::vector<Mask*> masks_;
  std::vector<float*> distances_;
  std::deque<Mask> mask_pool_;
  std::deque<Distances> distance_pool_;
  std::vector<Mask*> free_masks_;
  std::vector<float*> free_distances_;
  std::unique_ptr<Mask> all_blocked_, all_free_;
  std::unique_ptr<Distances> all_zero_, all_cap_;
  Stats stats_;
};

}  // namespace rope::sim
