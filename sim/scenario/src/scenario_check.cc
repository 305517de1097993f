#include "rope/sim/scenario/scenario_check.h"

#include "rope/sim/core/errors.h"

#include <algorithm>
#include <cmath>
#include <optional>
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

// The clearance of p from the walls of the free space: the mesh and the region's faces.
double wallClearance(const MeshWorld& world, const Eigen::Vector3d& p, double cap) {
  return std::min(world.clearance_m(p, cap), world.regionClearance_m(p));
}

// The nearest point found within 3 m of p that is free and keeps `need` from the walls: lattice
// shells of 0.1 m round p, the first shell with such a point, the nearest point of that shell.
std::optional<Eigen::Vector3d> nearestFit(const MeshWorld& world, const Eigen::Vector3d& p,
                                          double need) {
  constexpr double kStep = 0.1;
  constexpr int kShells = 30;
  for (int k = 1; k <= kShells; ++k) {
    std::optional<Eigen::Vector3d> best;
    double best_d = 0.0;
    for (int z = -k; z <= k; ++z) {
      for (int y = -k; y <= k; ++y) {
        for (int x = -k; x <= k; ++x) {
          if (std::max({std::abs(x), std::abs(y), std::abs(z)}) != k) continue;
          const Eigen::Vector3d q = p + kStep * Eigen::Vector3d(x, y, z);
          const double d = (q - p).norm();
          if (best && d >= best_d) continue;
          if (!world.inFreeSpace(q) || wallClearance(world, q, need + 0.01) < need + 0.01) continue;
          best = q;
          best_d = d;
        }
      }
    }
    if (best) return best;
  }
  return std::nullopt;
}

// What checkScenario asks of every point and leg: the clearances, as numbers and as words.
struct Needs {
  double clearance = 0.0;   // of the UAV: radius and safety margin
  double point_need = 0.0;  // of home and mission_end, in the UAV's map
  double cap = 0.0;         // clearance queries stop here
  std::string need;         // the clearance, as the problems say it
  std::string point_needs;  // the point clearance, as the problems say it
};

// One point of the flight: where it lies, its clearances, and its problems.
PointCheck checkPoint(const Scenario& s, const MeshWorld& world, const std::string& field,
                      const Eigen::Vector3d& p, const Needs& n, int& fits_searched,
                      ScenarioCheck& check) {
  const double clearance = n.clearance;
  const auto box = world.bounds();
  PointCheck pc;
  pc.field = field;
  pc.point = p;
  pc.in_bounds = box.contains(p);
  pc.in_free_space = world.inFreeSpace(p);
  pc.clearance_m = world.clearance_m(p, n.cap);
  pc.region_clearance_m = world.regionClearance_m(p);
  if (!pc.in_bounds) {
    check.problems.push_back(
        {field, str(p),
         "point outside the mesh bounds " + str(box.min()) + " - " + str(box.max())});
  } else if (!world.freeRegion().contains(p)) {
    check.problems.push_back({field, str(p),
                              "point outside the region " + str(world.freeRegion().min()) + " - " +
                                  str(world.freeRegion().max())});
  } else if (!pc.in_free_space) {
    check.problems.push_back(
        {field, str(p),
         "point is inside the rock (winding number " + num(world.windingNumber(p)) +
             (s.mesh_options.encloses == MeshEncloses::kRock
                  ? "; with mesh_options.encloses: rock the free space is outside the bodies)"
                  : "; the surfaces round it face away from it: if the mesh models solid rock "
                    "bodies in open space, set mesh_options.encloses: rock; if it is inside "
                    "out, mesh_options.flip_winding: auto)")});
  }
  // home and mission_end are where the return's plan starts and ends, in the UAV's map; the
  // route is flown as written, against the mesh.
  const bool planned = field == "home" || field == "mission_end";
  const double needed = planned ? n.point_need : clearance;
  if (pc.in_free_space && std::min(pc.clearance_m, pc.region_clearance_m) < needed) {
    const bool by_region = pc.region_clearance_m < pc.clearance_m;
    std::string problem =
        "point is " + num(std::min(pc.clearance_m, pc.region_clearance_m)) + " m from " +
        (by_region ? "a face of the region (a wall of the free space)" : "the mesh") +
        ", closer than the " + (planned ? n.point_needs : n.need);
    // The search for a fit costs up to a second: the first few points get one.
    constexpr int kFitsSearched = 8;
    if (fits_searched++ >= kFitsSearched) {
      problem += "; move it into the open";
    } else if (const auto fit = nearestFit(world, p, needed)) {
      problem += "; it fits at " + str(*fit) + ", " + num((*fit - p).norm()) + " m away";
    } else {
      problem += "; no point within 3 m keeps that clearance";
    }
    check.problems.push_back({field, str(p), problem});
  } else if (!pc.in_free_space && pc.clearance_m < clearance) {
    check.problems.push_back(
        {field, str(p),
         "point is " + num(pc.clearance_m) + " m from the mesh, closer than " + n.need});
  }
  return pc;
}

// One leg of the flight, from point `from` at a to point `to` at b, and its problems.
SegmentCheck checkSegment(const MeshWorld& world, const std::string& from, const Eigen::Vector3d& a,
                          const std::string& to, const Eigen::Vector3d& b, const Needs& n,
                          ScenarioCheck& check) {
  const double clearance = n.clearance;
  const double cap = n.cap;
  const std::string& need = n.need;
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
    check.problems.push_back({to, str(b),
                              "the segment " + from + " -> " + to +
                                  " is not collision-free for a sphere of " + need +
                                  " (it comes within " + num(sc.clearance_m) + " m of the mesh)"});
  }
  return sc;
}

}  // namespace

double mapPointClearance_m(double clearance_m, double resolution_m) {
  return clearance_m + (std::sqrt(3.0) + 0.05) * resolution_m;
}
ScenarioCheck checkScenario(const Scenario& s, const MeshWorld& world) {
  ScenarioCheck check;
  Needs n;
  n.clearance = s.clearance_m();
  check.required_clearance_m = n.clearance;
  n.point_need = mapPointClearance_m(n.clearance, s.map.resolution_m);
  check.required_point_clearance_m = n.point_need;
  n.cap = 4.0 * n.point_need;
  n.need = "uav.radius_m + uav.safety_margin_m = " + num(n.clearance) + " m";
  n.point_needs = num(n.point_need) +
                  " m (uav.radius_m + uav.safety_margin_m = " + num(n.clearance) + " m, plus " +
                  num(n.point_need - n.clearance) +
                  " m for the map's voxels of map.resolution_m = " + num(s.map.resolution_m) +
                  " m, so that the UAV's map holds it free)";

  std::vector<std::pair<std::string, Eigen::Vector3d>> flight{{"home", s.home}};
  for (std::size_t i = 0; i < s.route.size(); ++i) {
    flight.emplace_back("route[" + std::to_string(i) + "]", s.route[i]);
  }
  flight.emplace_back("mission_end", s.mission_end);

  int fits_searched = 0;
  for (const auto& [field, p] : flight) {
    check.points.push_back(checkPoint(s, world, field, p, n, fits_searched, check));
  }
  for (std::size_t i = 0; i + 1 < flight.size(); ++i) {
    const auto& [from, a] = flight[i];
    const auto& [to, b] = flight[i + 1];
    check.segments.push_back(checkSegment(world, from, a, to, b, n, check));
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
