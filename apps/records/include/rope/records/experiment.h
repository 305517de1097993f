#pragma once
/// @file
/// The experiment library of the benchmark binaries: the worlds a benchmark
/// plans in (a scenario's return query, mission_end -> home, on the world's lidar-built map),
/// one record per run, and the runs as CSV (one line per run, read back by a merge).
///
/// A run is named by (experiment, world, method, param, value, seed); its result depends on
/// nothing else (each planner is seeded per run), so the order runs are made in, or the shard
/// that makes them, never changes a result. Timings are wall clock and vary.

#include "rope/planner/collision_checker.h"
#include "rope/planner/plan_result.h"
#include "rope/sim/map/planning_map.h"
#include "rope/sim/scenario/scenario.h"

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace rope::sim {

/// A world as the benchmarks use it: its scenario, its map as the planners' checker, and the
/// return query on that map.
struct BenchWorld {
  std::string name;
  std::string scenario_file;
  std::string map_file;
  std::string map_hash;       ///< fileFnv1a64 of the map
  rope::planner::Vec3 start;  ///< mission_end, or the nearest free point of the map to it
  rope::planner::Vec3 goal;   ///< home, likewise
  Scenario scenario;
  std::unique_ptr<PlanningMap> map;
  [[nodiscard]] const rope::planner::CollisionChecker& checker() const { return *map; }
};

/// Loads `worlds_dir/<name>.yaml` and `map_dir/<name>/map.bt` (built first by running
/// `rope_map_binary` when it is missing and the binary exists). The map is more conservative
/// than the mesh (voxels, unknown space): an endpoint blocked in the map is moved to the nearest
/// free point within 1 m, and `log` says so; the map's size is reported there too.
/// @throws InputError naming the file and field (missing map and no rope_map, endpoint blocked
///         with no free point within 1 m), or what parseScenario / PlanningMap::load throw.
[[nodiscard]] BenchWorld loadBenchWorld(const std::string& name,
                                        const std::filesystem::path& worlds_dir,
                                        const std::filesystem::path& map_dir,
                                        const std::filesystem::path& rope_map_binary,
                                        std::ostream& log);

/// The point nearest to p on a 0.1 m grid around it, within max_m, with a clearance of at least
/// 0.1 m (a lone free cell may be an isolated pocket of the conservative map); p itself when
/// free; nullopt when there is none.
[[nodiscard]] std::optional<rope::planner::Vec3> nearestFree(
    const rope::planner::CollisionChecker& checker, const rope::planner::Vec3& p, double max_m);

/// FNV-1a (64 bits) of a file's bytes as 16 hex digits (names the map a cost was measured on).
/// @throws InputError when the file cannot be read.
[[nodiscard]] std::string fileFnv1a64(const std::filesystem::path& file);

/// One run of an experiment.
struct RunRecord {
  std::string experiment;  ///< e.g. "fig6", "fig7", "delta"
  std::string world;
  std::string method;  ///< as charted, e.g. "rrt-rope", "partial-shortcut"
  std::string param;   ///< the swept parameter's name ("delta_m", "budget_s", ...), or ""
  double value = 0.0;  ///< its value
  std::uint64_t seed = 0;
  rope::planner::PlannerStatus status = rope::planner::PlannerStatus::kTimeout;
  /// cost_m, find_s, shorten_s, counters (cost_over_time is not kept in the CSV).
  rope::planner::PlannerStats stats;
  double total_s = 0.0;  ///< processing time the experiment charges the run (find + shorten)
};

/// The CSV header line of writeRunsCsv (without the newline).
[[nodiscard]] std::string runsCsvHeader();
/// Writes the header and one line per record. Names holding ',', '"' or a newline are refused
/// (@throws std::invalid_argument naming the field), so that the file reads back as written.
void writeRunsCsv(std::ostream& out, const std::vector<RunRecord>& runs);
/// Reads what writeRunsCsv wrote (doubles round-trip exactly).
/// @throws InputError naming `file`, the line and the column on a malformed file.
[[nodiscard]] std::vector<RunRecord> readRunsCsv(std::istream& in, const std::string& file);

/// The status named by toString(status). @throws std::invalid_argument for another name.
[[nodiscard]] rope::planner::PlannerStatus plannerStatusFromString(const std::string& name);

}  // namespace rope::sim
