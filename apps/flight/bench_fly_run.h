#pragma once
// rope_bench_fly's flights: the settings every flight shares, what the benchmark keeps of one
// flight (Run), flying it, and the best-known return costs the seeds table compares against.

#include "rope/sim/core/cli.h"
#include "rope/sim/flight/flight.h"
#include "rope/sim/mesh/mesh_world.h"
#include "rope/sim/scenario/scenario.h"

#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace rope::sim::bench_fly {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// What every flight of one benchmark run shares (the flags of the flights).
struct Settings {
  std::string worlds_dir;
  std::string best_dir;
  std::string planner;  // empty: each scenario's planner.name
  int threads = 0;
  std::string out_dir;  // speed mode: outputs and renders, one subdirectory per run
  FaultOptions faults;  // --fault: every flight's
};

// One flight and what the benchmark keeps of it.
struct Run {
  std::string mode;  // "speed" or "seeds"
  std::string world;
  std::string planner;
  double resolution_m = 0.0;
  std::uint64_t seed = 0;
  int repeat = 0;
  double delta_m = 0.0;
  double time_limit_s = 0.0;
  std::string preset;
  double tilt_deg = 0.0;
  double spin_rate_hz = 0.0;
  bool success = false;
  std::string failure;
  int exit_code = 0;
  int collisions = 0;
  int left_region = 0;  // episodes out of the mine's free region without contact
  double min_clearance_m = kNaN;
  std::string plan_status = "not planned";
  double cost_m = kNaN;  // the return plan (first plan), when exact
  double cost_found_m = kNaN;
  double find_s = kNaN;
  double shorten_s = kNaN;
  int plans = 0;
  int replans = 0;
  double return_length_m = 0.0;
  double flight_time_s = 0.0;  // simulated
  std::size_t sweeps = 0;
  std::size_t rays = 0;
  rope::sim::FlightTiming timing;
  double render_s = kNaN;   // renders and report.png (metrics.json timing_s.render)
  double outputs_s = kNaN;  // everything writeFlightOutputs does, renders included
  double rss_mb = kNaN;     // resident set of this process after the flight, freed memory trimmed
};

/// Flies one mission. In speed mode (out_dir not empty) also writes the outputs with renders.
/// An exception other than InputError inside the flight is recorded as the run's failure, so
/// that one broken seed does not hide the others.
[[nodiscard]] Run flyOnce(const Settings& settings, Scenario scenario, const MeshWorld& world,
                          const std::string& world_name, Run run, const std::string& out_dir,
                          Progress& progress, double progress_base);

/// After a flight: gives the freed heap back to the system (glibc keeps it otherwise, and a long
/// series of flights then runs out of memory), and reports what stays resident, in MiB (NaN when
/// unreadable).
[[nodiscard]] double trimmedResidentMiB();

/// Each world's best-known return cost (<best_dir>/<world>.json), and where it came from.
struct BestKnownCosts {
  std::vector<std::optional<double>> cost;
  std::vector<std::string> source;

  BestKnownCosts() = default;
  BestKnownCosts(const Settings& settings, const std::vector<std::string>& worlds);
  void add(const Settings& settings, const std::string& world);
};

}  // namespace rope::sim::bench_fly
