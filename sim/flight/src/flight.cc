#include "flight_impl.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <tuple>

namespace rope::sim {

using flight_paths::Clock;
using flight_paths::distinctPoints;
using flight_paths::followTime_s;
using flight_paths::legLeft_s;
using flight_paths::secondsSince;
using flight_paths::subPath;

ExplorerOptions Flight::Impl::makeExplorerOptions(const Scenario& s, const FlightOptions& o) {
  ExplorerOptions e = explorerOptions(s);
  e.seed = o.seed;
  e.threads = o.threads;
  return e;
}

PlanningMapOptions Flight::Impl::planningMapOptions() const {
  PlanningMapOptions p;
  p.radius_m = scenario.uav.radius_m;
  p.margin_m = scenario.uav.safety_margin_m;
  p.unknown_is_blocked = scenario.map.unknown_is_blocked;
  return p;
}

Eigen::Isometry3d Flight::Impl::poseAt(double t) const {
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

void Flight::Impl::record(double t, const Eigen::Vector3d& p) {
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

void Flight::Impl::scanUntil(double t) {
  const double period = explorer.lidar().period_s();
  const FaultOptions& f = options.faults;
  while (next_sweep_start + period <= t + 1e-12) {
    Sweep sweep = explorer.scan([this](double tt) { return poseAt(tt); }, next_sweep_start);
    blindSector(sweep);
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

void Flight::Impl::blindSector(Sweep& sweep) const {
  const FaultOptions& f = options.faults;
  if (f.blind_sector_deg <= 0.0) return;
  const auto nan = std::numeric_limits<float>::quiet_NaN();
  for (int c = 0; c < sweep.columns; ++c) {
    // The column's azimuth in the sensor frame (Lidar::sensorDirection), past the sector's start.
    const double past =
        std::fmod(360.0 * c / sweep.columns - f.blind_sector_from_deg + 360.0, 360.0);
    if (past >= f.blind_sector_deg) continue;
    const auto first = sweep.ranges_m.begin() + static_cast<std::ptrdiff_t>(c) * sweep.beams;
    std::fill(first, first + sweep.beams, nan);
  }
}

std::optional<Eigen::Vector3d> Flight::Impl::escapePoint(const PlanningMap& map,
                                                         const Eigen::Vector3d& p) const {
  // 64 directions spread over the sphere (a Fibonacci lattice), in a fixed order.
  static const std::vector<Eigen::Vector3d> directions = [] {
    std::vector<Eigen::Vector3d> d;
    constexpr int kCount = 64;
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < kCount; ++i) {
      const double z = 1.0 - (2.0 * i + 1.0) / kCount;
      const double r = std::sqrt(1.0 - z * z);
      d.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
    }
    return d;
  }();
  const double step = 0.25 * scenario.map.resolution_m;
  const double reach = scenario.uav.radius_m + scenario.uav.safety_margin_m;
  const double here = map.obstacleDistance_m(p);
  // The move must not bring the UAV nearer the mapped obstacles than it already is.
  const auto moveKeepsDistance = [&](const Eigen::Vector3d& q) {
    const double length = (q - p).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(length / step)));
    for (int k = 1; k <= n; ++k) {
      if (map.obstacleDistance_m(p + (q - p) * (static_cast<double>(k) / n)) < here) return false;
    }
    return true;
  };
  for (double s = step; s <= reach + 1e-9; s += step) {
    std::optional<Eigen::Vector3d> best;
    double best_clearance = 0.0;
    for (const Eigen::Vector3d& d : directions) {
      const Eigen::Vector3d q = p + s * d;
      if (!map.isFree(q)) continue;
      const double c = map.clearance_m(q);
      if (best && c <= best_clearance) continue;
      if (!moveKeepsDistance(q)) continue;
      best = q;
      best_clearance = c;
    }
    if (best) return best;
  }
  return std::nullopt;
}

void Flight::Impl::mapAlongside(Sweep sweep) {
  settleMap();
  mapping_sweep = std::move(sweep);
  mapping_busy = true;
  mapping.run([this] { explorer.map(mapping_sweep, on_sweep); });
}

std::optional<std::vector<Eigen::Vector3d>> Flight::Impl::plan(const Eigen::Vector3d& start,
                                                               double t) {
  PlanAttempt attempt;
  attempt.sim_time_s = t;
  attempt.start = start;
  attempt.goal = goal();
  PlanningMapOptions map_options = planningMapOptions();
  Eigen::Vector3d from = start;
  bool escaped = false;
  while (true) {
    auto t0 = Clock::now();
    const PlanningMap& map = liveMap(map_options);
    report.timing.planning_map_s += secondsSince(t0);
    t0 = Clock::now();
    // FaultOptions::plan_timeouts: a deadline that has already passed.
    const bool fault = !report.plans.empty() && timeouts_given < options.faults.plan_timeouts;
    if (fault) ++timeouts_given;
    attempt.result = planner.solve(
        map, from, goal(),
        fault ? planner::TerminationCondition::fromFunction([](std::uint64_t) { return true; })
              : planner::TerminationCondition::afterSeconds(options.plan_time_limit_s));
    const double solve_s = secondsSince(t0);
    attempt.solve_s += solve_s;
    report.timing.planning_s += solve_s;
    if (attempt.result.status != planner::PlannerStatus::kInvalidStart || report.plans.empty()) {
      break;
    }
    if (map_options.margin_m > 0.0) {
      map_options.margin_m = 0.0;
      ++report.margin_fallbacks;
      continue;
    }
    if (escaped) break;
    const std::optional<Eigen::Vector3d> out = escapePoint(map, start);
    if (!out) break;
    from = *out;
    escaped = true;
    ++report.start_escapes;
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
      if (escaped) path.insert(path.begin(), start);
      escape_pending = escaped;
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

void Flight::Impl::captureTrees(const planner::RrtRope& rope, PlanAttempt& attempt) {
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

const PlanningMap& Flight::Impl::liveMap(const PlanningMapOptions& o,
                                         const std::vector<Eigen::Vector3d>* near) {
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

bool Flight::Impl::blockNear(const octomap::OcTreeKey& k,
                             const std::vector<Eigen::Vector3d>& polyline) const {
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

bool Flight::Impl::restIsFree(const PathFollower& follower) {
  const auto t0 = Clock::now();
  const auto& path = follower.path();
  // On the move out of the inflation (escapePoint), the check starts where that move ends.
  const bool escaping = escape_active && follower.segment() == 0;
  std::vector<Eigen::Vector3d> rest{escaping ? path[1] : follower.state().position};
  for (std::size_t k = follower.segment() + 1 + (escaping ? 1 : 0); k < path.size(); ++k) {
    rest.push_back(path[k]);
  }
  if (rest.size() < 2) return true;
  PlanningMapOptions recheck = planningMapOptions();
  recheck.margin_m *= options.recheck_margin_fraction;
  const PlanningMap& map = liveMap(recheck, &rest);
  report.timing.planning_map_s += secondsSince(t0);
  for (std::size_t k = 0; k + 1 < rest.size(); ++k) {
    if (!map.isSegmentFree(rest[k], rest[k + 1])) return false;
  }
  return true;
}

void Flight::Impl::begin(const std::function<void(const FlightProgress&)>& on_progress,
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
  survey_s = options.survey_s >= 0.0 ? options.survey_s
                                     : std::max(explorer.lidar().period_s(),
                                                scenario.lidar.mount_spin_rate_hz > 0.0
                                                    ? 1.0 / scenario.lidar.mount_spin_rate_hz
                                                    : 0.0);
  // The mission's first plan: the route out at the exploration's speed, and the same way
  // back at the return's (a path the UAV has flown; the planner's is usually shorter).
  const double route_m = routeLength_m();
  explore_plan_s =
      followTime_s(route_m, UavLimits{scenario.uav.speed_mps, scenario.uav.max_accel_mps2});
  return_plan_s = followTime_s(route_m, returnLimits());
  mission_fraction = 0.0;
  fraction_t = 0.0;
  after_s = 0.0;
}

double Flight::Impl::routeLength_m() const {
  double route_m = 0.0;
  Eigen::Vector3d prev = scenario.home;
  for (const auto& p : scenario.route) {
    route_m += (p - prev).norm();
    prev = p;
  }
  return route_m + (scenario.mission_end - prev).norm();
}

void Flight::Impl::notify(const char* phase, double fraction, double leg_left_s) {
  const double left = std::max(0.0, leg_left_s) + after_s;
  const double dt = std::max(0.0, t - fraction_t);
  if (dt + left > 0.0) {
    mission_fraction += (1.0 - mission_fraction) * dt / (dt + left);
    mission_fraction = std::min(1.0, mission_fraction);
  }
  fraction_t = t;
  if (progress) progress(FlightProgress{t, phase, fraction, mission_fraction, left});
}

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

}  // namespace rope::sim
