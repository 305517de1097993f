#include "rope/sim/scenario/delta_model.h"

#include "rope/sim/core/errors.h"
#include "rope/sim/core/limits.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

namespace rope::sim {

namespace {

std::string text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

}  // namespace

DeltaModelFile readDeltaModel(const std::string& file, const std::string& planner_name) {
  const auto fail = [&file](const std::string& field, const std::string& value,
                            const std::string& problem) -> void {
    throw InputError(file, field, value, problem);
  };
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) fail("", "", "delta model file not found");
  if (std::filesystem::is_directory(file, ec)) fail("", "", "delta model path is a directory");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    fail("", "", "delta model file cannot be opened for reading");
  } catch (const YAML::Exception& e) {
    fail("", "", std::string("not valid JSON: ") + e.what());
  }
  if (!root.IsMap()) fail("", text(root), "expected a JSON object at the top level");
  const YAML::Node format = root["format"];
  if (!format.IsDefined() || !format.IsScalar() || format.Scalar() != "rope-delta-model") {
    fail("format", format.IsDefined() ? text(format) : "", "expected \"rope-delta-model\"");
  }
  const YAML::Node version = root["version"];
  if (!version.IsDefined() || !version.IsScalar() || version.Scalar() != "1") {
    fail("version", version.IsDefined() ? text(version) : "", "expected 1");
  }
  const YAML::Node points = root["points"];
  if (!points.IsDefined() || !points.IsSequence() || points.size() == 0) {
    fail("points", points.IsDefined() ? text(points) : "", "expected a non-empty list");
  }
  if (points.size() > 10'000) {
    fail("points", std::to_string(points.size()) + " points", "more than 10000 points");
  }
  DeltaModelFile out;
  std::set<std::string> planners;
  // (planner, distance, speed) -> point
  std::map<std::tuple<std::string, double, double>, std::size_t> seen;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string at = "points[" + std::to_string(i) + "]";
    const YAML::Node p = points[i];
    if (!p.IsMap()) fail(at, text(p), "expected an object");
    const auto number = [&](const char* key) {
      const std::string field = at + "." + key;
      const YAML::Node n = p[key];
      if (!n.IsDefined() || n.IsNull()) fail(field, "", "missing field");
      double v = std::nan("");
      try {
        if (n.IsScalar()) v = n.as<double>();
      } catch (const YAML::Exception&) {}
      if (!(std::isfinite(v) && v > 0.0)) fail(field, text(n), "expected a finite number > 0");
      return v;
    };
    std::string planner = "rrt-rope";
    if (const YAML::Node n = p["planner"]; n.IsDefined()) {
      if (!n.IsScalar() || n.Scalar().empty()) {
        fail(at + ".planner", text(n), "expected a planner name");
      }
      planner = n.Scalar();
    }
    planners.insert(planner);
    planner::DeltaModel::Point q;
    q.distance_m = number("distance_m");
    q.speed_mps = number("speed_mps");
    q.delta_m = number("delta_m");
    checkRange(limits::kDelta_m, q.delta_m, text(p["delta_m"]), file, at + ".delta_m");
    if (const auto [it, fresh] = seen.emplace(std::tuple{planner, q.distance_m, q.speed_mps}, i);
        !fresh) {
      fail(at, text(p),
           "the same planner, distance_m and speed_mps as points[" + std::to_string(it->second) +
               "]");
    }
    if (planner == planner_name) out.model.points.push_back(q);
  }
  out.model.validate();  // the planner's own check (the same rules)
  for (const auto& name : planners) out.planners += (out.planners.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace rope::sim
