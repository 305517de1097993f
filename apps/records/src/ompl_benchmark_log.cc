#include "rope/records/ompl_benchmark_log.h"

#include <array>
#include <charconv>
#include <cmath>
#include <ostream>
#include <stdexcept>

namespace rope::sim {
namespace {

// OMPL 1.5.2: PlannerStatus(i).asString() for i in [0, TYPE_COUNT).
constexpr std::array<const char*, 9> kOmplStatus = {
    "Unknown status",       "Invalid start",  "Invalid goal", "Unrecognized goal type", "Timeout",
    "Approximate solution", "Exact solution", "Crash",        "Unknown status"};

[[noreturn]] void bad(const std::string& field, const std::string& value, const std::string& why) {
  throw std::invalid_argument("OMPL benchmark log: " + field + ": " + why + " (got '" + value +
                              "')");
}

void oneLine(const std::string& field, const std::string& v) {
  if (v.find_first_of("\r\n") != std::string::npos) bad(field, v, "must be one line");
}

void oneToken(const std::string& field, const std::string& v) {
  if (v.empty() || v.find_first_of(" \t\r\n") != std::string::npos) {
    bad(field, v, "must be one word, not empty");
  }
}

bool isIdentChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

// "words TYPE": words of [A-Za-z0-9_], TYPE in `types`.
void typedName(const std::string& field, const std::string& v,
               std::initializer_list<const char*> types) {
  const auto space = v.rfind(' ');
  if (space == std::string::npos || space == 0) bad(field, v, "expected 'name TYPE'");
  const std::string type = v.substr(space + 1);
  bool known = false;
  for (const char* t : types) known = known || type == t;
  if (!known) bad(field, v, "unknown type '" + type + "'");
  const std::string name = v.substr(0, space);
  if (name.front() == ' ' || name.back() == ' ' || name.find("  ") != std::string::npos ||
      (name.front() >= '0' && name.front() <= '9')) {
    bad(field, v,
        "a name is words of [A-Za-z0-9_] separated by one space, not starting with a digit");
  }
  for (const char c : name) {
    if (c != ' ' && !isIdentChar(c)) bad(field, v, "a name is words of [A-Za-z0-9_]");
  }
}

void multiLine(std::ostream& out, const std::string& field, const std::string& text) {
  std::size_t pos = 0;
  while (pos <= text.size()) {
    if (text.compare(pos, 4, "|>>>") == 0) bad(field, text, "a line may not start with '|>>>'");
    const auto nl = text.find('\n', pos);
    if (nl == std::string::npos) break;
    pos = nl + 1;
  }
  out << "<<<|\n" << text;
  if (!text.empty() && text.back() != '\n') out << '\n';
  out << "|>>>\n";
}

void value(const std::string& field, const std::string& v, const char* separators) {
  oneLine(field, v);
  if (v.find_first_of(separators) != std::string::npos) {
    bad(field, v, std::string("a value may not hold any of \"") + separators + "\"");
  }
}

}  // namespace

std::string omplReal(double v) {
  if (!std::isfinite(v)) return "";
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

int omplStatusIndex(rope::planner::PlannerStatus status) {
  using rope::planner::PlannerStatus;
  switch (status) {
    case PlannerStatus::kExact:
      return 6;
    case PlannerStatus::kTimeout:
      return 4;
    case PlannerStatus::kInvalidStart:
      return 1;
    case PlannerStatus::kInvalidGoal:
      return 2;
    case PlannerStatus::kUncertified:
      return 8;
  }
  return 0;
}

namespace {

// A planner's progress properties and series, one line per run.
void writeProgress(std::ostream& out, const OmplLogPlanner& p) {
  if (p.progress.size() != p.runs.size()) {
    bad("planner " + p.name + ": progress", std::to_string(p.progress.size()) + " runs",
        "expected one progress series per run (" + std::to_string(p.runs.size()) + ")");
  }
  out << p.progress_properties.size() << " progress properties for each run\n";
  for (const auto& r : p.progress_properties) {
    typedName("planner " + p.name + ": progress property", r, {"REAL", "INTEGER", "BOOLEAN"});
    out << r << "\n";
  }
  out << p.progress.size() << " runs\n";
  for (const auto& series : p.progress) {
    for (const auto& sample : series) {
      if (sample.size() != p.progress_properties.size()) {
        bad("planner " + p.name + ": progress sample", std::to_string(sample.size()) + " values",
            "expected one value per progress property");
      }
      for (const auto& v : sample) {
        value("planner " + p.name + ": progress value", v, ";,");
        out << v << ",";
      }
      out << ";";
    }
    out << "\n";
  }
}

// One planner's block: its common properties, run properties, runs and progress, then ".".
void writePlanner(std::ostream& out, const OmplLogPlanner& p) {
  if (p.name.empty()) bad("planner", p.name, "must not be empty");
  oneLine("planner", p.name);
  if (p.name == ".") bad("planner", p.name, "'.' ends a planner's data");
  out << p.name << "\n";
  out << p.common.size() << " common properties\n";
  for (const auto& [k, v] : p.common) {
    value("planner " + p.name + ": common property", k, ";=");
    value("planner " + p.name + ": common property " + k, v, ";");
    out << k << " = " << v << "\n";
  }
  out << p.run_properties.size() << " properties for each run\n";
  for (const auto& r : p.run_properties) {
    typedName("planner " + p.name + ": run property", r, {"REAL", "INTEGER", "BOOLEAN", "ENUM"});
    out << r << "\n";
  }
  out << p.runs.size() << " runs\n";
  for (const auto& row : p.runs) {
    if (row.size() != p.run_properties.size()) {
      bad("planner " + p.name + ": run", std::to_string(row.size()) + " values",
          "expected one value per run property (" + std::to_string(p.run_properties.size()) + ")");
    }
    for (std::size_t k = 0; k < row.size(); ++k) {
      value("planner " + p.name + ": " + p.run_properties[k], row[k], ";");
      out << row[k] << "; ";
    }
    out << "\n";
  }
  if (!p.progress_properties.empty()) writeProgress(out, p);
  out << ".\n";
}

// The experiment properties, "name TYPE = value" each.
void writeProperties(std::ostream& out, const std::vector<OmplLogExperimentProperty>& properties) {
  for (const auto& p : properties) {
    if (p.name.empty() || (p.name.front() >= '0' && p.name.front() <= '9')) {
      bad("experiment property", p.name, "a name is [A-Za-z0-9_], not starting with a digit");
    }
    for (const char c : p.name) {
      if (!isIdentChar(c)) bad("experiment property", p.name, "a name is [A-Za-z0-9_]");
    }
    typedName("experiment property " + p.name, p.name + " " + p.type,
              {"REAL", "INTEGER", "BOOLEAN", "TEXT"});
    oneLine("experiment property " + p.name, p.value);
    if (p.value.find(" = ") != std::string::npos) {
      bad("experiment property " + p.name, p.value, "a value may not hold ' = '");
    }
    out << p.name << " " << p.type << " = " << p.value << "\n";
  }
}

}  // namespace

void writeOmplBenchmarkLog(std::ostream& out, const OmplBenchmarkLog& log) {
  oneToken("library", log.library);
  oneToken("version", log.version);
  oneToken("experiment", log.experiment);
  oneToken("host", log.host);
  oneLine("date", log.date);
  for (const double v : {log.time_limit_s, log.memory_limit_mb, log.total_time_s}) {
    if (!std::isfinite(v)) bad("limits", omplReal(v), "must be finite");
  }
  out << log.library << " version " << log.version << "\n";
  out << "Experiment " << log.experiment << "\n";
  out << log.properties.size() << " experiment properties\n";
  writeProperties(out, log.properties);
  out << "Running on " << log.host << "\n";
  out << "Starting at " << log.date << "\n";
  multiLine(out, "setup", log.setup);
  multiLine(out, "cpu_info", log.cpu_info);
  out << log.seed << " is the random seed\n";
  out << omplReal(log.time_limit_s) << " seconds per run\n";
  out << omplReal(log.memory_limit_mb) << " MB per run\n";
  out << log.runs_per_planner << " runs per planner\n";
  out << omplReal(log.total_time_s) << " seconds spent to collect the data\n";
  out << "1 enum type\nstatus";
  for (const char* s : kOmplStatus) out << '|' << s;
  out << "\n";
  out << log.planners.size() << " planners\n";
  for (const auto& p : log.planners) writePlanner(out, p);
}

}  // namespace rope::sim
