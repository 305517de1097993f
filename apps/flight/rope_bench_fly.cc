// rope_bench_fly: measures the closed-loop mission (rope::sim::Flight) end to end.
//   --speed (default): one world (env2) with exploration, OS1-64, at the world's map resolution
//     and at other resolutions (0.1 m), N repeats: median wall time, simulated time, real-time
//     factor, the wall-time split, and the time to write the outputs and render the report.
//   --seeds N: flies each of --worlds for seeds 1..N without renders: successes, contacts,
//     minimum clearance, return cost against the best-known, planning times, failing seeds.
// Prints tables on stdout and writes one CSV line per run (--csv) with its parameters.
#include "fly_outputs.h"
#include "planner_flags.h"

#include "rope/planner/planner_registry.h"
#include "bench_stats.h"
#include "cli_parse.h"
#include "rope/sim/core/atomic_file.h"
#include "rope/sim/core/cli.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/flight/flight.h"
#include "rope/sim/perception/lidar.h"
#include "rope/sim/core/limits.h"
#include "rope/sim/scenario/scenario.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <malloc.h>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;
using rope::sim::InputError;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Settings {
  std::string worlds_dir;
  std::string best_dir;
  std::string planner;  // empty: each scenario's planner.name
  int threads = 0;
  std::string out_dir;  // speed mode: outputs and renders, one subdirectory per run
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
  double cost_m = kNaN;        // the return plan (first plan), when exact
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

// Resident set size of this process in MiB (Linux), NaN when unreadable.
double residentMiB() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0;
  long pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident)) return kNaN;
  return static_cast<double>(pages_resident) * 4096.0 / (1024.0 * 1024.0);
}

using rope::sim::bench::median;
using rope::sim::bench::quantile;
using rope::sim::bench::splitList;

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

// Quotes a CSV field when it holds a comma, a quote or a line break.
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::optional<double> readBestKnown(const fs::path& file) {
  if (!fs::exists(file)) return std::nullopt;
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", "", "cannot read the best-known file");
  try {
    const auto j = nlohmann::json::parse(in);
    const double c = j.at("cost_m").get<double>();
    if (!std::isfinite(c) || c <= 0.0) {
      throw InputError(file.string(), "cost_m", std::to_string(c), "must be positive and finite");
    }
    return c;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), "cost_m", "", std::string("unreadable: ") + e.what());
  }
}

// Flies one mission. In speed mode (out_dir not empty) also writes the outputs with renders.
// An exception other than InputError inside the flight is recorded as the run's failure, so
// that one broken seed does not hide the others.
Run flyOnce(const Settings& settings, rope::sim::Scenario scenario,
            const rope::sim::MeshWorld& world, const std::string& world_name, Run run,
            const std::string& out_dir, rope::sim::Progress& progress, double progress_base) {
  using namespace rope::sim;
  scenario.planner.seed = run.seed;
  run.resolution_m = scenario.map.resolution_m;
  run.delta_m = scenario.planner.delta_m;
  run.time_limit_s = scenario.planner.time_limit_s;
  run.preset = scenario.lidar.preset;
  run.tilt_deg = scenario.lidar.mount_tilt_deg;
  run.spin_rate_hz = scenario.lidar.mount_spin_rate_hz;
  run.world = world_name;
  const bool name_flag = !settings.planner.empty();
  run.planner = name_flag ? settings.planner : scenario.planner.name;

  std::unique_ptr<rope::planner::Planner> planner;
  try {
    planner = rope::planner::makePlanner(run.planner, {scenario.planner.delta_m, run.seed});
  } catch (const std::invalid_argument&) {
    checkPlannerName(run.planner, name_flag ? "" : scenario.file,
                     name_flag ? "--planner" : "planner.name");
    throw;
  }
  FlightOptions options;
  options.seed = run.seed;
  options.plan_time_limit_s = scenario.planner.time_limit_s;
  options.threads = settings.threads;
  Flight flight(scenario, world, *planner, options);

  FlightReport report;
  // The cloud is accumulated as rope_fly does, only when the outputs are written.
  CloudAccumulator cloud(scenario.map.resolution_m);
  std::function<void(const Sweep&)> on_sweep;
  if (!out_dir.empty()) on_sweep = [&](const Sweep& sweep) { cloud.add(sweep); };
  try {
    report = flight.run([&](const FlightProgress& p) {
      std::ostringstream note;
      note << world_name << " res " << scenario.map.resolution_m << " seed " << run.seed << ": "
           << p.phase << ", t = " << std::fixed << std::setprecision(1) << p.sim_time_s
           << " of about " << p.sim_time_s + p.remaining_s << " s";
      progress.update(progress_base + p.mission_fraction, note.str());
    }, on_sweep);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    run.success = false;
    run.failure = std::string("exception in Flight::run: ") + e.what();
    run.exit_code = kExitInternal;
    return run;
  }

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

  if (!out_dir.empty()) {
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec || !fs::is_directory(out_dir)) {
      throw InputError("", "--out", out_dir, "cannot create the directory");
    }
    const std::string world_path = (fs::path(settings.worlds_dir) / (world_name + ".yaml")).string();
    const LidarCloud accumulated = cloud.result();
    FlyRun fly{scenario, world,   *planner, flight,          report,
               accumulated, out_dir, run.planner, world_path};
    const auto t0 = std::chrono::steady_clock::now();
    writeFlightOutputs(fly, true);
    run.outputs_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::ifstream in(fs::path(out_dir) / "metrics.json");
    const auto j = nlohmann::json::parse(in, nullptr, false);
    if (!j.is_discarded() && j.contains("timing_s") && j["timing_s"].contains("render")) {
      run.render_s = j["timing_s"]["render"].get<double>();
    }
  }
  return run;
}

void writeCsvHeader(std::ostream& csv) {
  csv << "mode,world,planner,preset,mount_tilt_deg,mount_spin_rate_hz,resolution_m,delta_m,"
         "time_limit_s,threads,seed,repeat,success,exit_code,collisions,min_clearance_m,"
         "plan_status,cost_m,cost_found_m,find_s,shorten_s,plans,replans,return_length_m,"
         "flight_time_s,wall_s,real_time_factor,lidar_s,mapping_s,planning_map_s,planning_s,"
         "truth_s,render_s,outputs_s,sweeps,rays,rss_mb,left_region,failure\n";
}

void writeCsvLine(std::ostream& csv, const Run& r, const Settings& s) {
  const auto num = [](double v) { return std::isfinite(v) ? fmt(v, 6) : std::string(); };
  csv << r.mode << ',' << r.world << ',' << r.planner << ',' << r.preset << ',' << r.tilt_deg << ','
      << r.spin_rate_hz << ',' << r.resolution_m << ',' << r.delta_m << ',' << r.time_limit_s << ','
      << s.threads << ',' << r.seed << ',' << r.repeat << ',' << (r.success ? 1 : 0) << ','
      << r.exit_code << ',' << r.collisions << ',' << num(r.min_clearance_m) << ','
      << r.plan_status << ',' << num(r.cost_m) << ',' << num(r.cost_found_m) << ','
      << num(r.find_s) << ',' << num(r.shorten_s) << ',' << r.plans << ',' << r.replans << ','
      << num(r.return_length_m) << ',' << num(r.flight_time_s) << ',' << num(r.timing.wall_s)
      << ',' << num(r.timing.wall_s > 0.0 ? r.flight_time_s / r.timing.wall_s : kNaN) << ','
      << num(r.timing.lidar_s) << ',' << num(r.timing.mapping_s) << ','
      << num(r.timing.planning_map_s) << ',' << num(r.timing.planning_s) << ','
      << num(r.timing.truth_s) << ',' << num(r.render_s) << ',' << num(r.outputs_s) << ','
      << r.sweeps << ',' << r.rays << ',' << fmt(r.rss_mb, 0) << ',' << r.left_region << ','
      << csvField(r.failure)
      << '\n';
}

// Splits one CSV line (fields quoted as csvField writes them).
std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

// Reads the seeds-mode runs of CSV files written by --csv (other shards of one soak), keeping
// what the seeds table shows. A world and seed met twice is an error: the shards overlap.
std::vector<Run> readSeedRuns(const std::vector<std::string>& files) {
  std::vector<Run> runs;
  std::set<std::pair<std::string, std::uint64_t>> seen;
  for (const auto& file : files) {
    std::ifstream in(file);
    if (!in) throw InputError(file, "--merge", file, "cannot read the CSV file");
    std::string line;
    std::getline(in, line);
    const auto header = csvFields(line);
    std::map<std::string, std::size_t> col;
    for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
    for (const char* need : {"mode", "world", "seed", "success", "exit_code", "collisions",
                             "min_clearance_m", "plan_status", "cost_m", "find_s", "shorten_s",
                             "replans", "wall_s", "failure"}) {
      if (!col.count(need)) {
        throw InputError(file, std::string("column ") + need, "", "not a rope_bench_fly CSV");
      }
    }
    std::size_t row = 1;
    while (std::getline(in, line)) {
      ++row;
      if (line.empty()) continue;
      const auto f = csvFields(line);
      if (f.size() != header.size()) {
        throw InputError(file, "line " + std::to_string(row), line.substr(0, 40),
                         "expected " + std::to_string(header.size()) + " fields");
      }
      if (f[col["mode"]] != "seeds") continue;
      const auto number = [&](const char* name) {
        const std::string& t = f[col[name]];
        if (t.empty()) return kNaN;
        char* end = nullptr;
        const double v = std::strtod(t.c_str(), &end);
        if (end == t.c_str() || *end != '\0') {
          throw InputError(file, "line " + std::to_string(row) + " " + name, t, "not a number");
        }
        return v;
      };
      Run r;
      r.mode = "seeds";
      r.world = f[col["world"]];
      const double seed = number("seed");
      if (!(seed >= 0.0 && seed < 9.0e15) || seed != std::floor(seed)) {
        throw InputError(file, "line " + std::to_string(row) + " seed", f[col["seed"]],
                         "not a seed");
      }
      r.seed = static_cast<std::uint64_t>(seed);
      if (!seen.emplace(r.world, r.seed).second) {
        throw InputError(file, "line " + std::to_string(row), r.world + " seed " +
                         std::to_string(r.seed), "this flight is in another merged file too");
      }
      r.success = f[col["success"]] == "1";
      r.exit_code = static_cast<int>(number("exit_code"));
      r.collisions = static_cast<int>(number("collisions"));
      // left_region came later: a CSV without the column counts none.
      if (col.count("left_region") && !f[col["left_region"]].empty()) {
        r.left_region = static_cast<int>(number("left_region"));
      }
      r.min_clearance_m = number("min_clearance_m");
      r.plan_status = f[col["plan_status"]];
      r.cost_m = number("cost_m");
      r.find_s = number("find_s");
      r.shorten_s = number("shorten_s");
      r.replans = static_cast<int>(number("replans"));
      r.timing.wall_s = number("wall_s");
      r.failure = f[col["failure"]];
      runs.push_back(r);
    }
  }
  return runs;
}

// "K/N" with 1 <= K <= N.
std::pair<std::uint64_t, std::uint64_t> parseShard(const std::string& text) {
  const auto slash = text.find('/');
  std::uint64_t k = 0;
  std::uint64_t n = 0;
  try {
    if (slash == std::string::npos || text.find_first_not_of("0123456789/") != std::string::npos) {
      throw std::invalid_argument("shape");
    }
    k = std::stoull(text.substr(0, slash));
    n = std::stoull(text.substr(slash + 1));
  } catch (const std::exception&) {
    throw InputError("", "--shard", text, "expected K/N, e.g. 2/8");
  }
  if (n < 1 || k < 1 || k > n) throw InputError("", "--shard", text, "needs 1 <= K <= N");
  return {k, n};
}

// After a flight: gives the freed heap back to the system (glibc keeps it otherwise, and a long
// series of flights then runs out of memory), and reports what stays resident.
double trimmedResidentMiB() {
  malloc_trim(0);
  return residentMiB();
}

std::string shortFailure(const Run& r) {
  std::string s = r.failure.empty() ? "(no failure text)" : r.failure;
  s += " [exit " + std::to_string(r.exit_code) + ", plan " + r.plan_status + ", " +
       std::to_string(r.collisions) + " contacts]";
  return s;
}

void printSpeedTable(const std::vector<Run>& runs, const std::vector<double>& resolutions,
                     const std::string& world, std::ostream& out) {
  out << "\n== speed: " << world << ", exploration + return, "
      << (runs.empty() ? std::string() : runs.front().preset) << ", medians over "
      << (runs.empty() ? 0 : runs.size() / resolutions.size()) << " repeats ==\n";
  out << std::left << std::setw(8) << "res m" << std::right << std::setw(5) << "ok" << std::setw(10)
      << "wall s" << std::setw(10) << "sim s" << std::setw(8) << "RTF" << std::setw(9) << "lidar s"
      << std::setw(9) << "map s" << std::setw(10) << "plmap s" << std::setw(9) << "plan s"
      << std::setw(9) << "truth s" << std::setw(10) << "render s" << std::setw(11) << "outputs s"
      << std::setw(9) << "sweeps" << std::setw(11) << "rays" << std::setw(10) << "cost m"
      << "  same flight each repeat\n";
  for (const double res : resolutions) {
    std::vector<double> wall, sim, rtf, lidar, mapping, plmap, plan, truth, render, outputs, sweeps,
        rays, cost;
    int ok = 0;
    int n = 0;
    bool same = true;
    const Run* first = nullptr;
    for (const auto& r : runs) {
      if (r.resolution_m != res) continue;
      ++n;
      ok += r.success ? 1 : 0;
      wall.push_back(r.timing.wall_s);
      sim.push_back(r.flight_time_s);
      rtf.push_back(r.timing.wall_s > 0.0 ? r.flight_time_s / r.timing.wall_s : kNaN);
      lidar.push_back(r.timing.lidar_s);
      mapping.push_back(r.timing.mapping_s);
      plmap.push_back(r.timing.planning_map_s);
      plan.push_back(r.timing.planning_s);
      truth.push_back(r.timing.truth_s);
      render.push_back(r.render_s);
      outputs.push_back(r.outputs_s);
      sweeps.push_back(static_cast<double>(r.sweeps));
      rays.push_back(static_cast<double>(r.rays));
      cost.push_back(r.cost_m);
      if (first == nullptr) {
        first = &r;
      } else if (r.flight_time_s != first->flight_time_s || r.rays != first->rays ||
                 r.success != first->success || r.collisions != first->collisions ||
                 !(r.cost_m == first->cost_m ||
                   (!std::isfinite(r.cost_m) && !std::isfinite(first->cost_m)))) {
        same = false;
      }
    }
    out << std::left << std::setw(8) << fmt(res, 3) << std::right << std::setw(3) << ok << "/"
        << std::setw(1) << n << std::setw(10) << fmt(median(wall), 2) << std::setw(10)
        << fmt(median(sim), 1) << std::setw(8) << fmt(median(rtf), 3) << std::setw(9)
        << fmt(median(lidar), 2) << std::setw(9) << fmt(median(mapping), 2) << std::setw(10)
        << fmt(median(plmap), 2) << std::setw(9) << fmt(median(plan), 3) << std::setw(9)
        << fmt(median(truth), 2) << std::setw(10) << fmt(median(render), 2) << std::setw(11)
        << fmt(median(outputs), 2) << std::setw(9) << fmt(median(sweeps), 0) << std::setw(11)
        << fmt(median(rays), 0) << std::setw(10) << fmt(median(cost), 3) << "  "
        << (same ? "yes" : "NO") << "\n";
  }
  for (const auto& r : runs) {
    if (!r.success) {
      out << "  failed: res " << fmt(r.resolution_m, 3) << " seed " << r.seed << " repeat "
          << r.repeat << ": " << shortFailure(r) << "\n";
    }
  }
}

void printSeedsTable(const std::vector<Run>& runs, const std::vector<std::string>& worlds,
                     const std::vector<std::optional<double>>& best,
                     const std::vector<std::string>& best_source, const std::string& title,
                     std::ostream& out) {
  out << "\n== " << title << ", exploration + return, no renders ==\n";
  out << std::left << std::setw(8) << "world" << std::right << std::setw(8) << "success"
      << std::setw(10) << "contacts" << std::setw(14) << "min clear m" << std::setw(12)
      << "cost med m" << std::setw(12) << "cost max m" << std::setw(11) << "best m" << std::setw(13)
      << "above best %" << std::setw(10) << "find ms" << std::setw(12) << "shorten ms"
      << std::setw(9) << "replans" << std::setw(10) << "wall s" << "\n";
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    std::vector<double> cost, above, find, shorten, replans, wall;
    int ok = 0;
    int flown = 0;
    int contacts = 0;
    double min_clear = std::numeric_limits<double>::infinity();
    for (const auto& r : runs) {
      if (r.world != worlds[w]) continue;
      ++flown;
      ok += r.success ? 1 : 0;
      contacts += r.collisions;
      if (std::isfinite(r.min_clearance_m)) min_clear = std::min(min_clear, r.min_clearance_m);
      cost.push_back(r.cost_m);
      if (best[w] && std::isfinite(r.cost_m)) above.push_back(100.0 * (r.cost_m / *best[w] - 1.0));
      if (std::isfinite(r.cost_m)) {
        find.push_back(1e3 * r.find_s);
        shorten.push_back(1e3 * r.shorten_s);
      }
      replans.push_back(r.replans);
      wall.push_back(r.timing.wall_s);
    }
    std::ostringstream succ;
    succ << ok << "/" << flown;
    out << std::left << std::setw(8) << worlds[w] << std::right << std::setw(8) << succ.str()
        << std::setw(10) << contacts << std::setw(14) << fmt(min_clear, 3) << std::setw(12)
        << fmt(median(cost), 3) << std::setw(12) << fmt(quantile(cost, 1.0), 3) << std::setw(11)
        << (best[w] ? fmt(*best[w], 3) : std::string("n/a")) << std::setw(13)
        << fmt(median(above), 2) << std::setw(10) << fmt(median(find), 2) << std::setw(12)
        << fmt(median(shorten), 2) << std::setw(9) << fmt(median(replans), 0) << std::setw(10)
        << fmt(median(wall), 1) << "\n";
  }
  out << "cost: the return plan from mission_end (first plan), over runs where it is exact; "
         "find/shorten: the same plans; min clear: centre to true mesh over all runs\n";
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    out << worlds[w] << " best-known: " << best_source[w] << "\n";
  }
  // The totals, and each world's worst seed by clearance (the closest the UAV came to the mesh).
  int flown = 0;
  int landed = 0;
  int contacts = 0;
  int left = 0;
  const Run* worst = nullptr;
  for (const auto& r : runs) {
    ++flown;
    landed += r.success ? 1 : 0;
    contacts += r.collisions;
    left += r.left_region;
    if (std::isfinite(r.min_clearance_m) &&
        (worst == nullptr || r.min_clearance_m < worst->min_clearance_m)) {
      worst = &r;
    }
  }
  out << "all worlds: " << flown << " flights, " << landed << " landed, " << contacts
      << " contacts, " << left << " left_region episodes, minimum clearance "
      << (worst ? fmt(worst->min_clearance_m, 3) + " m (" + worst->world + " seed " +
                      std::to_string(worst->seed) + ")"
                : std::string("n/a"))
      << "\n";
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    std::vector<const Run*> mine;
    for (const auto& r : runs) {
      if (r.world == worlds[w] && std::isfinite(r.min_clearance_m)) mine.push_back(&r);
    }
    std::sort(mine.begin(), mine.end(), [](const Run* a, const Run* b) {
      return a->min_clearance_m < b->min_clearance_m ||
             (a->min_clearance_m == b->min_clearance_m && a->seed < b->seed);
    });
    if (mine.empty()) continue;
    out << "  " << worlds[w] << " closest seeds:";
    for (std::size_t i = 0; i < std::min<std::size_t>(3, mine.size()); ++i) {
      out << " " << mine[i]->seed << " (" << fmt(mine[i]->min_clearance_m, 3) << " m)";
    }
    out << "\n";
  }
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    for (const auto& r : runs) {
      if (r.world == worlds[w] && !r.success) {
        out << "  " << worlds[w] << " seed " << r.seed << " FAILED: " << shortFailure(r) << "\n";
      }
    }
  }
}

using namespace rope::sim;

// The flags of the modes (Settings holds those of every flight).
struct BenchFlags {
  bool speed = false;
  std::size_t seeds = 0;
  std::uint64_t first_seed = 1;
  std::string worlds_text = "env1,env2,env3";
  std::string speed_world = "env2";
  std::string resolutions_text = "world,0.1";
  std::string preset = "os1-64";
  int repeats = 3;
  std::string csv_path;
  double budget_s = 0.0;
  std::string shard_text;
  std::vector<std::string> merge_files;
};

void addFlags(CLI::App& app, Settings& settings, BenchFlags& f) {
  app.add_flag("--speed", f.speed, "speed mode (the default when --seeds is not given)");
  app.add_option("--seeds", f.seeds, "seeds mode: fly every world of --worlds for seeds 1..N");
  app.add_option("--first-seed", f.first_seed, "seeds mode: fly seeds FIRST..FIRST+N-1")
      ->capture_default_str();
  app.add_option("--worlds", f.worlds_text, "seeds mode: comma-separated world names")
      ->capture_default_str();
  app.add_option("--speed-world", f.speed_world, "speed mode: the world")->capture_default_str();
  app.add_option("--resolutions", f.resolutions_text,
                 "speed mode: map resolutions in metres, 'world' = the scenario's")
      ->capture_default_str();
  app.add_option("--repeats", f.repeats, "speed mode: flights per resolution")->capture_default_str();
  app.add_option("--preset", f.preset, "speed mode: lidar preset (os1-64, os1-128, vlp-16)")
      ->capture_default_str();
  app.add_option("--worlds-dir", settings.worlds_dir, "directory of the scenario files")
      ->capture_default_str();
  app.add_option("--best-known-dir", settings.best_dir, "directory of <world>.json best-known costs")
      ->capture_default_str();
  app.add_option("--planner", settings.planner,
                 "the planner (default: each scenario's planner.name, rrt-rope when it names "
                 "none), one of: " + plannerList());
  app.add_option("--threads", settings.threads, "lidar and mapping threads, 0 = all cores")
      ->capture_default_str();
  app.add_option("--out", settings.out_dir,
                 "speed mode: outputs and renders, OUT/<world>_res<r>_rep<k>/")
      ->capture_default_str();
  app.add_option("--shard", f.shard_text,
                 "seeds mode: fly only the K-th of N slices of the seeds (seed - FIRST = K-1 mod "
                 "N), so that N processes or cluster jobs share a soak; merge their --csv files "
                 "with --merge");
  app.add_option("--merge", f.merge_files,
                 "print the seeds table of the --csv files of earlier seeds runs (the shards of "
                 "one soak) instead of flying")
      ->expected(1, -1);
  app.add_option("--csv", f.csv_path, "write one line per run here");
  app.add_option("--budget", f.budget_s,
                 "wall-clock budget in seconds: no flight starts after it (0 = none); the tables "
                 "cover the flights flown and say so")
      ->capture_default_str();
}

void checkFlags(CLI::App& app, const Settings& settings, const BenchFlags& f) {
  checkUnsignedFlag(app, "--seeds", 1'000'000);
  checkUnsignedFlag(app, "--first-seed",
                    std::numeric_limits<std::uint64_t>::max() - std::max<std::size_t>(f.seeds, 1));
  checkFlag(app, "--repeats", f.repeats, Range{1.0, 1000.0, ""});
  checkFlag(app, "--threads", settings.threads, limits::kThreads);
  checkFlag(app, "--budget", f.budget_s, Range{0.0, limits::kTimeLimit_s.max, "s"});
  if (f.speed && f.seeds > 0) {
    throw InputError("", "--speed", "with --seeds " + std::to_string(f.seeds), "choose one mode");
  }
  if (app.count("--seeds") > 0 && f.seeds == 0) {
    throw InputError("", "--seeds", "0", "must be at least 1");
  }
  if (f.repeats < 1) throw InputError("", "--repeats", std::to_string(f.repeats), "must be >= 1");
  if (settings.threads < 0) {
    throw InputError("", "--threads", std::to_string(settings.threads), "must be >= 0");
  }
  if (!settings.planner.empty()) checkPlannerName(settings.planner);
  if (!std::isfinite(f.budget_s) || f.budget_s < 0.0) {
    throw InputError("", "--budget", std::to_string(f.budget_s), "must be >= 0 and finite");
  }
}

// Each world's best-known return cost, and where it came from.
struct BestKnown {
  std::vector<std::optional<double>> cost;
  std::vector<std::string> source;

  BestKnown() = default;
  BestKnown(const Settings& settings, const std::vector<std::string>& worlds) {
    for (const auto& w : worlds) add(settings, w);
  }
  void add(const Settings& settings, const std::string& world) {
    const fs::path file = fs::path(settings.best_dir) / (world + ".json");
    cost.push_back(readBestKnown(file));
    source.push_back(cost.back() ? file.string() + " (cost_m)"
                                 : "none (" + file.string() + " missing)");
  }
};

// --merge: the seeds table of earlier runs' CSVs.
int mergeMode(const Settings& settings, const BenchFlags& f) {
  const std::vector<Run> runs = readSeedRuns(f.merge_files);
  std::vector<std::string> worlds;
  for (const auto& r : runs) {
    if (std::find(worlds.begin(), worlds.end(), r.world) == worlds.end()) worlds.push_back(r.world);
  }
  const BestKnown best(settings, worlds);
  printSeedsTable(runs, worlds, best.cost, best.source,
                  std::to_string(runs.size()) + " flights merged from " +
                      std::to_string(f.merge_files.size()) + " files",
                  std::cout);
  return int{kExitOk};
}

// --budget: no flight starts once it is spent.
class Budget {
 public:
  explicit Budget(double budget_s) : budget_s_(budget_s) {}
  [[nodiscard]] bool over() const {
    return budget_s_ > 0.0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() >=
               budget_s_;
  }

 private:
  double budget_s_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

std::string yamlOf(const Settings& settings, const std::string& name) {
  const fs::path p = fs::path(settings.worlds_dir) / (name + ".yaml");
  if (!fs::exists(p)) throw InputError(p.string(), "--worlds", name, "no such scenario file");
  return p.string();
}

// --resolutions, largest first, each once ('world' = the scenario's).
std::vector<double> parseResolutions(const std::string& text, const Scenario& scenario) {
  std::vector<double> resolutions;
  for (const auto& t : splitList(text)) {
    if (t == "world") {
      resolutions.push_back(scenario.map.resolution_m);
      continue;
    }
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0' || !std::isfinite(v) || v <= 0.0) {
      throw InputError("", "--resolutions", t, "must be 'world' or a positive number");
    }
    checkRange(limits::kMapResolution_m, v, t, "", "--resolutions");
    resolutions.push_back(v);
  }
  if (resolutions.empty()) throw InputError("", "--resolutions", text, "is empty");
  std::sort(resolutions.begin(), resolutions.end(), std::greater<>());
  resolutions.erase(std::unique(resolutions.begin(), resolutions.end()), resolutions.end());
  return resolutions;
}

// After a flight: its peak memory, the run kept and written to the CSV, the progress moved on.
void keep(Run r, std::vector<Run>& runs, std::optional<AtomicFile>& csv_file,
          const Settings& settings, Progress& progress, double& done) {
  r.rss_mb = trimmedResidentMiB();
  runs.push_back(std::move(r));
  if (csv_file) writeCsvLine(csv_file->stream(), runs.back(), settings);
  done += 1.0;
  progress.update(done);
}

// Speed mode: one world at each resolution, --repeats times.
int speedMode(const Settings& settings, const BenchFlags& f, std::optional<AtomicFile>& csv_file,
              const Budget& budget) {
  LoadedScenario loaded = loadScenarioWithWorld(yamlOf(settings, f.speed_world));
  const std::vector<double> resolutions = parseResolutions(f.resolutions_text, loaded.scenario);
  try {
    (void)rope::sim::lidarPreset(f.preset);
  } catch (const std::exception& e) {
    throw InputError("", "--preset", f.preset, e.what());
  }
  std::vector<Run> runs;
  Progress progress("rope_bench_fly speed", static_cast<double>(resolutions.size()) * f.repeats);
  double done = 0.0;
  int flown_repeats = 0;
  for (int k = 1; k <= f.repeats && !budget.over(); ++k) {
    ++flown_repeats;
    // Resolutions interleaved per repeat, so that machine load affects them alike.
    for (const double res : resolutions) {
      Scenario s = loaded.scenario;
      s.map.resolution_m = res;
      s.lidar.preset = f.preset;
      Run r;
      r.mode = "speed";
      r.seed = s.planner.seed;
      r.repeat = k;
      std::ostringstream dir;
      dir << f.speed_world << "_res" << res << "_rep" << k;
      r = flyOnce(settings, s, loaded.world, f.speed_world, r,
                  (fs::path(settings.out_dir) / dir.str()).string(), progress, done);
      keep(std::move(r), runs, csv_file, settings, progress, done);
    }
  }
  progress.finish();
  if (flown_repeats < f.repeats) {
    std::cout << "budget of " << f.budget_s << " s reached: " << flown_repeats << " of "
              << f.repeats << " repeats flown\n";
  }
  if (csv_file) csv_file->commit();
  printSpeedTable(runs, resolutions, f.speed_world, std::cout);
  std::cout << "outputs and renders in " << settings.out_dir << "\n";
  return int{kExitOk};
}

// Seeds mode: every world for each seed of this shard.
int seedsMode(const Settings& settings, const BenchFlags& f,
              std::pair<std::uint64_t, std::uint64_t> shard, std::optional<AtomicFile>& csv_file,
              const Budget& budget) {
  const auto worlds = splitList(f.worlds_text);
  if (worlds.empty()) throw InputError("", "--worlds", f.worlds_text, "is empty");
  std::vector<LoadedScenario> loaded;
  BestKnown best;
  for (const auto& w : worlds) {
    loaded.push_back(loadScenarioWithWorld(yamlOf(settings, w)));
    best.add(settings, w);
  }
  std::vector<Run> runs;
  Progress progress("rope_bench_fly seeds",
                    static_cast<double>(worlds.size() * (f.seeds + shard.second - 1) / shard.second));
  double done = 0.0;
  // Worlds interleaved per seed, so that a budget cut leaves every world the same seeds.
  const std::uint64_t first = f.first_seed;
  std::size_t flown_seeds = 0;
  std::size_t shard_seeds = 0;
  for (std::uint64_t seed = first; seed < first + f.seeds; ++seed) {
    shard_seeds += (seed - first) % shard.second == shard.first - 1 ? 1 : 0;
  }
  for (std::uint64_t seed = first; seed < first + f.seeds && !budget.over(); ++seed) {
    if ((seed - first) % shard.second != shard.first - 1) continue;
    ++flown_seeds;
    for (std::size_t w = 0; w < worlds.size(); ++w) {
      Run r;
      r.mode = "seeds";
      r.seed = seed;
      r = flyOnce(settings, loaded[w].scenario, loaded[w].world, worlds[w], r, "", progress, done);
      keep(std::move(r), runs, csv_file, settings, progress, done);
    }
  }
  progress.finish();
  if (flown_seeds < shard_seeds) {
    std::cout << "budget of " << f.budget_s << " s reached: " << flown_seeds << " of "
              << shard_seeds << " seeds flown\n";
  }
  if (csv_file) csv_file->commit();
  std::string title =
      "seeds " + std::to_string(first) + ".." + std::to_string(first + f.seeds - 1);
  if (shard.second > 1) {
    title += ", shard " + std::to_string(shard.first) + "/" + std::to_string(shard.second) +
             " (" + std::to_string(flown_seeds) + " seeds)";
  }
  printSeedsTable(runs, worlds, best.cost, best.source, title, std::cout);
  return int{kExitOk};
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rope::sim;
  CLI::App app{
      "Benchmarks the closed-loop mission (explore, map, plan home, fly home, every step checked "
      "on the true mesh). --speed (default): median wall time, simulated time, real-time factor, "
      "the wall-time split and the report rendering time of one world at several map "
      "resolutions. --seeds N: successes, contacts, clearance and return cost per world over "
      "seeds 1..N. Tables on stdout, one CSV line per run with --csv."};
  Settings settings;
  settings.worlds_dir = std::string(ROPE_SOURCE_DIR) + "/worlds";
  settings.best_dir = std::string(ROPE_SOURCE_DIR) + "/worlds/best_known";
  settings.out_dir = std::string(ROPE_BINARY_DIR) + "/bench_fly";
  BenchFlags f;
  addFlags(app, settings, f);
  if (const auto code = parseCommandLine(app, argc, argv, "rope_bench_fly")) return *code;

  return runMain("rope_bench_fly", [&]() {
    // An earlier run's CSV goes first: a run that fails leaves none.
    if (!f.csv_path.empty()) {
      removeStaleOutputs(fs::path(f.csv_path).parent_path(), {fs::path(f.csv_path).filename().c_str()});
    }
    checkFlags(app, settings, f);
    if (!f.merge_files.empty()) return mergeMode(settings, f);
    if (f.seeds > 0 && f.first_seed > std::numeric_limits<std::uint64_t>::max() - f.seeds) {
      throw InputError("", "--first-seed", std::to_string(f.first_seed),
                       "with --seeds " + std::to_string(f.seeds) + " runs past the largest seed");
    }
    std::pair<std::uint64_t, std::uint64_t> shard{1, 1};
    if (!f.shard_text.empty()) {
      if (f.seeds == 0) throw InputError("", "--shard", f.shard_text, "needs --seeds");
      shard = parseShard(f.shard_text);
    }
    const Budget budget(f.budget_s);
    // Written whole at the end (atomic_file.h): a run cut short leaves no half CSV.
    std::optional<AtomicFile> csv_file;
    if (!f.csv_path.empty()) {
      csv_file.emplace(f.csv_path);
      writeCsvHeader(csv_file->stream());
    }
    if (f.seeds == 0) return speedMode(settings, f, csv_file, budget);
    return seedsMode(settings, f, shard, csv_file, budget);
  });
}
