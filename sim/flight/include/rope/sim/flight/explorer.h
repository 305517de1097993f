#pragma once
/// @file
/// The exploration flight: the UAV flies a route in the world mesh, the lidar sweeps at its rate,
/// and every sweep is mapped into an OctoMap. Plus the audits of a map against the true mesh.

#include "rope/sim/perception/lidar.h"
#include "rope/sim/map/mapper.h"
#include "rope/sim/mesh/mesh_world.h"
#include "rope/sim/flight/path_follower.h"
#include "rope/sim/scenario/scenario.h"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace rope::sim {

/// What to fly and how to sense and map.
struct ExplorerOptions {
  LidarSpec lidar = lidarPreset("os1-64");
  LidarMount mount;
  std::uint64_t seed = 1;  ///< lidar noise and dropout seed
  MapperOptions map;
  UavLimits limits;                        ///< max_speed_mps is the cruise speed
  std::vector<Eigen::Vector3d> waypoints;  ///< flown in order, at least two
  int threads = 0;                         ///< 0: all cores
};

/// The scenario's exploration: home -> route -> mission_end at uav.speed_mps (accelerating at
/// uav.max_accel_mps2), its lidar and mount, and its map resolution and clearing range.
/// @throws InputError on an unknown lidar preset (naming the scenario file).
ExplorerOptions explorerOptions(const Scenario& scenario);

/// Figures of a flight.
struct ExplorationStats {
  std::size_t sweeps = 0;
  std::size_t rays = 0;
  std::size_t returns = 0;
  double sim_time_s = 0.0;   ///< simulated flight time
  double wall_time_s = 0.0;  ///< wall time of run()
  double scan_wall_s = 0.0;  ///< of which ray casting
  double map_wall_s = 0.0;   ///< of which map insertion
  double route_length_m = 0.0;
};

/// Flies the waypoints with a PathFollower and, every lidar period, casts one sweep from the poses
/// along the way (position interpolated between the follower's states at the sweep's start and
/// end, yaw facing the direction of travel) and inserts it into the map. Deterministic for a given
/// seed whatever the thread count. Keeps a reference to the world. Not copyable.
class Explorer {
 public:
  /// @throws InputError on invalid options (lidar, map, limits, waypoints).
  Explorer(const MeshWorld& world, ExplorerOptions options);
  Explorer(const Explorer&) = delete;
  Explorer& operator=(const Explorer&) = delete;

  /// Called with a sweep: after it was mapped (run's on_sweep), or while the mapper inserts it,
  /// on another thread (run's and map's `alongside`: it may read the sweep and its own state,
  /// not the map).
  using SweepCallback = std::function<void(const Sweep&)>;
  /// Called with the fraction of the route flown.
  using ProgressCallback = std::function<void(double fraction)>;

  /// Flies the whole route. @param max_sweeps stop after this many sweeps (0: no limit).
  /// `alongside` sees each sweep while it is mapped (e.g. to accumulate the cloud).
  ExplorationStats run(const SweepCallback& on_sweep = {}, const ProgressCallback& progress = {},
                       std::size_t max_sweeps = 0, const SweepCallback& alongside = {});

  /// One sweep from the given body poses starting at start_time_s, mapped; for callers that fly
  /// their own way (closed-loop flight). The sweep counter advances.
  Sweep scanAndMap(const PoseAtTime& body_pose, double start_time_s);
  /// scanAndMap in two steps, for a flight whose sweeps reach the map late or not at all
  /// (FaultOptions): scan() casts one sweep (the counter advances), map() inserts it.
  Sweep scan(const PoseAtTime& body_pose, double start_time_s);
  /// Inserts the sweep; `alongside` (if set) is called with it meanwhile, on another thread (see
  /// SweepCallback).
  void map(const Sweep& sweep, const SweepCallback& alongside = {});
  /// Marks the voxels within radius_m of centre occupied (a phantom obstacle, as a sensor
  /// glitch would leave), as one more map update.
  void addPhantom(const Eigen::Vector3d& centre, double radius_m);

  [[nodiscard]] const Mapper& mapper() const { return mapper_; }
  /// Wall time spent so far casting rays and inserting sweeps (all scanAndMap calls).
  [[nodiscard]] double scanWall_s() const { return scan_wall_s_; }
  [[nodiscard]] double mapWall_s() const { return map_wall_s_; }
  [[nodiscard]] const Lidar& lidar() const { return lidar_; }
  [[nodiscard]] const ExplorerOptions& options() const { return options_; }

 private:
  const MeshWorld& world_;
  ExplorerOptions options_;
  Lidar lidar_;
  Mapper mapper_;
  std::uint64_t sweep_index_ = 0;
  double scan_wall_s_ = 0.0;
  double map_wall_s_ = 0.0;
};

/// How well a map matches the true mesh.
struct MapAudit {
  double surface_coverage =
      0.0;  ///< fraction of surface samples within one voxel of an occupied voxel
  std::size_t surface_samples = 0;
  double free_m3 = 0.0;          ///< volume of the free leaves
  double free_in_rock_m3 = 0.0;  ///< volume of free leaves whose centre is in the rock
  double free_in_rock_fraction = 0.0;
  std::size_t free_leaves = 0;
  std::size_t free_leaves_crossing_wall = 0;  ///< free leaves with the wall closer than their
                                              ///< half-diagonal to their centre (an upper bound)
  /// Volume of free leaves whose centre lies outside the world's region (MeshWorld::freeRegion,
  /// only when it has one): space cleared outside the mine.
  double free_outside_region_m3 = 0.0;
  double occupied_m3 = 0.0;
  double cavity_m3 = 0.0;   ///< volume enclosed by the closed mesh
  double unknown_m3 = 0.0;  ///< cavity volume not covered by free leaves inside it
};

/// Volume of the free leaves whose centre lies outside the world's region (0 when it has none):
/// space cleared outside the mine (MapAudit::free_outside_region_m3).
double freeOutsideRegion_m3(const octomap::OcTree& tree, const MeshWorld& world);

/// Samples the mesh surface (area-weighted, counter-based generator keyed by seed) and checks the
/// free leaves against MeshWorld::inFreeSpace and MeshWorld::clearance_m, in parallel.
MapAudit auditMap(const octomap::OcTree& tree, const MeshWorld& world,
                  std::size_t surface_samples = 200'000, std::uint64_t seed = 1);

}  // namespace rope::sim
