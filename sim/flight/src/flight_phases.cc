#include "flight_impl.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

// The mission's phases, in flight order: the take-off survey, the exploration, the survey at
// mission_end, the return home (replanning, braking), and the verdict.

namespace rope::sim {

using flight_paths::distinctPoints;
using flight_paths::followTime_s;
using flight_paths::legLeft_s;
using flight_paths::subPath;

bool Flight::Impl::missionFits() {
  const Scenario& s = scenario;
  const double route_m = routeLength_m();
  const double at_least_s = route_m / s.uav.speed_mps + 2.0 * survey_s;
  if (at_least_s <= options.max_mission_time_s) return true;
  std::ostringstream why;
  why << "the exploration alone takes at least " << at_least_s << " s of simulated time ("
      << route_m << " m at uav.speed_mps = " << s.uav.speed_mps << " m/s and two surveys of "
      << survey_s << " s), more than the mission cap of " << options.max_mission_time_s << " s";
  fail(kExitFailure, why.str());
  return false;
}

void Flight::Impl::hover(const Eigen::Vector3d p, const char* phase) {
  const double until = t + survey_s;
  while (t + 1e-12 < until && t <= options.max_mission_time_s) {
    t += options.control_dt_s;
    record(t, p);
    scanUntil(t);
    notify(phase, 0.0, until - t);
  }
}

bool Flight::Impl::explore() {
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
      notify("explore", st.arc_m / follower.length_m(), legLeft_s(follower, limits, started, t));
    }
    report.explore_length_m = follower.state().arc_m;
  }
  report.explore_time_s = t;
  return in_time;
}

bool Flight::Impl::returnHome(bool& timed_out) {
  after_s = 0.0;
  notify("plan", 0.0, return_plan_s);
  int retries_left = options.max_plan_retries;
  auto path = plan(report.trajectory.back().position, t);
  if (!path) {
    // No return plan: the UAV is hovering at mission_end after its survey, and asks again.
    report.stopped = true;
    report.stopped_at = report.trajectory.back().position;
    path = planAfterStop(retries_left);
    if (!path) {
      report.failure += stopText("is hovering");
      return false;
    }
  }
  if (path->size() < 2) return true;  // mission_end is home
  auto follower = std::make_unique<PathFollower>(*path, returnLimits());
  escape_active = escape_pending;
  double leg_started = t;
  double next_check = t + options.replan_check_period_s;
  double flown_before = 0.0;
  bool phantom_done = options.faults.phantom_at_s < 0.0;
  bool home_fault_done = options.faults.home_blocked_at_s < 0.0;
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
    if (!home_fault_done && t >= options.faults.home_blocked_at_s) {
      home_fault_done = true;
      if (addPhantomAtHome()) next_check = t;
    }
    if (t < next_check) continue;
    next_check = t + options.replan_check_period_s;
    if (restIsFree(*follower)) continue;
    if (report.replans >= options.max_replans) {
      fail(kExitNoPath, "more than " + std::to_string(options.max_replans) +
                            " replans: the map keeps blocking the path");
      brake(*follower, flown_before, st);
      hover(report.stopped_at, "return");
      report.failure += stopText("braked and is hovering");
      break;
    }
    ++report.replans;
    bool from_hover = false;
    auto replanned = plan(st.position, t);
    if (!replanned) {
      brake(*follower, flown_before, st);
      replanned = planAfterStop(retries_left);
      if (!replanned) {
        report.failure += stopText("braked and is hovering");
        break;
      }
      from_hover = true;
    }
    flown_before += follower->state().arc_m;
    if (replanned->size() < 2) {
      landed = true;
      break;
    }
    const Eigen::Vector3d dir = ((*replanned)[1] - (*replanned)[0]).normalized();
    const double speed = from_hover ? 0.0 : std::max(0.0, st.velocity.dot(dir));
    follower = std::make_unique<PathFollower>(*replanned, returnLimits(), speed);
    escape_active = escape_pending;
    leg_started = t;
  }
  report.return_length_m = flown_before + follower->state().arc_m;
  return landed;
}

std::optional<std::vector<Eigen::Vector3d>> Flight::Impl::planAfterStop(int& retries_left) {
  while (true) {
    hover(report.stopped_at, "return");
    if (retries_left <= 0 || t > options.max_mission_time_s) return std::nullopt;
    --retries_left;
    ++report.plan_retries;
    report.failure.clear();
    auto path = plan(report.stopped_at, t);
    if (path) {
      report.stopped = false;
      report.exit_code = kExitOk;
      return path;
    }
  }
}

std::string Flight::Impl::stopText(const char* how) const {
  std::string text = std::string(" (the UAV ") + how + " at [" + pointText(report.stopped_at) + "]";
  if (report.plan_retries > 0) {
    text += ", after " + std::to_string(report.plan_retries) +
            (report.plan_retries == 1 ? " retry" : " retries");
  }
  return text + ")";
}

bool Flight::Impl::addPhantomAtHome() {
  settleMap();
  explorer.addPhantom(goal(), options.faults.phantom_radius_m);
  ++report.phantoms;
  return true;
}

bool Flight::Impl::addPhantomAhead(const PathFollower& follower, const UavState& st) {
  const FaultOptions& f = options.faults;
  const auto ahead =
      subPath(follower.path(), st.arc_m + f.phantom_ahead_m, st.arc_m + f.phantom_ahead_m);
  if (ahead.empty()) return false;
  settleMap();
  explorer.addPhantom(ahead.front(), f.phantom_radius_m);
  ++report.phantoms;
  return true;
}

void Flight::Impl::brake(const PathFollower& follower, double& flown_before, const UavState& st) {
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
}

void Flight::Impl::judge(bool landed) {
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
