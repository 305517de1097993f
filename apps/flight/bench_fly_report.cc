#include "bench_fly_report.h"

#include "bench_stats.h"

#include "rope/sim/core/errors.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <utility>

namespace rope::sim::bench_fly {
namespace {

using bench::median;
using bench::quantile;

// Quotes a CSV field when it holds a comma, a quote or a line break.
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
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

// The columns of a CSV header, by name. @throws InputError when one the seeds table needs is
// missing.
std::map<std::string, std::size_t> seedColumns(const std::string& file,
                                               const std::vector<std::string>& header) {
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* need :
       {"mode", "world", "seed", "success", "exit_code", "collisions", "min_clearance_m",
        "plan_status", "cost_m", "find_s", "shorten_s", "replans", "wall_s", "failure"}) {
    if (!col.count(need)) {
      throw InputError(file, std::string("column ") + need, "", "not a rope_bench_fly CSV");
    }
  }
  return col;
}

// The seeds-mode run of fields `f` (line `row` of `file`); `seen` holds the worlds and seeds met.
Run seedRun(const std::string& file, std::size_t row, const std::vector<std::string>& f,
            std::map<std::string, std::size_t>& col,
            std::set<std::pair<std::string, std::uint64_t>>& seen) {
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
    throw InputError(file, "line " + std::to_string(row) + " seed", f[col["seed"]], "not a seed");
  }
  r.seed = static_cast<std::uint64_t>(seed);
  if (!seen.emplace(r.world, r.seed).second) {
    throw InputError(file, "line " + std::to_string(row),
                     r.world + " seed " + std::to_string(r.seed),
                     "this flight is in another merged file too");
  }
  r.success = f[col["success"]] == "1";
  r.exit_code = static_cast<int>(number("exit_code"));
  r.collisions = static_cast<int>(number("collisions"));
  // A CSV without the left_region column (written before it existed) counts none.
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
  return r;
}

std::string shortFailure(const Run& r) {
  std::string s = r.failure.empty() ? "(no failure text)" : r.failure;
  s += " [exit " + std::to_string(r.exit_code) + ", plan " + r.plan_status + ", " +
       std::to_string(r.collisions) + " contacts]";
  return s;
}

// The figures of each world's runs, one row a world.
void printSeedsRows(const std::vector<Run>& runs, const std::vector<std::string>& worlds,
                    const std::vector<std::optional<double>>& best, std::ostream& out) {
  out << std::left << std::setw(8) << "world" << std::right << std::setw(8) << "success"
      << std::setw(10) << "contacts" << std::setw(14) << "min clear m" << std::setw(12)
      << "cost med m" << std::setw(12) << "cost max m" << std::setw(11) << "best m" << std::setw(13)
      << "above best %" << std::setw(10) << "find ms" << std::setw(12) << "shorten ms"
      << std::setw(9) << "replans" << std::setw(10) << "wall s"
      << "\n";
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
}

// The totals over every world, and the closest the UAV came to the mesh.
void printSeedsTotals(const std::vector<Run>& runs, std::ostream& out) {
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
}

// Each world's three seeds that came closest to the mesh.
void printClosestSeeds(const std::vector<Run>& runs, const std::vector<std::string>& worlds,
                       std::ostream& out) {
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
}

}  // namespace

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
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
      << r.exit_code << ',' << r.collisions << ',' << num(r.min_clearance_m) << ',' << r.plan_status
      << ',' << num(r.cost_m) << ',' << num(r.cost_found_m) << ',' << num(r.find_s) << ','
      << num(r.shorten_s) << ',' << r.plans << ',' << r.replans << ',' << num(r.return_length_m)
      << ',' << num(r.flight_time_s) << ',' << num(r.timing.wall_s) << ','
      << num(r.timing.wall_s > 0.0 ? r.flight_time_s / r.timing.wall_s : kNaN) << ','
      << num(r.timing.lidar_s) << ',' << num(r.timing.mapping_s) << ','
      << num(r.timing.planning_map_s) << ',' << num(r.timing.planning_s) << ','
      << num(r.timing.truth_s) << ',' << num(r.render_s) << ',' << num(r.outputs_s) << ','
      << r.sweeps << ',' << r.rays << ',' << fmt(r.rss_mb, 0) << ',' << r.left_region << ','
      << csvField(r.failure) << '\n';
}

std::vector<Run> readSeedRuns(const std::vector<std::string>& files) {
  std::vector<Run> runs;
  std::set<std::pair<std::string, std::uint64_t>> seen;
  for (const auto& file : files) {
    std::ifstream in(file);
    if (!in) throw InputError(file, "--merge", file, "cannot read the CSV file");
    std::string line;
    std::getline(in, line);
    const auto header = csvFields(line);
    std::map<std::string, std::size_t> col = seedColumns(file, header);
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
      runs.push_back(seedRun(file, row, f, col, seen));
    }
  }
  return runs;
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
  printSeedsRows(runs, worlds, best, out);
  out << "cost: the return plan from mission_end (first plan), over runs where it is exact; "
         "find/shorten: the same plans; min clear: centre to true mesh over all runs\n";
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    out << worlds[w] << " best-known: " << best_source[w] << "\n";
  }
  printSeedsTotals(runs, out);
  printClosestSeeds(runs, worlds, out);
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    for (const auto& r : runs) {
      if (r.world == worlds[w] && !r.success) {
        out << "  " << worlds[w] << " seed " << r.seed << " FAILED: " << shortFailure(r) << "\n";
      }
    }
  }
}

}  // namespace rope::sim::bench_fly
