#include "bench_fly_run.h"

#include "best_known.h"

#include "fly_outputs.h"
#include "planner_flags.h"

#include "rope/planner_ompl/planner_registry.h"
#include "rope/sim/core/errors.h"

#include <nlohmann/json.hpp>

#include <malloc.h>

#include <chrono>
#include <functional>
#include <memory>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace rope::sim::bench_fly {
namespace {

namespace fs = std::filesystem;

// Resident set size of this process in MiB (Linux), NaN when unreadable.
double residentMiB() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0;
  long pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident)) return kNaN;
  return static_cast<double>(pages_resident) * 4096.0 / (1024.0 * 1024.0);
}

// The run's planner: --planner, or the scenario's planner.name.
std::unique_ptr<rope::planner::Planner> makeRunPlanner(const Settings& settings,
                                                       const Scenario& scenario, Run& run) {
  const bool name_flag = !settings.planner.empty();
  run.planner = name_flag ? settings.planner : scenario.planner.name;
  try {
    return rope::planner::makePlanner(run.planner, {scenario.planner.delta_m, run.seed});
  } catch (const std::invalid_argument&) {
    checkPlannerName(run.planner, name_flag ? "" : scenario.file,
                     name_flag ? "--planner" : "planner.name");
    throw;
  }
}

// What the run keeps of the flight's report.
void recordReport(Run& run, const FlightReport& report) {
  run.success = report.success;
  run.failure = report.failure;
  run.exit_code = report.exit_code;
  run.collisions = report.collisions;
  run.left_region = report.left_region;
  run.min_clearance_m = report.min_clearance_m;
  run.plans = static_cast<int>(report.plans.size());
  run.replans = report.replans;
  run.return_length_m = report.return_length_m;
  run.flight_time_s = report.flight_time_s;
  run.sweeps = report.sweeps;
  run.rays = report.rays;
  run.timing = report.timing;
  if (!report.plans.empty()) {
    const auto& r = report.plans.front().result;
    run.plan_status = rope::planner::toString(r.status);
    run.find_s = r.stats.find_s;
    run.shorten_s = r.stats.shorten_s;
    if (r.status == rope::planner::PlannerStatus::kExact) {
      run.cost_m = r.stats.cost_m;
      run.cost_found_m = r.stats.cost_found_m;
    }
  }
}

// Speed mode: the outputs with renders in fly.out_dir, and how long they took.
void writeOutputs(const FlyRun& fly, Run& run) {
  std::error_code ec;
  fs::create_directories(fly.out_dir, ec);
  if (ec || !fs::is_directory(fly.out_dir)) {
    throw InputError("", "--out", fly.out_dir, "cannot create the directory");
  }
  const auto t0 = std::chrono::steady_clock::now();
  writeFlightOutputs(fly, true);
  run.outputs_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ifstream in(fs::path(fly.out_dir) / "metrics.json");
  const auto j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_discarded() && j.contains("timing_s") && j["timing_s"].contains("render")) {
    run.render_s = j["timing_s"]["render"].get<double>();
  }
}

}  // namespace

Run flyOnce(const Settings& settings, Scenario scenario, const MeshWorld& world,
            const std::string& world_name, Run run, const std::string& out_dir, Progress& progress,
            double progress_base) {
  scenario.planner.seed = run.seed;
  run.resolution_m = scenario.map.resolution_m;
  run.delta_m = scenario.planner.delta_m;
  run.time_limit_s = scenario.planner.time_limit_s;
  run.preset = scenario.lidar.preset;
  run.tilt_deg = scenario.lidar.mount_tilt_deg;
  run.spin_rate_hz = scenario.lidar.mount_spin_rate_hz;
  run.world = world_name;
  const std::unique_ptr<rope::planner::Planner> planner = makeRunPlanner(settings, scenario, run);
  FlightOptions options;
  options.seed = run.seed;
  options.plan_time_limit_s = scenario.planner.time_limit_s;
  options.threads = settings.threads;
  options.faults = settings.faults;
  Flight flight(scenario, world, *planner, options);

  FlightReport report;
  // The cloud is accumulated as rope_fly does, only when the outputs are written.
  CloudAccumulator cloud(scenario.map.resolution_m);
  std::function<void(const Sweep&)> on_sweep;
  if (!out_dir.empty()) on_sweep = [&](const Sweep& sweep) { cloud.add(sweep); };
  try {
    report = flight.run(
        [&](const FlightProgress& p) {
          std::ostringstream note;
          note << world_name << " res " << scenario.map.resolution_m << " seed " << run.seed << ": "
               << p.phase << ", t = " << std::fixed << std::setprecision(1) << p.sim_time_s
               << " of about " << p.sim_time_s + p.remaining_s << " s";
          progress.update(progress_base + p.mission_fraction, note.str());
        },
        on_sweep);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    run.success = false;
    run.failure = std::string("exception in Flight::run: ") + e.what();
    run.exit_code = kExitInternal;
    return run;
  }
  recordReport(run, report);
  if (!out_dir.empty()) {
    const std::string world_path =
        (fs::path(settings.worlds_dir) / (world_name + ".yaml")).string();
    const LidarCloud accumulated = cloud.result();
    writeOutputs(
        {scenario, world, *planner, flight, report, accumulated, out_dir, run.planner, world_path},
        run);
  }
  return run;
}

double trimmedResidentMiB() {
  malloc_trim(0);
  return residentMiB();
}

BestKnownCosts::BestKnownCosts(const Settings& settings, const std::vector<std::string>& worlds) {
  for (const auto& w : worlds) add(settings, w);
}

void BestKnownCosts::add(const Settings& settings, const std::string& world) {
  const fs::path file = fs::path(settings.best_dir) / (world + ".json");
  // The flights map the world themselves: the best-known cost counts whatever map it was
  // measured on.
  cost.push_back(bench::readBestKnown(file, std::nullopt));
  source.push_back(cost.back() ? file.string() + " (cost_m)"
                               : "none (" + file.string() + " missing)");
}

}  // namespace rope::sim::bench_fly
