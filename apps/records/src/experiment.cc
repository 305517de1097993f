#include "rope/records/experiment.h"

#include "rope/sim/core/errors.h"

#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace rope::sim {

namespace fs = std::filesystem;
using rope::planner::PlannerStatus;
using rope::planner::Vec3;

std::optional<Vec3> nearestFree(const rope::planner::CollisionChecker& c, const Vec3& p,
                                double max_m) {
  if (c.isFree(p)) return p;
  const int n = static_cast<int>(std::ceil(max_m / 0.1));
  std::optional<Vec3> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int i = -n; i <= n; ++i) {
    for (int j = -n; j <= n; ++j) {
      for (int k = -n; k <= n; ++k) {
        const Vec3 q = p + 0.1 * Vec3(i, j, k);
        const double d = (q - p).norm();
        if (d <= max_m && d < best_d && c.isFree(q) && c.clearance_m(q) >= 0.1) {
          best = q;
          best_d = d;
        }
      }
    }
  }
  return best;
}

std::string fileFnv1a64(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "", "cannot be read");
  std::uint64_t h = 1469598103934665603ull;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    for (std::streamsize k = 0; k < in.gcount(); ++k) {
      h ^= static_cast<unsigned char>(buf[k]);
      h *= 1099511628211ull;
    }
  }
  std::ostringstream out;
  out << std::hex << std::setw(16) << std::setfill('0') << h;
  return out.str();
}

BenchWorld loadBenchWorld(const std::string& name, const fs::path& worlds_dir,
                          const fs::path& map_dir, const fs::path& rope_map_binary,
                          std::ostream& log) {
  BenchWorld w;
  w.name = name;
  const fs::path yaml = worlds_dir / (name + ".yaml");
  w.scenario_file = yaml.string();
  w.scenario = parseScenario(yaml.string());
  const fs::path bt = map_dir / name / "map.bt";
  w.map_file = bt.string();
  if (!fs::exists(bt)) {
    if (rope_map_binary.empty() || !fs::exists(rope_map_binary)) {
      throw InputError(bt.string(), "--map-dir", map_dir.string(),
                       "map missing and no rope_map binary next to this one to build it");
    }
    log << name << ": building " << bt << " with rope_map\n";
    const std::string cmd = rope_map_binary.string() + " --world '" + yaml.string() + "' --out '" +
                            (map_dir / name).string() + "' >/dev/null";
    if (std::system(cmd.c_str()) != 0 || !fs::exists(bt)) {
      throw InputError(bt.string(), "--map-dir", map_dir.string(), "rope_map failed");
    }
  }
  w.map_hash = fileFnv1a64(bt);
  PlanningMapOptions mo;
  mo.radius_m = w.scenario.uav.radius_m;
  mo.margin_m = w.scenario.uav.safety_margin_m;
  mo.unknown_is_blocked = w.scenario.map.unknown_is_blocked;
  const auto load0 = std::chrono::steady_clock::now();
  w.map = PlanningMap::load(bt.string(), mo);
  const double load_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - load0).count();
  {
    const auto& st = w.map->stats();
    const Vec3 size = w.map->bounds().size_m();
    const double box_cells = size.x() * size.y() * size.z() / std::pow(w.map->resolution_m(), 3);
    log << name << ": planning map read and built in " << load_s << " s: " << st.known_blocks
        << " known and " << st.distance_blocks << " distance blocks of 16^3 voxels, "
        << st.bytes / (1024.0 * 1024.0) << " MiB (the bounding box holds " << box_cells / 1e6
        << " M voxels), distances capped at " << w.map->max_distance_m() << " m\n";
  }
  const auto snap = [&](const Vec3& p, const char* field) {
    const auto q = nearestFree(w.checker(), p, 1.0);
    if (!q) {
      throw InputError(yaml.string(), field, "", "blocked in the map, no free point within 1 m");
    }
    if (*q != p) {
      log << name << ": " << field << " (" << p.transpose() << ") is blocked in the map; using ("
          << q->transpose() << "), " << (*q - p).norm() << " m away\n";
    }
    return *q;
  };
  w.start = snap(w.scenario.mission_end, "mission_end");
  w.goal = snap(w.scenario.home, "home");
  return w;
}

PlannerStatus plannerStatusFromString(const std::string& name) {
  for (const auto s : {PlannerStatus::kExact, PlannerStatus::kTimeout, PlannerStatus::kInvalidStart,
                       PlannerStatus::kInvalidGoal, PlannerStatus::kUncertified}) {
    if (name == rope::planner::toString(s)) return s;
  }
  throw std::invalid_argument("unknown planner status '" + name + "'");
}

namespace {

constexpr const char* kColumns[] = {"experiment",
                                    "world",
                                    "method",
                                    "param",
                                    "value",
                                    "seed",
                                    "status",
                                    "cost_m",
                                    "cost_found_m",
                                    "find_s",
                                    "shorten_s",
                                    "total_s",
                                    "iterations",
                                    "samples",
                                    "point_checks",
                                    "segment_checks",
                                    "shorten_segment_checks",
                                    "nodes_a_found",
                                    "nodes_b_found",
                                    "nodes_a",
                                    "nodes_b",
                                    "waypoints_found",
                                    "waypoints",
                                    "shortcuts",
                                    "shorten_passes",
                                    "node_limit_reached",
                                    "stopped_shortening"};
constexpr std::size_t kColumnCount = sizeof kColumns / sizeof kColumns[0];

std::string real(double v) {
  std::ostringstream o;
  o << std::setprecision(17) << v;
  return o.str();
}

void checkName(const std::string& field, const std::string& v) {
  if (v.find_first_of(",\"\n\r") != std::string::npos) {
    throw std::invalid_argument("runs CSV: " + field + " '" + v +
                                "' holds a comma, a quote or a newline");
  }
}

}  // namespace

std::string runsCsvHeader() {
  std::string h;
  for (std::size_t i = 0; i < kColumnCount; ++i) {
    if (i) h += ',';
    h += kColumns[i];
  }
  return h;
}

void writeRunsCsv(std::ostream& out, const std::vector<RunRecord>& runs) {
  out << runsCsvHeader() << "\n";
  for (const auto& r : runs) {
    checkName("experiment", r.experiment);
    checkName("world", r.world);
    checkName("method", r.method);
    checkName("param", r.param);
    const auto& s = r.stats;
    out << r.experiment << ',' << r.world << ',' << r.method << ',' << r.param << ','
        << real(r.value) << ',' << r.seed << ',' << rope::planner::toString(r.status) << ','
        << real(s.cost_m) << ',' << real(s.cost_found_m) << ',' << real(s.find_s) << ','
        << real(s.shorten_s) << ',' << real(r.total_s) << ',' << s.iterations << ',' << s.samples
        << ',' << s.point_checks << ',' << s.segment_checks << ',' << s.shorten_segment_checks
        << ',' << s.nodes_a_found << ',' << s.nodes_b_found << ',' << s.nodes_a << ',' << s.nodes_b
        << ',' << s.waypoints_found << ',' << s.waypoints << ',' << s.shortcuts << ','
        << s.shorten_passes << ',' << (s.node_limit_reached ? 1 : 0) << ','
        << (s.stopped_shortening ? 1 : 0) << "\n";
  }
}

namespace {

// The comma-separated fields of a CSV line (no quoting: writeRunsCsv writes none).
std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> f;
  std::size_t pos = 0;
  while (true) {
    const auto comma = line.find(',', pos);
    f.push_back(line.substr(pos, comma - pos));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return f;
}

// Reads one line's fields in column order, naming the file, line and column of a bad value.
struct FieldReader {
  const std::vector<std::string>& f;
  const std::string& file;
  const std::string& where;
  std::size_t col = 0;

  std::string field() const { return where + ", column " + kColumns[col]; }
  double num() {
    const std::string& v = f[col];
    const std::string name = field();
    ++col;
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0') throw InputError(file, name, v, "expected a number");
    return d;
  }
  std::uint64_t u64() {
    const std::string& v = f[col];
    const std::string name = field();
    ++col;
    char* end = nullptr;
    errno = 0;
    const unsigned long long u = std::strtoull(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || errno != 0 || v[0] == '-') {
      throw InputError(file, name, v, "expected a non-negative integer");
    }
    return static_cast<std::uint64_t>(u);
  }
};

// The record of one line (line_no counts from 1, the header).
RunRecord parseRunLine(const std::string& line, const std::string& file, std::size_t line_no) {
  const std::vector<std::string> f = splitFields(line);
  const std::string where = "line " + std::to_string(line_no);
  if (f.size() != kColumnCount) {
    throw InputError(file, where, std::to_string(f.size()) + " columns",
                     "expected " + std::to_string(kColumnCount));
  }
  FieldReader in{f, file, where};
  RunRecord r;
  for (std::string* name : {&r.experiment, &r.world, &r.method, &r.param}) {
    // What writeRunsCsv refuses to write is refused here too ('\r' and '"'; ',' and '\n'
    // cannot be in a field).
    if (f[in.col].find_first_of("\"\r") != std::string::npos) {
      throw InputError(file, in.field(), f[in.col], "holds a quote or a carriage return");
    }
    *name = f[in.col++];
  }
  r.value = in.num();
  r.seed = in.u64();
  try {
    r.status = plannerStatusFromString(f[in.col]);
  } catch (const std::invalid_argument&) {
    throw InputError(file, where + ", column status", f[in.col], "unknown status");
  }
  ++in.col;
  auto& s = r.stats;
  s.cost_m = in.num();
  s.cost_found_m = in.num();
  s.find_s = in.num();
  s.shorten_s = in.num();
  r.total_s = in.num();
  for (std::uint64_t* u :
       {&s.iterations, &s.samples, &s.point_checks, &s.segment_checks, &s.shorten_segment_checks,
        &s.nodes_a_found, &s.nodes_b_found, &s.nodes_a, &s.nodes_b, &s.waypoints_found,
        &s.waypoints, &s.shortcuts, &s.shorten_passes}) {
    *u = in.u64();
  }
  s.node_limit_reached = in.u64() != 0;
  s.stopped_shortening = in.u64() != 0;
  return r;
}

}  // namespace

std::vector<RunRecord> readRunsCsv(std::istream& in, const std::string& file) {
  std::string line;
  if (!std::getline(in, line)) throw InputError(file, "header", "", "empty file");
  if (line != runsCsvHeader()) {
    throw InputError(file, "header", line.substr(0, 80), "not a runs CSV of this version");
  }
  std::vector<RunRecord> runs;
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    runs.push_back(parseRunLine(line, file, line_no));
  }
  return runs;
}

}  // namespace rope::sim
