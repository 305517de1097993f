#pragma once
/// @file
/// Occupancy mapping of lidar sweeps into an OctoMap (Hornung et al., Autonomous Robots 2013, the
/// map the paper plans in), with a parallel, deduplicated, ordered update.

#include "rope/sim/perception/sweep.h"

#include <Eigen/Geometry>
#include <octomap/OcTree.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace rope::sim {

/// Options of the Mapper. Log-odds parameters are octomap's defaults (hit 0.7, miss 0.4, clamping
/// 0.12 / 0.97, threshold 0.5).
struct MapperOptions {
  double resolution_m = 0.1;        ///< leaf size, metres
  double max_clear_range_m = 10.0;  ///< rays without a return clear free space up to this distance
  /// Returns farther than this (metres) from their origin are not inserted as hits; their rays
  /// clear free space up to this distance only, as OcTree::insertPointCloud's maxrange does. The
  /// map then grows with the flown corridor, not with everything a long-range lidar sees across
  /// a cavern. 0: no cap.
  double max_range_m = 0.0;
  /// Free space is not cleared within this distance (metres) before a hit; negative: one voxel.
  double end_margin_m = -1.0;
  /// Voxels within this many voxels (Chebyshev) of a hit of the same sweep are not cleared: rays
  /// that graze a wall would otherwise clear the voxels the wall cuts through.
  int protect_voxels = 1;
  /// Cast one free-space ray per distinct end voxel (to its centre, from the origin of the first
  /// ray that ends there), as OcTree::insertPointCloud(..., discretize = true) does: many returns
  /// share an end voxel, so this saves most of the ray traversal. Hits are unaffected.
  bool discretize = true;
  int threads = 0;  ///< 0: all cores
  /// Do not trace free-space rays through cells of 8^3 voxels whose every voxel is already at
  /// the lower (free) clamp: a miss there changes nothing, so the map is the same (up to rays that
  /// pass within float rounding of a voxel corner next to such a cell, where the traversal,
  /// restarted one voxel before the cell it resumes in, may take the other side of the corner).
  /// Such cells are most of a stope's interior after a few sweeps. Off: every ray is traced
  /// whole, as OcTree::insertPointCloud does.
  bool skip_saturated = true;
  /// The mine's region (metres): free space is cleared only inside it, shrunk by half a voxel so
  /// that no free voxel's centre lies outside it. Rays that leave an open mine through an
  /// opening are clipped to it (their hits still count). Unset: no clipping.
  std::optional<Eigen::AlignedBox3d> clear_region;

  /// @throws InputError (file `where`, field "map.<name>") on a non-positive resolution or clear
  ///         range, a negative or non-finite max_range_m, or a negative protect_voxels.
  void validate(const std::string& where = {}) const;
};

/// What one insert() did.
struct InsertStats {
  std::size_t rays = 0;
  std::size_t occupied_updates = 0;  ///< distinct voxels updated as hit
  std::size_t free_updates = 0;      ///< distinct voxels updated as miss
};

/// Builds an octomap::OcTree from sweeps. Each insert() casts the rays from their column's sensor
/// origin (one per distinct end voxel with discretize): the voxels a ray crosses are misses, its
/// end voxel a hit; rays without a return clear up to max_clear_range_m; the grazing guards
/// (end_margin_m, protect_voxels) keep misses off the voxels next to the sweep's hits. With both
/// guards off, the tree is the one OcTree::insertPointCloud(cloud, origin, -1, false, discretize)
/// gives for a sweep from one origin (tested leaf by leaf). Key rays (OcTree::computeRayKeys) are
/// computed in parallel into per-thread bit sets, merged, and
/// applied in one pass in octree (Morton) order: each distinct voxel gets one update per sweep,
/// a voxel both hit and crossed counts as hit (as OcTree::insertPointCloud does), and the pass
/// walks the tree once, updating inner nodes and pruning as it leaves each subtree. The result does
/// not depend on the thread count. Not copyable.
class Mapper {
 public:
  /// @throws InputError as MapperOptions::validate.
  explicit Mapper(MapperOptions options);
  ~Mapper();
  Mapper(const Mapper&) = delete;
  Mapper& operator=(const Mapper&) = delete;

  InsertStats insert(const Sweep& sweep);
  /// Sets every voxel whose centre lies within radius_m of centre to the occupied clamp (in key
  /// order), e.g. a phantom obstacle injected by a fault test. Returns the voxels set.
  /// @pre centre finite, radius_m >= 0.
  std::size_t markOccupied(const Eigen::Vector3d& centre, double radius_m);

  [[nodiscard]] const octomap::OcTree& tree() const;
  [[nodiscard]] const MapperOptions& options() const { return options_; }

  /// Number of insert() calls so far.
  [[nodiscard]] std::uint64_t inserts() const { return inserts_; }
  /// The aligned 16^3-voxel blocks (as the key of each block's first voxel, a multiple of 16 on
  /// every axis) that the inserts after the first `inserts` ones updated, in ascending (z, y, x)
  /// order: every voxel whose log-odds changed since then lies in one of them (what
  /// PlanningMap::update reads). Costs a pass over the blocks ever updated.
  [[nodiscard]] std::vector<octomap::OcTreeKey> blocksUpdatedSince(std::uint64_t inserts) const;

  /// Writes the tree as a binary OctoMap (.bt), whole or not at all (atomic_file.h).
  /// @throws OutputError when the file cannot be written.
  void save(const std::string& bt_path) const;

 private:
  MapperOptions options_;
  std::unique_ptr<octomap::OcTree> tree_;
  std::uint64_t inserts_ = 0;
  /// Block (Morton code of its voxels >> 12) -> the last insert that updated one of its voxels.
  std::unordered_map<std::uint64_t, std::uint64_t> block_stamps_;
  /// Cells of 8^3 voxels known to be wholly at the free clamp (skip_saturated).
  class SaturatedCells;
  std::unique_ptr<SaturatedCells> saturated_;
};

/// Volumes of a map's leaves, cubic metres.
struct MapVolumes {
  double occupied_m3 = 0.0;
  double free_m3 = 0.0;
};
MapVolumes mapVolumes(const octomap::OcTree& tree);

}  // namespace rope::sim
