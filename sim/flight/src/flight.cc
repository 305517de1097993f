#include "rope/sim/flight/flight.h"

#include "rope/planner/rrt_rope.h"
#include "rope/planner/termination.h"
#include "rope/sim/core/cli.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/flight/explorer.h"
#include "rope/sim/flight/path_follower.h"
#include "rope/sim/map/planning_map.h"
#include "flight_paths.h"
#include "random_hash.h"

#include <tbb/task_group.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>

namespace rope::sim {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

using flight_paths::distinctPoints;
using flight_paths::followTime_s;
using flight_paths::legLeft_s;
using flight_paths::subPath;

struct Flight::Impl {
  Impl(const Scenario& s, const MeshWorld& w, planner::Planner& p, FlightOptions o)
      : scenario(s), world(w), planner(p), options(o), explorer(w, makeExplorerOptions(s, o)) {}

  static ExplorerOptions makeExplorerOptions(const Scenario& s, const FlightOptions& o) {
    ExplorerOptions e = explorerOptions(s);
    e.seed = o.seed;
    e.threads = o.threads;
    return e;
  }

  [[nodiscard]] Eigen::Vector3d goal() const {
    return options.return_goal ? *options.return_goal : scenario.home;
  }

  [[nodiscard]] PlanningMapOptions planningMapOptions() const {
    PlanningMapOptions p;
    p.radius_m = scenario.uav.radius_m;
    p.margin_m = scenario.uav.safety_margin_m;
    p.unknown_is_blocked = scenario.map.unknown_is_blocked;
    return p;
  }

  // Body position at time t, interpolated over the recorded trajectory (yaw fixed at zero: the
  // spinning mount gives the lidar its coverage).
  [[nodiscard]] Eigen::Isometry3d poseAt(double t) const {
    const auto& traj = report.trajectory;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    if (traj.empty()) return pose;
    auto it = std::lower_bound(traj.begin(), traj.end(), t,
                               [](const TrajectorySample& s, double v) { return s.time_s < v; });
    if (it == traj.begin()) {
      pose.translation() = traj.front().position;
    } else if (it == traj.end()) {
      pose.translation() = traj.back().position;
    } else {
      const auto& b = *it;
      const auto& a = *(it - 1);
      const double u = (t - a.time_s) / std::max(b.time_s - a.time_s, 1e-12);
      pose.translation() = a.position + u * (b.position - a.position);
    }
    return pose;
  }

  // Records a control step: trajectory sample and the ground-truth check of the motion from the
  // previous sample, a sphere of the UAV radius swept against the true mesh.
  void record(double t, const Eigen::Vector3d& p) {
    const auto t0 = Clock::now();
    const double r = scenario.uav.radius_m;
    const double c = world.clearance_m(p);
    if (c < report.min_clearance_m) {
      report.min_clearance_m = c;
      report.min_clearance_at = p;
    }
    bool contact = c < r;
    if (!report.trajectory.empty() && !contact) {
      const Eigen::Vector3d& q = report.trajectory.back().position;
      if ((p - q).norm() > 0.0) contact = world.sweepTouchesMesh(q, p, r);
    }
    if (contact && !in_contact) ++report.collisions;
    in_contact = contact;
    // Out of the free space without touching the mesh: through an opening, or out of the region.
    const bool outside = !contact && !world.inFreeSpace(p);
    if (outside && !out_of_region) {
      if (report.left_region == 0) {
        report.left_region_at = p;
        report.left_region_time_s = t;
      }
      ++report.left_region;
    }
    out_of_region = outside;
    report.trajectory.push_back({t, p});
    report.timing.truth_s += secondsSince(t0);
  }

  // Casts every sweep that ended by time t, and maps every sweep that has reached the map by
  // then (at once, unless FaultOptions delay or drop it).
  void scanUntil(double t) {
    const double period = explorer.lidar().period_s();
    const FaultOptions& f = options.faults;
    while (next_sweep_start + period <= t + 1e-12) {
      Sweep sweep = explorer.scan([this](double tt) { return poseAt(tt); }, next_sweep_start);
      report.rays += sweep.rays();
      const std::uint64_t index = report.sweeps++;
      next_sweep_start += period;
      if (drop_left > 0) {
        --drop_left;
        ++report.sweeps_dropped;
        continue;
      }
      if (f.sweep_drop_probability > 0.0 &&
          detail::uniform01(detail::mix64(options.seed ^ 0xFA17ull) ^ index, 0) <
              f.sweep_drop_probability) {
        drop_left = f.sweep_drop_burst - 1;
        ++report.sweeps_dropped;
        continue;
      }
      pending.push_back({next_sweep_start + f.sweep_delay_s, std::move(sweep)});
    }
    while (!pending.empty() && pending.front().first <= t + 1e-12) {
      if (options.map_alongside && options.threads != 1) {
        mapAlongside(std::move(pending.front().second));
      } else {
        explorer.map(pending.front().second, on_sweep);
      }
      pending.pop_front();
    }
  }

  // FlightOptions::map_alongside: the insert of `sweep` (and on_sweep) starts on another thread
  // once the previous insert is done, so that the inserts keep their order.
  void mapAlongside(Sweep sweep) {
    settleMap();
    mapping_sweep = std::move(sweep);
    mapping_busy = true;
    mapping.run([this] { explorer.map(mapping_sweep, on_sweep); });
  }

  // Waits for the insert under way, if any (and rethrows what it threw). Everything that reads
  // or writes the map calls this first. Not inlined: inlined into plan(), its exception path
  // sets off g++ 12's false -Wmaybe-uninitialized on PlanAttempt's optional members.
  [[gnu::noinline]] void settleMap() {
    if (!mapping_busy) return;
    mapping_busy = false;
    mapping.wait();
  }

  // One planning query on the live map from `start` to home. When the UAV's own position lies
  // within the safety margin of the map's obstacles (a map update grew a wall next to it), the
  // query is repeated once with the margin dropped, the UAV radius still kept, and counted.
  std::optional<std::vector<Eigen::Vector3d>> plan(const Eigen::Vector3d& start, double t) {
    PlanAttempt attempt;
    attempt.sim_time_s = t;
    attempt.start = start;
    attempt.goal = goal();
    PlanningMapOptions map_options = planningMapOptions();
    for (int tries = 0; tries < 2; ++tries) {
      auto t0 = Clock::now();
      const PlanningMap& map = liveMap(map_options);
      report.timing.planning_map_s += secondsSince(t0);
      t0 = Clock::now();
      attempt.result = planner.solve(
          map, start, goal(), planner::TerminationCondition::afterSeconds(options.plan_time_limit_s));
      const double solve_s = secondsSince(t0);
      attempt.solve_s += solve_s;
      report.timing.planning_s += solve_s;
      if (attempt.result.status != planner::PlannerStatus::kInvalidStart ||
          map_options.margin_m <= 0.0 || report.plans.empty()) {
        break;
      }
      map_options.margin_m = 0.0;
      ++report.margin_fallbacks;
    }
    attempt.margin_m = map_options.margin_m;
    if (const auto* rope = dynamic_cast<const planner::RrtRope*>(&planner)) {
      captureTrees(*rope, attempt);
    } else if (const auto* chooser = dynamic_cast<const planner::RrtRopeAuto*>(&planner)) {
      attempt.delta_selection = chooser->lastSelection();
      if (const planner::RrtRope* chosen = chooser->lastChosen()) captureTrees(*chosen, attempt);
    }
    const planner::PlannerStatus status = attempt.result.status;
    std::vector<Eigen::Vector3d> path = attempt.result.path;
    report.plans.push_back(std::move(attempt));
    switch (status) {
      case planner::PlannerStatus::kExact:
        return distinctPoints(path);
      case planner::PlannerStatus::kInvalidStart:
        fail(kExitInvalidStart, "the UAV's position is not free in its own map (start blocked)");
        break;
      case planner::PlannerStatus::kInvalidGoal:
        fail(kExitInvalidGoal, "home is not free in the UAV's map (unknown or blocked)");
        break;
      case planner::PlannerStatus::kTimeout:
        fail(kExitNoPath, "no path home within the " + std::to_string(options.plan_time_limit_s) +
                              " s planning deadline");
        break;
      case planner::PlannerStatus::kUncertified:
        fail(kExitNoPath, "the planner's path failed the exact segment re-check");
        break;
    }
    return std::nullopt;
  }

  // The trees and the first path of an RRT-Rope query, for the renders.
  static void captureTrees(const planner::RrtRope& rope, PlanAttempt& attempt) {
    const planner::Forest* forest = rope.lastForest();
    if (forest == nullptr) return;
    attempt.raw_path = rope.lastRawPath();
    const auto edges = [](const planner::Tree& tree, auto& out) {
      for (std::size_t i = 0; i < tree.size(); ++i) {
        const planner::TreeNode& n = tree.node(i);
        if (n.parent >= 0) out.emplace_back(tree.node(n.parent).position_m, n.position_m);
      }
    };
    edges(forest->a, attempt.tree_a_edges);
    edges(forest->b, attempt.tree_b_edges);
  }

  void fail(int code, const std::string& why) {
    report.success = false;
    report.exit_code = code;
    if (report.failure.empty()) report.failure = why;
  }

  // The planning map of the live OcTree: built at the first query, then brought up to date with
  // the blocks the mapper updated since (PlanningMap::update: the same map as one rebuilt from
  // scratch, at the cost of what changed), inflated as `o` says. With `near` (a polyline), only
  // the updated blocks that can change what a check of that polyline reads are brought in; the
  // others wait in `deferred` for a later call (FlightOptions::defer_far_map_updates).
  const PlanningMap& liveMap(const PlanningMapOptions& o,
                             const std::vector<Eigen::Vector3d>* near = nullptr) {
    settleMap();
    const Mapper& mapper = explorer.mapper();
    if (!live_map) {
      live_map = std::make_unique<PlanningMap>(mapper.tree(), o);
      deferred.clear();
    } else {
      std::vector<octomap::OcTreeKey> updated = mapper.blocksUpdatedSince(live_map_inserts);
      deferred.insert(deferred.end(), updated.begin(), updated.end());
      const auto zyx = [](const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) {
        return std::tie(a[2], a[1], a[0]) < std::tie(b[2], b[1], b[0]);
      };
      std::sort(deferred.begin(), deferred.end(), zyx);
      deferred.erase(std::unique(deferred.begin(), deferred.end()), deferred.end());
      if (near != nullptr && options.defer_far_map_updates) {
        std::vector<octomap::OcTreeKey> now, later;
        for (const octomap::OcTreeKey& k : deferred) (blockNear(k, *near) ? now : later).push_back(k);
        live_map->update(mapper.tree(), now);
        deferred = std::move(later);
      } else {
        live_map->update(mapper.tree(), deferred);
        deferred.clear();
      }
      live_map->setInflation(o.radius_m, o.margin_m);
    }
    live_map_inserts = mapper.inserts();
    return *live_map;
  }

  // Whether a change in the block of 16^3 voxels whose first key is `k` can change what a check
  // of the polyline reads: the cells within a voxel of its segments, each of whose stored
  // distances depends only on the voxels within the map's distance cap of it. Three voxels of
  // slack; a block counts by its bounding sphere.
  bool blockNear(const octomap::OcTreeKey& k, const std::vector<Eigen::Vector3d>& polyline) const {
    const double h = live_map->resolution_m();
    const double side = 16.0 * h;
    const octomap::point3d first = explorer.mapper().tree().keyToCoord(k);  // first voxel's centre
    const Eigen::Vector3d centre = Eigen::Vector3d(first.x(), first.y(), first.z()) +
                                   Eigen::Vector3d::Constant(0.5 * side - 0.5 * h);
    const double reach = 0.5 * std::sqrt(3.0) * side + live_map->max_distance_m() + 3.0 * h;
    for (std::size_t i = 0; i + 1 < polyline.size(); ++i) {
      const Eigen::Vector3d a = polyline[i], ab = polyline[i + 1] - a;
      const double len2 = ab.squaredNorm();
      const double u = len2 > 0.0 ? std::clamp((centre - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      if ((a + u * ab - centre).norm() <= reach) return true;
    }
    return false;
  }

  // Whether the rest of the path, from the UAV's position, is still free in the live map.
  bool restIsFree(const PathFollower& follower) {
    const auto t0 = Clock::now();
    const auto& path = follower.path();
    std::vector<Eigen::Vector3d> rest{follower.state().position};
    for (std::size_t k = follower.segment() + 1; k < path.size(); ++k) rest.push_back(path[k]);
    const PlanningMap& map = liveMap(planningMapOptions(), &rest);
    report.timing.planning_map_s += secondsSince(t0);
    for (std::size_t k = 0; k + 1 < rest.size(); ++k) {
      if (!map.isSegmentFree(rest[k], rest[k + 1])) return false;
    }
    return true;
  }

  // --- the phases of Flight::run, in flight order ------------------------------------------

  // A fresh report, callbacks and clocks; the hover time of a survey.
  void begin(const std::function<void(const FlightProgress&)>& on_progress,
             const std::function<void(const Sweep&)>& on_each_sweep) {
    report = FlightReport{};
    report.min_clearance_m = std::numeric_limits<double>::infinity();
    progress = on_progress;
    on_sweep = on_each_sweep;
    scan_wall0 = explorer.scanWall_s();
    map_wall0 = explorer.mapWall_s();
    next_sweep_start = 0.0;
    in_contact = false;
    out_of_region = false;
    t = 0.0;
    record(t, scenario.home);
    survey_s = options.survey_s >= 0.0
                   ? options.survey_s
                   : std::max(explorer.lidar().period_s(),
                              scenario.lidar.mount_spin_rate_hz > 0.0
                                  ? 1.0 / scenario.lidar.mount_spin_rate_hz
                                  : 0.0);
    // The mission's first plan: the route out at the exploration's speed, and the same way
    // back at the return's (a path the UAV has flown; the planner's is usually shorter).
    const double route_m = routeLength_m();
    explore_plan_s = followTime_s(
        route_m, UavLimits{scenario.uav.speed_mps, scenario.uav.max_accel_mps2});
    return_plan_s = followTime_s(route_m, returnLimits());
    mission_fraction = 0.0;
    fraction_t = 0.0;
    after_s = 0.0;
  }

  // The exploration route's length, home to mission_end.
  [[nodiscard]] double routeLength_m() const {
    double route_m = 0.0;
    Eigen::Vector3d prev = scenario.home;
    for (const auto& p : scenario.route) {
      route_m += (p - prev).norm();
      prev = p;
    }
    return route_m + (scenario.mission_end - prev).norm();
  }

  // Tells the progress callback where the flight is. `leg_left_s` is the planned time left of
  // the current leg or hover; after_s holds the legs planned after it. The mission fraction
  // moves on by the share of the remaining time that the time since the last report took, so
  // that it is t / (planned time) while the plan holds and never goes back when it grows.
  void notify(const char* phase, double fraction, double leg_left_s) {
    const double left = std::max(0.0, leg_left_s) + after_s;
    const double dt = std::max(0.0, t - fraction_t);
    if (dt + left > 0.0) {
      mission_fraction += (1.0 - mission_fraction) * dt / (dt + left);
      mission_fraction = std::min(1.0, mission_fraction);
    }
    fraction_t = t;
    if (progress) progress(FlightProgress{t, phase, fraction, mission_fraction, left});
  }

  void notifyDone() {
    mission_fraction = 1.0;
    fraction_t = t;
    if (progress) progress(FlightProgress{t, "done", 1.0, 1.0, 0.0});
  }

  // The simulated time is capped (max_mission_time_s) in every loop of the flight; a mission
  // that cannot fit in the cap at all (a crawling speed, a mount that turns once a day) fails
  // before flying.
  bool missionFits() {
    const Scenario& s = scenario;
    const double route_m = routeLength_m();
    const double at_least_s = route_m / s.uav.speed_mps + 2.0 * survey_s;
    if (at_least_s <= options.max_mission_time_s) return true;
    std::ostringstream why;
    why << "the exploration alone takes at least " << at_least_s << " s of simulated time ("
        << route_m << " m at uav.speed_mps = " << s.uav.speed_mps << " m/s and two surveys of "
        << survey_s << " s), more than the mission cap of " << options.max_mission_time_s
        << " s";
    fail(kExitFailure, why.str());
    return false;
  }

  // Hovers at p for one survey, scanning. `p` by value: callers pass the trajectory's last
  // sample, and record() appends to (and may reallocate) the trajectory.
  void hover(const Eigen::Vector3d p, const char* phase) {
    const double until = t + survey_s;
    while (t + 1e-12 < until && t <= options.max_mission_time_s) {
      t += options.control_dt_s;
      record(t, p);
      scanUntil(t);
      notify(phase, 0.0, until - t);
    }
  }

  // Flies the exploration route from home to mission_end. False when the mission cap ran out.
  bool explore() {
    const Scenario& s = scenario;
    std::vector<Eigen::Vector3d> route{s.home};
    route.insert(route.end(), s.route.begin(), s.route.end());
    route.push_back(s.mission_end);
    route = distinctPoints(route);
    bool in_time = true;
    if (route.size() >= 2) {
      const UavLimits limits{s.uav.speed_mps, s.uav.max_accel_mps2};
      PathFollower follower(route, limits);
      const double started = t;
      while (!follower.finished()) {
        if (t > options.max_mission_time_s) {
          in_time = false;
          break;
        }
        const UavState st = follower.step(options.control_dt_s);
        t += options.control_dt_s;
        record(t, st.position);
        scanUntil(t);
        notify("explore", st.arc_m / follower.length_m(),
               legLeft_s(follower, limits, started, t));
      }
      report.explore_length_m = follower.state().arc_m;
    }
    report.explore_time_s = t;
    return in_time;
  }

  [[nodiscard]] UavLimits returnLimits() const {
    return UavLimits{scenario.uav.max_speed_mps, scenario.uav.max_accel_mps2};
  }

  // Plans home from mission_end and flies the plan, checking the rest of the path against the
  // live map and replanning when an update blocks it. True when the UAV landed; `timed_out`
  // when the mission cap ran out on the way.
  bool returnHome(bool& timed_out) {
    after_s = 0.0;
    notify("plan", 0.0, return_plan_s);
    auto path = plan(report.trajectory.back().position, t);
    if (!path) {
      // No return plan: the UAV is hovering at mission_end after its survey, and stays there.
      report.stopped = true;
      report.stopped_at = report.trajectory.back().position;
      report.failure += " (the UAV is hovering at [" + pointText(report.stopped_at) + "])";
      return false;
    }
    if (path->size() < 2) return true;  // mission_end is home
    auto follower = std::make_unique<PathFollower>(*path, returnLimits());
    double leg_started = t;
    double next_check = t + options.replan_check_period_s;
    double flown_before = 0.0;
    bool phantom_done = options.faults.phantom_at_s < 0.0;
    bool landed = false;
    while (true) {
      if (t > options.max_mission_time_s) {
        timed_out = true;
        break;
      }
      const UavState st = follower->step(options.control_dt_s);
      t += options.control_dt_s;
      record(t, st.position);
      scanUntil(t);
      notify("return", st.arc_m / follower->length_m(),
             legLeft_s(*follower, returnLimits(), leg_started, t));
      if (follower->finished()) {
        landed = true;
        break;
      }
      if (!phantom_done && t >= options.faults.phantom_at_s) {
        phantom_done = true;
        if (addPhantomAhead(*follower, st)) next_check = t;  // seen at once, as a real update
      }
      if (t < next_check) continue;
      next_check = t + options.replan_check_period_s;
      if (restIsFree(*follower)) continue;
      if (report.replans >= options.max_replans) {
        fail(kExitNoPath, "more than " + std::to_string(options.max_replans) +
                              " replans: the map keeps blocking the path");
        brakeAndHover(*follower, flown_before, st);
        break;
      }
      ++report.replans;
      const Eigen::Vector3d here = st.position;
      const Eigen::Vector3d v = st.velocity;
      auto replanned = plan(here, t);
      if (!replanned) {
        brakeAndHover(*follower, flown_before, st);
        break;
      }
      flown_before += follower->state().arc_m;
      if (replanned->size() < 2) {
        landed = true;
        break;
      }
      const Eigen::Vector3d dir = ((*replanned)[1] - (*replanned)[0]).normalized();
      follower = std::make_unique<PathFollower>(*replanned, returnLimits(),
                                                std::max(0.0, v.dot(dir)));
      leg_started = t;
    }
    report.return_length_m = flown_before + follower->state().arc_m;
    return landed;
  }

  // FaultOptions' phantom obstacle, phantom_ahead_m along the path from the UAV. True when it
  // was placed.
  bool addPhantomAhead(const PathFollower& follower, const UavState& st) {
    const FaultOptions& f = options.faults;
    const auto ahead =
        subPath(follower.path(), st.arc_m + f.phantom_ahead_m, st.arc_m + f.phantom_ahead_m);
    if (ahead.empty()) return false;
    settleMap();
    explorer.addPhantom(ahead.front(), f.phantom_radius_m);
    ++report.phantoms;
    return true;
  }

  // Abandoning the return: brake along the current path (free in the map at the last check) at
  // the deceleration limit, then hover where the UAV stopped, still scanning.
  void brakeAndHover(const PathFollower& follower, double& flown_before, const UavState& st) {
    const UavLimits limits = returnLimits();
    const double v = follower.speed_mps();
    const double stop_m = v * v / (2.0 * limits.max_accel_mps2);
    const auto rest =
        subPath(follower.path(), follower.state().arc_m, follower.state().arc_m + stop_m);
    if (rest.size() >= 2) {
      PathFollower brake(rest, limits, v);
      while (!brake.finished() && t <= options.max_mission_time_s) {
        const UavState b = brake.step(options.control_dt_s);
        t += options.control_dt_s;
        record(t, b.position);
        scanUntil(t);
      }
      flown_before += brake.state().arc_m;
    }
    report.stopped = true;
    report.stopped_at = report.trajectory.empty() ? st.position : report.trajectory.back().position;
    hover(report.stopped_at, "return");
    report.failure += " (the UAV braked and is hovering at [" + pointText(report.stopped_at) + "])";
  }

  // The mission: take-off survey, exploration, survey, return, verdict (Flight::run).
  void fly();

  // The verdict. The ground-truth monitor's come first in the failure, before the planner's or
  // the mission's own (often a consequence: no path home from where the UAV strayed to).
  void judge(bool landed) {
    std::string verdict;
    if (report.collisions > 0) {
      verdict = "the UAV touched the true mesh (" + std::to_string(report.collisions) +
                " contact episodes, minimum clearance " + std::to_string(report.min_clearance_m) +
                " m)";
    }
    if (report.left_region > 0) {
      const Eigen::Vector3d& at = *report.left_region_at;
      verdict += std::string(verdict.empty() ? "" : "; ") +
                 "the UAV left the mine's free region through an opening (" +
                 std::to_string(report.left_region) + " episodes, first at [" +
                 std::to_string(at.x()) + ", " + std::to_string(at.y()) + ", " +
                 std::to_string(at.z()) + "], t = " + std::to_string(report.left_region_time_s) +
                 " s)";
    }
    if (!verdict.empty()) {
      if (!report.failure.empty()) verdict += "; also: " + report.failure;
      report.failure.clear();
      fail(kExitFailure, verdict);
    }
    if (landed && report.failure.empty()) {
      const double miss = (report.trajectory.back().position - goal()).norm();
      if (miss > 1e-6) {
        fail(kExitFailure, "landed " + std::to_string(miss) + " m away from home");
      } else {
        report.success = true;
        report.exit_code = kExitOk;
      }
    }
  }

  static std::string pointText(const Eigen::Vector3d& p) {
    std::ostringstream where;
    where << p.x() << ", " << p.y() << ", " << p.z();
    return where.str();
  }

  const Scenario& scenario;
  const MeshWorld& world;
  planner::Planner& planner;
  FlightOptions options;
  Explorer explorer;
  FlightReport report;
  std::unique_ptr<PlanningMap> live_map;
  std::uint64_t live_map_inserts = 0;  ///< mapper inserts the live map has seen
  std::vector<octomap::OcTreeKey> deferred;  ///< updated blocks the live map has not read yet
  bool in_contact = false;
  bool out_of_region = false;
  double next_sweep_start = 0.0;
  double scan_wall0 = 0.0;
  double map_wall0 = 0.0;
  std::function<void(const Sweep&)> on_sweep;
  std::function<void(const FlightProgress&)> progress;
  double explore_plan_s = 0.0;    ///< the exploration route's planned time
  double return_plan_s = 0.0;     ///< the return's planned time before it is planned
  double after_s = 0.0;           ///< planned time of the legs after the current one
  double mission_fraction = 0.0;  ///< FlightProgress::mission_fraction, last reported
  double fraction_t = 0.0;        ///< the simulated time of that report
  double t = 0.0;         ///< simulated time of the flight
  double survey_s = 0.0;  ///< hover time of a survey (home, mission_end, a stop)
  std::deque<std::pair<double, Sweep>> pending;  // cast sweeps and when they reach the map
  int drop_left = 0;                             // sweeps still to lose in the current burst
  bool flown = false;
  // The insert under way (FlightOptions::map_alongside); last, so that it goes first.
  Sweep mapping_sweep;
  bool mapping_busy = false;
  tbb::task_group mapping;

  ~Impl() {
    try {
      settleMap();
    } catch (...) {  // NOLINT(bugprone-empty-catch): the flight already failed; nothing to report to
    }
  }
};

Flight::Flight(const Scenario& scenario, const MeshWorld& world, planner::Planner& planner,
               FlightOptions options) {
  options.validate();
  impl_ = std::make_unique<Impl>(scenario, world, planner, options);
}

Flight::~Flight() = default;

const Mapper& Flight::mapper() const {
  impl_->settleMap();  // after a run that threw, an insert may still be under way
  return impl_->explorer.mapper();
}

FlightReport Flight::run(const std::function<void(const FlightProgress&)>& progress,
                         const std::function<void(const Sweep&)>& on_sweep) {
  Impl& m = *impl_;
  if (m.flown) throw std::logic_error("Flight::run: a Flight flies once (its map persists)");
  m.flown = true;
  const auto wall0 = Clock::now();
  m.begin(progress, on_sweep);
  try {
    m.fly();
  } catch (...) {
    // No insert (nor on_sweep, whose state the caller may be about to destroy) outlives run().
    try {
      m.settleMap();
    } catch (...) {  // NOLINT(bugprone-empty-catch): the first exception is the one to report
    }
    throw;
  }
  m.settleMap();
  m.notifyDone();
  m.report.timing.lidar_s = m.explorer.scanWall_s() - m.scan_wall0;
  m.report.timing.mapping_s = m.explorer.mapWall_s() - m.map_wall0;  // all inserts settled
  m.report.timing.wall_s = secondsSince(wall0);
  return m.report;
}

void Flight::Impl::fly() {
  Impl& m = *this;
  bool landed = false;
  bool timed_out = false;
  if (m.missionFits()) {
    // Take off: hover while the mount turns once at home, then fly the exploration route.
    m.after_s = m.explore_plan_s + m.survey_s + m.return_plan_s;
    m.hover(m.scenario.home, "explore");
    m.after_s = m.survey_s + m.return_plan_s;
    timed_out = !m.explore();
    // Survey at mission_end, then plan home on the map the UAV built and fly it.
    if (!timed_out) {
      m.after_s = m.return_plan_s;
      m.hover(m.report.trajectory.back().position, "survey");
      landed = m.returnHome(timed_out);
    }
    if (timed_out) {
      std::ostringstream why;
      why << "the mission exceeded " << m.options.max_mission_time_s << " s of simulated time";
      m.fail(kExitFailure, why.str());
    }
    m.report.flight_time_s = m.t;
    m.judge(landed);
  }
}

}  // namespace rope::sim
