// rope_bench_ompl: RRTRope against OMPL's RRTConnect + PathSimplifier::simplifyMax (and
// RRTConnect + ropeShortcutPath) on the box worlds of box_worlds.h, on OMPL's own spaces and
// checkers. For each world and method, many runs (each with fresh samplers drawn from one
// ompl::RNG::setSeed per process): median path length, median wall time (search plus
// simplification) and the share of runs whose path is exact and passes PathGeometric::check().
//
// Times are the CPU time of the planning thread (the machine may be shared; the wall time is
// printed too), from the start of the search to the end of the simplification, and the time limit
// (--time-limit, default 10 s) is on the same clock, for both phases of every method. The state
// validity checks of each run are counted too (work that the machine's load does not change).
//
// Usage: rope_bench_ompl [--worlds point3d,se3] [--methods rrtrope,rrtconnect-simplifymax]
//                        [--runs N] [--time-limit S] [--seed N] [--delta-fraction F]
//                        [--rope-rounds N] [--rope-convergence R] [--rope-full-passes 0|1]
//                        [--csv FILE]
// Methods: rrtrope (the default: rope, taut step, restarts when the escape test says they can
// pay), rrtrope-fast (taut 0, restarts 0: the rope alone), rrtconnect-simplifymax (the
// reference of the ratios), rrtconnect-rope (RRTConnect + ropeShortcutPath), rrtrope-noshorten
// (the search alone), rrtrope-wholebranch
// and rrtrope-wholebranch-noshorten (extend_to_obstacle off: the paper's all-or-nothing
// branches). --delta-fraction sets
// the rope's delta to that fraction of the space's maximum extent (default: defaultDelta).
// --rope-rounds, --rope-convergence and --rope-full-passes set RopeSimplifierOptions'
// max_rounds, convergence_ratio and (1: off) later_rounds_corners_only.
// One CSV line per run (world,method,run,status,valid,cost,cpu_s,wall_s,states,validity_checks),
// written whole.

#include "box_worlds.h"
#include "rope/geometric/rope_simplifier.h"
#include "rope/geometric/rrt_rope.h"

#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

struct Run {
  std::string world;
  std::string method;
  int run = 0;
  std::string status;
  bool valid = false;
  double cost = 0.0;
  double cpu_s = 0.0;   // search plus simplification, CPU time of the thread
  double wall_s = 0.0;  // the same in wall-clock time
  std::size_t states = 0;
  std::uint64_t validity_checks = 0;  // state validity checks, search plus simplification
};

// The reference is RRTConnect + simplifyMax: ratios are against it.
const std::string kReference = "rrtconnect-simplifymax";
const std::vector<std::string> kMethods = {"rrtrope",
                                           "rrtrope-fast",
                                           kReference,
                                           "rrtconnect-rope",
                                           "rrtrope-noshorten",
                                           "rrtrope-wholebranch",
                                           "rrtrope-wholebranch-noshorten"};

// CPU time of this thread: the machine may be shared, and wall time would then measure the
// neighbours too.
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// A limit on the thread's CPU time, for both phases of every method. The clock is a system call,
// so it is read every 32nd evaluation only (a few microseconds apart at most).
ob::PlannerTerminationCondition cpuLimit(double limit_s) {
  const double t0 = threadCpuSeconds();
  auto calls = std::make_shared<std::uint64_t>(0);
  auto fired = std::make_shared<bool>(false);
  return ob::PlannerTerminationCondition([t0, limit_s, calls, fired] {
    if (!*fired && (*calls)++ % 32 == 0) *fired = threadCpuSeconds() - t0 > limit_s;
    return *fired;
  });
}

Run runOnce(const std::string& world, const std::string& method, int index, double limit_s,
            double delta_fraction, const rope::geometric::RopeSimplifierOptions& rope_options) {
  auto problem = rope::geometric::worlds::makeProblem(world);
  og::SimpleSetup& ss = *problem.setup;
  const auto si = ss.getSpaceInformation();
  // Count the state validity checks: a measure of the work that the machine's load does not
  // change.
  auto checks = std::make_shared<std::uint64_t>(0);
  {
    const ob::StateValidityCheckerPtr inner = si->getStateValidityChecker();
    ss.setStateValidityChecker([inner, checks](const ob::State* s) {
      ++*checks;
      return inner->isValid(s);
    });
  }
  if (method.rfind("rrtrope", 0) == 0) {
    auto p = std::make_shared<rope::geometric::RRTRope>(si);
    p->setShorten(method.find("noshorten") == std::string::npos);
    p->setExtendToObstacle(method.find("wholebranch") == std::string::npos);
    if (method != "rrtrope") {  // the other variants are the rope alone (the fast settings)
      p->setTaut(false);
      p->setRestarts(0);
    }
    p->setSimplifierOptions(rope_options);
    if (delta_fraction > 0.0) p->setDelta(delta_fraction * si->getMaximumExtent());
    ss.setPlanner(p);
  } else {
    ss.setPlanner(std::make_shared<og::RRTConnect>(si));
  }
  ss.setup();
  Run r{world, method, index, "", false, 0.0, 0.0, 0.0, 0, 0};
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = threadCpuSeconds();
  const auto ptc = cpuLimit(limit_s);
  const ob::PlannerStatus status = ss.getPlanner()->solve(ptc);
  og::PathGeometric path(si);
  if (status == ob::PlannerStatus::EXACT_SOLUTION) {
    path = *ss.getProblemDefinition()->getSolutionPath()->as<og::PathGeometric>();
    if (method == "rrtconnect-simplifymax") {
      og::PathSimplifier simplifier(si, ss.getGoal());
      simplifier.simplifyMax(path);
    } else if (method == "rrtconnect-rope") {
      rope::geometric::RopeSimplifierOptions o = rope_options;
      if (delta_fraction > 0.0) o.delta = delta_fraction * si->getMaximumExtent();
      rope::geometric::ropeShortcutPath(path, ptc, o);
    }
  }
  r.cpu_s = threadCpuSeconds() - c0;
  r.validity_checks = *checks;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.status = status.asString();
  if (status == ob::PlannerStatus::EXACT_SOLUTION) {
    r.valid = path.check();
    r.cost = path.length();
    r.states = path.getStateCount();
  }
  return r;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

// Writes the CSV whole or not at all: to a temporary file next to it, checked and renamed into
// place; a device or a FIFO (nothing to rename over) is written directly, every step checked.
void writeCsv(const std::string& file, const std::vector<Run>& runs) {
  const std::filesystem::path target(file);
  std::error_code ec;
  const auto st = std::filesystem::status(target, ec);
  const bool special = std::filesystem::exists(st) && !std::filesystem::is_regular_file(st);
  if (std::filesystem::is_directory(st)) {
    throw std::runtime_error("--csv: '" + file + "' is a directory");
  }
  const std::filesystem::path tmp =
      special ? target : std::filesystem::path(target.string() + ".tmp");
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("--csv: cannot write '" + tmp.string() + "'");
    out << "world,method,run,status,valid,cost,cpu_s,wall_s,states,validity_checks\n"
        << std::setprecision(9);
    for (const Run& r : runs) {
      out << r.world << ',' << r.method << ',' << r.run << ',' << r.status << ','
          << (r.valid ? 1 : 0) << ',' << r.cost << ',' << r.cpu_s << ',' << r.wall_s << ','
          << r.states << ',' << r.validity_checks << '\n';
    }
    out.flush();
    out.close();
    if (!out) {
      if (!special) std::filesystem::remove(tmp, ec);
      throw std::runtime_error("--csv: write failed on '" + file + "'");
    }
  }
  if (!special) {
    std::filesystem::rename(tmp, target, ec);
    if (ec) {
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error("--csv: cannot rename into '" + file + "'");
    }
  }
}

constexpr const char* kUsage =
    "usage: rope_bench_ompl [--worlds LIST] [--methods LIST] [--runs N] [--time-limit S] "
    "[--seed N] [--delta-fraction F] [--rope-rounds N] [--rope-convergence R] "
    "[--rope-full-passes 0|1] [--csv FILE]\n";

int usage(const std::string& message) {
  std::cerr << "rope_bench_ompl: " << message << "\n" << kUsage;
  return 2;
}

int help() {
  std::cout
      << "Benchmarks rope::geometric::RRTRope against OMPL's RRTConnect + simplifyMax (and "
         "RRTConnect + ropeShortcutPath) on OMPL's own spaces and checkers (box worlds point2d, "
         "point3d, se2, se3): median cost, CPU time and validity over many runs.\n"
      << kUsage
      << "Methods: rrtrope, rrtrope-fast, rrtconnect-simplifymax, rrtconnect-rope, "
         "rrtrope-noshorten, "
         "rrtrope-wholebranch, rrtrope-wholebranch-noshorten.\n"
         "Exit codes: 0 done; 1 a run failed; 2 bad command line; 7 an output could not be "
         "written.\n";
  std::cout.flush();
  return std::cout ? 0 : 7;
}

// What the command line asks for.
struct BenchOptions {
  std::vector<std::string> worlds{"point3d", "se3"};
  int runs = 50;
  double limit_s = 10.0;
  unsigned long seed = 1;
  std::string csv;
  std::vector<std::string> methods{"rrtrope", kReference};
  double delta_fraction = 0.0;  // 0: the planner's default (rope::geometric::defaultDelta)
  rope::geometric::RopeSimplifierOptions rope_options;
};

// Parses and checks the command line; the message of the first bad argument, or nothing.
std::optional<std::string> parseArgs(int argc, char** argv, BenchOptions& o) {
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a.empty() || a[0] != '-' || a.size() < 3) return "unexpected argument '" + a + "'";
    if (k + 1 >= argc) return "missing value after '" + a + "'";
    const std::string v = argv[++k];
    char* end = nullptr;
    if (a == "--worlds") {
      o.worlds = splitList(v);
    } else if (a == "--runs") {
      const long n = std::strtol(v.c_str(), &end, 10);
      if (*end != '\0' || n < 1 || n > 100000) return "--runs: expected 1..100000, got '" + v + "'";
      o.runs = static_cast<int>(n);
    } else if (a == "--time-limit") {
      o.limit_s = std::strtod(v.c_str(), &end);
      if (*end != '\0' || !(o.limit_s > 0.0) || o.limit_s > 3600.0) {
        return "--time-limit: expected seconds in (0, 3600], got '" + v + "'";
      }
    } else if (a == "--seed") {
      o.seed = std::strtoul(v.c_str(), &end, 10);
      if (*end != '\0' || v.empty() || v[0] == '-') {
        return "--seed: expected a non-negative integer, got '" + v + "'";
      }
    } else if (a == "--delta-fraction") {
      o.delta_fraction = std::strtod(v.c_str(), &end);
      if (*end != '\0' || !(o.delta_fraction > 0.0) || o.delta_fraction > 1.0) {
        return "--delta-fraction: expected a fraction in (0, 1], got '" + v + "'";
      }
    } else if (a == "--rope-rounds") {
      const long n = std::strtol(v.c_str(), &end, 10);
      if (*end != '\0' || n < 1 || n > 1000)
        return "--rope-rounds: expected 1..1000, got '" + v + "'";
      o.rope_options.max_rounds = static_cast<std::uint32_t>(n);
    } else if (a == "--rope-convergence") {
      const double r = std::strtod(v.c_str(), &end);
      if (*end != '\0' || !(r >= 0.0) || r >= 1.0) {
        return "--rope-convergence: expected a ratio in [0, 1), got '" + v + "'";
      }
      o.rope_options.convergence_ratio = r;
    } else if (a == "--rope-full-passes") {
      if (v != "0" && v != "1") return "--rope-full-passes: expected 0 or 1, got '" + v + "'";
      o.rope_options.later_rounds_corners_only = v == "0";
    } else if (a == "--methods") {
      o.methods = splitList(v);
    } else if (a == "--csv") {
      o.csv = v;
    } else {
      return "unknown argument '" + a + "'";
    }
  }
  for (const auto& w : o.worlds) {
    if (!rope::geometric::worlds::isProblem(w)) {
      return "--worlds: unknown world '" + w + "' (known: point2d, point3d, se2, se3)";
    }
  }
  for (const auto& m : o.methods) {
    if (std::find(kMethods.begin(), kMethods.end(), m) == kMethods.end()) {
      std::string known;
      for (const auto& k : kMethods) known += (known.empty() ? "" : ", ") + k;
      return "--methods: unknown method '" + m + "' (known: " + known + ")";
    }
  }
  return std::nullopt;
}

void printHeader(const BenchOptions& o) {
  std::cout << "rope_bench_ompl: " << o.runs << " runs per world and method, time limit "
            << o.limit_s << " s, seed " << o.seed << "\n";
  std::cout << std::left << std::setw(10) << "world" << std::setw(24) << "method" << std::right
            << std::setw(10) << "valid" << std::setw(13) << "med. cost" << std::setw(12)
            << "med. cpu s" << std::setw(12) << "med. wall s" << std::setw(12) << "med. checks"
            << std::setw(12) << "cost ratio" << std::setw(12) << "cpu ratio"
            << "\n";
}

// Medians of one method's runs (the cost over the valid runs only).
struct Summary {
  double cost = 0.0;
  double cpu_s = 0.0;
  double wall_s = 0.0;
  double checks = 0.0;
  int valid = 0;
};

Summary summarise(const std::vector<Run>& runs) {
  std::vector<double> c;
  std::vector<double> t;
  std::vector<double> t_wall;
  std::vector<double> n_checks;
  Summary s;
  for (const Run& r : runs) {
    n_checks.push_back(static_cast<double>(r.validity_checks));
    t.push_back(r.cpu_s);
    t_wall.push_back(r.wall_s);
    if (r.valid) {
      c.push_back(r.cost);
      ++s.valid;
    }
  }
  s.cost = median(c);
  s.cpu_s = median(t);
  s.wall_s = median(t_wall);
  s.checks = median(n_checks);
  return s;
}

// Runs every method on world `w` (runs interleaved: run r of each method, then run r + 1),
// prints one line per method and appends the runs to `all`.
void benchWorld(const std::string& w, const BenchOptions& o, std::vector<Run>& all) {
  const std::vector<std::string>& methods = o.methods;
  std::vector<std::vector<Run>> per(methods.size());
  for (int r = 0; r < o.runs; ++r) {
    for (std::size_t m = 0; m < methods.size(); ++m) {
      per[m].push_back(runOnce(w, methods[m], r, o.limit_s, o.delta_fraction, o.rope_options));
      all.push_back(per[m].back());
    }
  }
  std::vector<Summary> med;
  for (const auto& runs : per) med.push_back(summarise(runs));
  const auto ref = static_cast<std::size_t>(std::find(methods.begin(), methods.end(), kReference) -
                                            methods.begin());
  for (std::size_t m = 0; m < methods.size(); ++m) {
    std::cout << std::left << std::setw(10) << w << std::setw(24) << methods[m] << std::right
              << std::setw(6) << med[m].valid << '/' << std::setw(3) << o.runs << std::fixed
              << std::setprecision(4) << std::setw(13) << med[m].cost << std::setw(12)
              << med[m].cpu_s << std::setw(12) << med[m].wall_s << std::setw(12)
              << std::setprecision(0) << med[m].checks << std::setprecision(4);
    if (ref < methods.size()) {
      std::cout << std::setw(12) << med[m].cost / med[ref].cost << std::setw(12)
                << med[m].cpu_s / med[ref].cpu_s;
    }
    std::cout << "\n";
    std::cout.unsetf(std::ios::fixed);
  }
}

}  // namespace

int main(int argc, char** argv) {
  BenchOptions o;
  for (int k = 1; k < argc; ++k) {
    if (std::string(argv[k]) == "--help" || std::string(argv[k]) == "-h") return help();
  }
  if (const auto error = parseArgs(argc, argv, o)) return usage(*error);
  // Before any OMPL object exists: the seed takes effect only then.
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(o.seed));
  std::vector<Run> all;
  printHeader(o);
  for (const auto& w : o.worlds) benchWorld(w, o, all);
  if (!o.csv.empty()) {
    try {
      writeCsv(o.csv, all);
    } catch (const std::exception& e) {
      std::cerr << "rope_bench_ompl: error: " << e.what() << "\n";
      return 7;
    }
  }
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0) {
    std::cerr << "rope_bench_ompl: error: standard output: write failed\n";
    return 7;
  }
  return 0;
}
