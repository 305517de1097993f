#pragma once
/// @file
/// The documented ranges of every number a user gives rope (scenario fields and command-line
/// flags), and the caps on what an input file may make rope allocate. The scenario reader and the
/// rope_* binaries check their inputs against these at parse time, with the value as the user wrote
/// it in the message; --help and the README quote them.

#include <cstddef>
#include <cstdint>
#include <string>

namespace rope::sim {

/// A closed (or, with min_open, half-open) interval of accepted values, with its unit.
struct Range {
  double min = 0.0;
  double max = 0.0;
  const char* unit = "";
  bool min_open = false;  ///< (min, max] instead of [min, max]

  [[nodiscard]] bool contains(double v) const {
    return (min_open ? v > min : v >= min) && v <= max;  // false for NaN
  }
  /// "[0.0001, 100] m", "(0, 1e+06] s".
  [[nodiscard]] std::string text() const;
};

namespace limits {

/// Metres per mesh unit (mesh_options.scale, --mesh-scale): a millimetre file to a kilometre one.
inline constexpr Range kMeshScale{0.0, 1e4, "", true};
/// Bounding-box diagonal below which a stray component is dropped (mesh_options.min_component_size_m).
inline constexpr Range kComponentSize_m{0.0, 1e6, "m"};

/// RRT-Rope node spacing (planner.delta_m, --delta). Below 0.1 mm the number of intermediate
/// nodes of a long segment overflows any budget; above 100 m it exceeds every mine.
inline constexpr Range kDelta_m{1e-4, 100.0, "m"};
/// Planning deadline (planner.time_limit_s, --time-limit): above 1e6 s (11.6 days) the clock
/// conversion would be meaningless; any positive value below is accepted (a tiny one times out).
inline constexpr Range kTimeLimit_s{0.0, 1e6, "s", true};
/// UAV radius (uav.radius_m, --radius).
inline constexpr Range kRadius_m{0.0, 100.0, "m", true};
/// Safety margin (uav.safety_margin_m, --margin).
inline constexpr Range kMargin_m{0.0, 100.0, "m"};
/// Cruise and top speeds (uav.speed_mps, uav.max_speed_mps): at 1 cm/s a 100 m route already takes
/// 10^4 s of simulated time.
inline constexpr Range kSpeed_mps{0.01, 100.0, "m/s"};
/// Acceleration limit (uav.max_accel_mps2).
inline constexpr Range kAccel_mps2{0.01, 1000.0, "m/s^2"};
/// OctoMap resolution (map.resolution_m): OctoMap's 16-bit keys span 65536 cells per axis, i.e.
/// 655 m at 1 cm; above 10 m no stope is resolved.
inline constexpr Range kMapResolution_m{0.01, 10.0, "m"};
/// Range up to which a lidar ray clears free space (map.max_clear_range_m).
inline constexpr Range kClearRange_m{0.0, 1000.0, "m", true};
/// Range beyond which returns are not mapped (map.max_range_m; 0: no cap).
inline constexpr Range kMaxRange_m{0.0, 1000.0, "m"};
/// Lidar range noise (lidar.noise_sigma_m).
inline constexpr Range kNoiseSigma_m{0.0, 1.0, "m"};
/// Spin rate of the lidar mount (lidar.mount_spin_rate_hz).
inline constexpr Range kSpinRate_hz{0.0, 100.0, "Hz"};
/// Best known return cost (best_known.cost_m).
inline constexpr Range kCost_m{0.0, 1e6, "m", true};
/// Scenario coordinates (home, mission_end, route[i]): |x|, |y|, |z| at most 1e6 m.
inline constexpr Range kCoordinate_m{-1e6, 1e6, "m"};
/// Control step of a flight (--dt).
inline constexpr Range kControlDt_s{1e-4, 1.0, "s"};
/// Marching-cubes step of rope_world (--resolution; 0 means the world's default).
inline constexpr Range kWorldResolution_m{0.05, 2.0, "m"};
/// Worker threads (--threads; 0 means all cores).
inline constexpr Range kThreads{0.0, 1024.0, ""};

/// Most points in a scenario's exploration route.
inline constexpr std::size_t kMaxRoutePoints = 10'000;
/// Most triangles and vertices a mesh file may hold (about 2.4 GB of loaded mesh at the cap).
inline constexpr std::size_t kMaxMeshTriangles = 50'000'000;
inline constexpr std::size_t kMaxMeshVertices = 50'000'000;
/// Largest mesh file (assimp reads it whole into memory).
inline constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t{4} << 30;
/// Wall-clock limit of a mesh import (assimp runs in a child process that is stopped when it
/// passes): a base plus a time per MB of file (assimp reads about 20 MB/s of binary PLY).
inline constexpr double kMeshImportBase_s = 10.0;
inline constexpr double kMeshImportPerMb_s = 1.0;
/// Most nodes a .bt OctoMap file may hold (an OcTree node takes about 80 bytes: 8 GB at the cap).
inline constexpr std::size_t kMaxOctreeNodes = 100'000'000;
/// Most 16^3-voxel blocks of known space a PlanningMap is built from (PlanningMapOptions::
/// max_known_blocks): 2.7e8 voxels, 1.1 GB of distances at the cap; at 0.2 m, 2.1e6 m3.
inline constexpr std::size_t kMaxPlanningMapBlocks = std::size_t{1} << 16;
/// Most cells of a PlanningMap (5 bytes each while it is built: 1.3 GB at the cap); a .bt whose
/// bounding box needs more is rejected before anything is allocated.
inline constexpr std::size_t kMaxPlanningMapCells = std::size_t{1} << 28;
/// Most lidar surface samples of rope_map's audit (--surface-samples).
inline constexpr std::uint64_t kMaxSurfaceSamples = 100'000'000;

}  // namespace limits

/// Throws InputError(file, field, written, "must be in <range>") unless r.contains(value).
/// `written` is the value as the user wrote it (the flag's or the YAML scalar's text).
void checkRange(const Range& r, double value, const std::string& written, const std::string& file,
                const std::string& field);

/// The shortest text that reads back as v ("1e-30", "0.6", "100").
[[nodiscard]] std::string numberText(double v);

}  // namespace rope::sim
