#pragma once
/// @file
/// The planner's view of an OctoMap: obstacles and (by default) unknown space enlarged by the UAV
/// radius plus a safety margin, as the paper's section II-A prescribes ("the obstacles in the
/// environment are enlarged offline by the drone radius and a safety factor"), so that the UAV can
/// be planned as a point.

#include "rope/planner/collision_checker.h"

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace octomap {
class OcTree;
}

namespace rope::sim {

/// Options of the PlanningMap.
struct PlanningMapOptions {
  double radius_m = 0.4;          ///< UAV radius
  double margin_m = 0.2;          ///< safety margin added to the radius
  bool unknown_is_blocked = true;  ///< unknown space counts as an obstacle

  /// @throws InputError (field "planning_map.<name>") on a negative or non-finite radius or margin.
  void validate(const std::string& where = {}) const;
};

/// A planner::CollisionChecker over an OcTree. At construction the map's bounding box is rasterised
/// at the map resolution (occupied, free, unknown), and an exact Euclidean distance transform
/// (Felzenszwalb and Huttenlocher, "Distance transforms of sampled functions", 2012, with a
/// half-cell offset) gives, for every cell centre, the exact distance to the nearest blocked voxel
/// box. From it obstacleDistance_m(p) is a lower bound on the distance from p to the nearest
/// blocked voxel box: the larger of the centre's distance minus |p - centre| and a corrected
/// trilinear interpolation of the 8 surrounding centres (planning_map.cc proves both). The second
/// is smooth across voxel borders and, near a convex obstacle at distance D, within
/// 3 h^2 / (8 (D - sqrt(3) h)) of the truth (h the resolution; at most 6 cm at h = 0.2 m, D = 0.6 m),
/// where the first loses up to a half-diagonal at every voxel border. clearance_m(p), as
/// CollisionChecker asks, is that bound minus radius + margin (the distance to the inflated
/// obstacles); a point is free when its clearance exceeds 5% of the resolution (1 cm at 0.2 m).
/// isSegmentFree() steps along the segment by the clearance and asks the same of every step, so
/// it is conservative (it never reports free a segment with a point within radius + margin of a
/// blocked voxel box, and every point of a free segment keeps half that excess), it takes few
/// steps in open space, and a segment grazing the inflated obstacles ends after at most
/// length / (0.05 h) steps. Outside bounds() nothing is free; with unknown_is_blocked, the space
/// just outside the bounds counts as blocked too.
///
/// The margin should cover the map's discretisation (a wall lies anywhere inside its occupied
/// voxels): take margin_m >= sqrt(3) * resolution. Immutable after construction: every const
/// method is safe to call from many threads. Not copyable.
class PlanningMap final : public planner::CollisionChecker {
 public:
  /// Copies what it needs from the tree (the tree may be destroyed afterwards).
  /// @throws InputError on bad options, an empty tree, or a bounding box too large to rasterise
  ///         (more than 2^31 cells).
  PlanningMap(const octomap::OcTree& tree, PlanningMapOptions options);
  ~PlanningMap() override;
  PlanningMap(const PlanningMap&) = delete;
  PlanningMap& operator=(const PlanningMap&) = delete;

  /// Reads a binary OctoMap (.bt).
  /// @throws InputError (naming the file) when it is missing, unreadable, not a binary OcTree or
  ///         empty, or on bad options.
  static std::unique_ptr<PlanningMap> load(const std::string& bt_path, PlanningMapOptions options);

  [[nodiscard]] planner::Bounds bounds() const override;
  [[nodiscard]] bool isFree(const planner::Vec3& p) const override;
  [[nodiscard]] bool isSegmentFree(const planner::Vec3& a, const planner::Vec3& b) const override;
  /// Lower bound (metres) on the distance from p to the inflated obstacles: obstacleDistance_m(p)
  /// minus radius + margin; at most 0 where p is blocked (and outside bounds()).
  [[nodiscard]] double clearance_m(const planner::Vec3& p) const override;
  /// Lower bound (metres) on the distance from p to the nearest blocked voxel box, before
  /// inflation; 0 outside bounds().
  [[nodiscard]] double obstacleDistance_m(const planner::Vec3& p) const;

  [[nodiscard]] double resolution_m() const { return resolution_m_; }
  [[nodiscard]] const PlanningMapOptions& options() const { return options_; }
  /// Whether the cell containing p was rasterised as blocked (occupied, or unknown when unknown is
  /// blocked). @pre bounds().contains(p).
  [[nodiscard]] bool cellBlocked(const planner::Vec3& p) const;

 private:
  /// Index of the cell at grid coordinates g ((p - grid_min_m_) / resolution, >= 0 inside
  /// bounds()), clamped to the inner cells; *cell gets its integer coordinates when not null.
  [[nodiscard]] std::size_t cellIndex(const planner::Vec3& g, Eigen::Vector3i* cell) const;
  /// obstacleDistance_m for a finite p inside bounds(), or any smaller lower bound that still
  /// exceeds enough_m (cheaper: the interpolation is skipped when a cone bound suffices), or 0
  /// when the bound is known to be at most floor_m.
  [[nodiscard]] double lowerBound(const planner::Vec3& p, double enough_m, double floor_m) const;

  PlanningMapOptions options_;
  double resolution_m_ = 0.0;
  double inflation_m_ = 0.0;
  planner::Bounds bounds_;
  Eigen::Vector3d grid_min_m_;           ///< corner of cell (0, 0, 0), padding included
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  int pad_ = 0;
  double inv_resolution_ = 0.0;
  double half_diagonal_m_ = 0.0;
  std::array<std::ptrdiff_t, 3> strides_{};  ///< cell index steps along x, y, z
  std::vector<float> distance_m_;  ///< per cell: centre to nearest blocked box; 0 in blocked cells
};

}  // namespace rope::sim
