#include "rope/sim/scenario_check.h"

#include "rope/sim/errors.h"

#include <algorithm>
#include <sstream>

namespace rope::sim {
namespace {

std::string str(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s << "[" << p.x() << ", " << p.y() << ", " << p.z() << "]";
  return s.str();
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

ScenarioCheck checkScenario(const Scenario& s, const MeshWorld& world) {
  ScenarioCheck check;
  const double clearance = s.clearance_m();
  check.required_clearance_m = clearance;
  const double cap = 4.0 * clearance;
  const auto box = world.bounds();
  const std::string need = "uav.radius_m + uav.safety_margin_m = " + num(clearance) + " m";

  std::vector<std::pair<std::string, Eigen::Vector3d>> flight{{"home", s.home}};
  for (std::size_t i = 0; i < s.route.size(); ++i) {
    flight.emplace_back("route[" + std::to_string(i) + "]", s.route[i]);
  }
  flight.emplace_back("mission_end", s.mission_end);

  for (const auto& [field, p] : flight) {
    PointCheck pc;
    pc.field = field;
    pc.point = p;
    pc.in_bounds = box.contains(p);
    pc.in_free_space = world.inFreeSpace(p);
    pc.clearance_m = world.clearance_m(p, cap);
    if (!pc.in_bounds) {
      check.problems.push_back({field, str(p), "point outside the mesh bounds " + str(box.min()) +
                                                   " - " + str(box.max())});
    } else if (!world.freeRegion().contains(p)) {
      check.problems.push_back({field, str(p), "point outside the region " +
                                                   str(world.freeRegion().min()) + " - " +
                                                   str(world.freeRegion().max())});
    } else if (!pc.in_free_space) {
      check.problems.push_back(
          {field, str(p),
           "point is inside the rock (winding number " + num(world.windingNumber(p)) +
               (s.mesh_options.encloses == MeshEncloses::kRock
                    ? "; free space needs |w| < 0.5 with mesh_options.encloses: rock)"
                    : "; free space needs |w| > 0.5; if the mesh models solid rock bodies in "
                      "open space, set mesh_options.encloses: rock)")});
    }
    if (pc.clearance_m < clearance) {
      check.problems.push_back({field, str(p), "point is " + num(pc.clearance_m) +
                                                   " m from the mesh, closer than " + need});
    }
    check.points.push_back(pc);
  }
  for (std::size_t i = 0; i + 1 < flight.size(); ++i) {
    const auto& [from, a] = flight[i];
    const auto& [to, b] = flight[i + 1];
    SegmentCheck sc;
    sc.from = from;
    sc.to = to;
    sc.clearance_m = world.segmentClearance_m(a, b, cap);
    sc.free = world.sphereSweepFree(a, b, clearance);
    // A leg between two points that already failed says nothing new unless the points are fine.
    if (!sc.free && sc.clearance_m >= clearance) {
      // Clear of the mesh, yet not free: it leaves the free space without crossing a triangle.
      const auto out = world.firstPointOutside(a, b, std::clamp(0.5 * clearance, 0.02, 0.25));
      if (out && world.inFreeSpace(a)) {
        check.problems.push_back(
            {to, str(b),
             "the segment " + from + " -> " + to + " leaves the free space at " + str(*out) +
                 " (winding number " + num(world.windingNumber(*out)) +
                 ") without touching the mesh: through an opening of the mesh, or out of the "
                 "region"});
      }
    } else if (!sc.free) {
      check.problems.push_back(
          {to, str(b),
           "the segment " + from + " -> " + to + " is not collision-free for a sphere of " + need +
               " (it comes within " + num(sc.clearance_m) + " m of the mesh)"});
    }
    check.segments.push_back(sc);
  }
  return check;
}

InputError scenarioProblemsError(const std::string& file,
                                 const std::vector<ScenarioProblem>& problems) {
  const ScenarioProblem& first = problems.front();
  std::string message = first.problem;
  if (problems.size() > 1) {
    message += "; and " + std::to_string(problems.size() - 1) + " more:";
    for (std::size_t i = 1; i < problems.size(); ++i) {
      message += " " + problems[i].field + " " + problems[i].value + ": " + problems[i].problem +
                 (i + 1 < problems.size() ? ";" : "");
    }
    message += " (rope_scenario check " + file + " lists them one per line)";
  }
  return InputError(file, first.field, first.value, message);
}

}  // namespace rope::sim
