// The closed-loop flight's state and steps (Flight::Impl), shared by flight.cc (sensing,
// mapping, planning and progress) and flight_phases.cc (the mission's phases).
#pragma once

#include "rope/sim/flight/flight.h"

#include "rope/planner/rrt_rope.h"
#include "rope/planner/termination.h"
#include "rope/sim/core/cli.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/flight/explorer.h"
#include "rope/sim/flight/path_follower.h"
#include "rope/sim/map/planning_map.h"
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

#include "flight_paths.h"

namespace rope::sim {

struct Flight::Impl {
  Impl(const Scenario& s, const MeshWorld& w, planner::Planner& p, FlightOptions o)
      : scenario(s), world(w), planner(p), options(o), explorer(w, makeExplorerOptions(s, o)) {}

  static ExplorerOptions makeExplorerOptions(const Scenario& s, const FlightOptions& o);

  [[nodiscard]] Eigen::Vector3d goal() const {
    return options.return_goal ? *options.return_goal : scenario.home;
  }

  [[nodiscard]] PlanningMapOptions planningMapOptions() const;

  // Body position at time t, interpolated over the recorded trajectory (yaw fixed at zero: the
  // spinning mount gives the lidar its coverage).
  [[nodiscard]] Eigen::Isometry3d poseAt(double t) const;

  // Records a control step: trajectory sample and the ground-truth check of the motion from the
  // previous sample, a sphere of the UAV radius swept against the true mesh.
  void record(double t, const Eigen::Vector3d& p);

  // Casts every sweep that ended by time t, and maps every sweep that has reached the map by
  // then (at once, unless FaultOptions delay or drop it).
  void scanUntil(double t);

  // FaultOptions' blinded sector: its columns' rays return nothing.
  void blindSector(Sweep& sweep) const;

  // FlightOptions::map_alongside: the insert of `sweep` (and on_sweep) starts on another thread
  // once the previous insert is done, so that the inserts keep their order.
  void mapAlongside(Sweep sweep);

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
  // query is repeated once with the margin dropped, the UAV radius still kept, and counted;
  // when the position is blocked even so, from escapePoint.
  std::optional<std::vector<Eigen::Vector3d>> plan(const Eigen::Vector3d& start, double t);

  // When the UAV's position is blocked in the map even with the margin dropped (a map update put
  // an obstacle within the UAV's radius of it): the nearest point, within radius + margin, that
  // is free with the margin dropped and that a straight move reaches without coming nearer the
  // mapped obstacles than the UAV is. The query is then planned from there, and the path starts
  // with that move (the ground truth still checks it).
  std::optional<Eigen::Vector3d> escapePoint(const PlanningMap& map,
                                             const Eigen::Vector3d& p) const;

  // The trees and the first path of an RRT-Rope query, for the renders.
  static void captureTrees(const planner::RrtRope& rope, PlanAttempt& attempt);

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
                             const std::vector<Eigen::Vector3d>* near = nullptr);

  // Whether a change in the block of 16^3 voxels whose first key is `k` can change what a check
  // of the polyline reads: the cells within a voxel of its segments, each of whose stored
  // distances depends only on the voxels within the map's distance cap of it. Three voxels of
  // slack; a block counts by its bounding sphere.
  bool blockNear(const octomap::OcTreeKey& k, const std::vector<Eigen::Vector3d>& polyline) const;

  // Whether the rest of the path, from the UAV's position, is still free in the live map.
  bool restIsFree(const PathFollower& follower);

  // --- the phases of Flight::run, in flight order ------------------------------------------

  // A fresh report, callbacks and clocks; the hover time of a survey.
  void begin(const std::function<void(const FlightProgress&)>& on_progress,
             const std::function<void(const Sweep&)>& on_each_sweep);

  // The exploration route's length, home to mission_end.
  [[nodiscard]] double routeLength_m() const;

  // Tells the progress callback where the flight is. `leg_left_s` is the planned time left of
  // the current leg or hover; after_s holds the legs planned after it. The mission fraction
  // moves on by the share of the remaining time that the time since the last report took, so
  // that it is t / (planned time) while the plan holds and never goes back when it grows.
  void notify(const char* phase, double fraction, double leg_left_s);

  void notifyDone() {
    mission_fraction = 1.0;
    fraction_t = t;
    if (progress) progress(FlightProgress{t, "done", 1.0, 1.0, 0.0});
  }

  // The simulated time is capped (max_mission_time_s) in every loop of the flight; a mission
  // that cannot fit in the cap at all (a crawling speed, a mount that turns once a day) fails
  // before flying.
  bool missionFits();

  // Hovers at p for one survey, scanning. `p` by value: callers pass the trajectory's last
  // sample, and record() appends to (and may reallocate) the trajectory.
  void hover(const Eigen::Vector3d p, const char* phase);

  // Flies the exploration route from home to mission_end. False when the mission cap ran out.
  bool explore();

  [[nodiscard]] UavLimits returnLimits() const {
    return UavLimits{scenario.uav.max_speed_mps, scenario.uav.max_accel_mps2};
  }

  // Plans home from mission_end and flies the plan, checking the rest of the path against the
  // live map and replanning when an update blocks it. True when the UAV landed; `timed_out`
  // when the mission cap ran out on the way.
  bool returnHome(bool& timed_out);

  // FaultOptions' phantom obstacle, phantom_ahead_m along the path from the UAV. True when it
  // was placed.
  bool addPhantomAhead(const PathFollower& follower, const UavState& st);

  // FaultOptions::home_blocked_at_s: a phantom obstacle on home. True when it was placed.
  bool addPhantomAtHome();

  // After a failed query (the UAV braked and hovers at stopped_at, the failure said why):
  // hovers for a survey and asks again from there, at most max_plan_retries times. The path,
  // with the stop and the failure cleared; none when every retry failed (the last failure is
  // kept, and the UAV hovers).
  std::optional<std::vector<Eigen::Vector3d>> planAfterStop(int& retries_left);

  // Abandoning the path: brake along it (free in the map at the last check) at the
  // deceleration limit, still scanning; the UAV is then stopped at stopped_at.
  void brake(const PathFollower& follower, double& flown_before, const UavState& st);

  // What the failure says of the stop: " (the UAV <how> at [x, y, z])", with the retries the
  // return made after a failed query, if any.
  [[nodiscard]] std::string stopText(const char* how) const;

  // The mission: take-off survey, exploration, survey, return, verdict (Flight::run).
  void fly();

  // The verdict. The ground-truth monitor's come first in the failure, before the planner's or
  // the mission's own (often a consequence: no path home from where the UAV strayed to).
  void judge(bool landed);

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
  std::uint64_t live_map_inserts = 0;        ///< mapper inserts the live map has seen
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
  double t = 0.0;                 ///< simulated time of the flight
  double survey_s = 0.0;          ///< hover time of a survey (home, mission_end, a stop)
  std::deque<std::pair<double, Sweep>> pending;  // cast sweeps and when they reach the map
  int drop_left = 0;                             // sweeps still to lose in the current burst
  int timeouts_given = 0;                        // FaultOptions::plan_timeouts spent so far
  bool escape_pending = false;  // the last plan starts with a move out of the inflation
  bool escape_active = false;   // the path flown does (its first segment is not re-checked)
  bool flown = false;
  // The insert under way (FlightOptions::map_alongside); last, so that it goes first.
  Sweep mapping_sweep;
  bool mapping_busy = false;
  tbb::task_group mapping;

  ~Impl() {
    try {
      settleMap();
    } catch (
        ...) {  // NOLINT(bugprone-empty-catch): the flight already failed; nothing to report to
    }
  }
};

}  // namespace rope::sim
