#pragma once
/// @file
/// The closed-loop return-to-home mission of the paper, on a simulated clock: take off at home,
/// fly the exploration route to mission_end while the lidar scans and the map grows, plan home on
/// the live map, fly the path while still scanning, replan when a map update blocks the rest of
/// the path, land at home. Every control step is checked against the true mesh.

#include "rope/planner/plan_result.h"
#include "rope/planner/planner.h"
#include "rope/planner/rrt_rope_auto.h"
#include "rope/sim/map/mapper.h"
#include "rope/sim/mesh/mesh_world.h"
#include "rope/sim/scenario/scenario.h"
#include "rope/sim/perception/sweep.h"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace rope::sim {

/// Sensor and map faults injected into a flight, to test that it lands without contact or stops
/// safely. All are off by default; every draw is keyed by the flight's seed and the sweep index.
struct FaultOptions {
  /// Chance, at each sweep, that a burst of lost sweeps starts there (the whole sweep never
  /// reaches the map), in [0, 1].
  double sweep_drop_probability = 0.0;
  int sweep_drop_burst = 1;  ///< consecutive sweeps lost per burst, in [1, 1000]
  /// Every sweep reaches the map this long after it ends (a late sensor), in [0, 60] s.
  double sweep_delay_s = 0.0;
  /// At this simulated time of the return leg (< 0: never), a phantom obstacle (a ball of
  /// occupied voxels, as a sensor glitch would leave) appears in the map on the path
  /// phantom_ahead_m ahead of the UAV: a map update that blocks the current path mid-segment.
  double phantom_at_s = -1.0;
  double phantom_radius_m = 0.5;  ///< in (0, 10]
  double phantom_ahead_m = 3.0;   ///< in (0, 100]
  /// A blinded sector of the lidar: the columns whose azimuth in the sensor frame lies in
  /// [blind_sector_from_deg, blind_sector_from_deg + blind_sector_deg) return nothing, as behind
  /// mud on the window or a bent guard. 0: none; in [0, 360].
  double blind_sector_deg = 0.0;
  double blind_sector_from_deg = 0.0;  ///< in [0, 360)
  /// The planner times out: the first this many queries after the return's first plan are
  /// given a deadline that has already passed. In [0, 1000].
  int plan_timeouts = 0;
  /// At this simulated time of the return leg (< 0: never), home becomes blocked in the map: a
  /// phantom obstacle of phantom_radius_m appears on it (a vehicle parked on the pad).
  double home_blocked_at_s = -1.0;

  /// @throws InputError (field "faults.<name>") when a value is out of range.
  void validate() const;
};

/// Settings of a mission that the scenario file does not hold.
struct FlightOptions {
  std::uint64_t seed = 1;              ///< seeds the lidar noise (the planner has its own seed)
  double control_dt_s = 0.05;          ///< control and ground-truth step, simulated seconds
  double replan_check_period_s = 1.0;  ///< how often the rest of the path is re-checked
  /// The re-check keeps this fraction of the safety margin (the plans keep all of it): an update
  /// that only narrows the margin round the path does not turn the UAV away from it; one that
  /// takes more does. In [0, 1].
  double recheck_margin_fraction = 0.5;
  /// Hover time at take-off and at mission_end before planning, so that the spinning mount
  /// completes its coverage around the UAV. Negative: one turn of the mount (one lidar revolution
  /// for a fixed mount).
  double survey_s = -1.0;
  double plan_time_limit_s = 5.0;  ///< wall-clock budget of each planning query
  int max_replans = 20;            ///< more than this many replans fails the mission
  /// After a planning query that fails during the return (a timeout, the UAV's position or home
  /// blocked in the map), the UAV brakes, hovers for a survey (the map keeps growing) and asks
  /// again from where it hovers, this many times at most before it stays there. In [0, 100].
  int max_plan_retries = 3;
  double max_mission_time_s = 3600.0;  ///< simulated-time guard against a flight that never ends
  int threads = 0;                     ///< lidar and mapping threads, 0 = all cores
  /// Each sweep is inserted into the map on another thread while the flight goes on and casts
  /// the next: the lidar and the ground truth never read the map, and whatever does (the path
  /// checks, the planner, a phantom, the end of the flight) waits for the inserts first. The
  /// inserts keep their order, so the flight is the same either way; false (or threads = 1):
  /// insert at once, on the calling thread.
  bool map_alongside = true;
  /// A path check brings into the planning map only the updated blocks within reach of the
  /// rest of the path (the check reads nothing else); the others wait for the next check that
  /// reaches them or the next plan, which reads all. The checks' answers are the same; false:
  /// every check reads every updated block.
  bool defer_far_map_updates = true;
  /// Where the return leg goes; unset: the scenario's home. The UAV always takes off at home.
  std::optional<Eigen::Vector3d> return_goal;
  FaultOptions faults;  ///< injected faults (none by default)

  /// @throws InputError when a value is out of range.
  void validate() const;
};

/// A sample of the flown trajectory.
struct TrajectorySample {
  double time_s = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

/// One planning query of the mission and what it produced.
struct PlanAttempt {
  double sim_time_s = 0.0;  ///< simulated time of the query
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();
  planner::PlanResult result;
  double margin_m = 0.0;  ///< safety margin the query was planned with
  /// Wall-clock time of the planner's solve() calls for this query (both, when the query was
  /// repeated without the margin): the t of g_t = c / v + t, without the planning map's update.
  double solve_s = 0.0;
  /// With a delta-choosing planner (planner::RrtRopeAuto, `delta_m: auto`): what each candidate
  /// delta gave and which was kept; unset otherwise.
  std::optional<planner::DeltaSelection> delta_selection;
  /// For the renders, when the planner exposes its trees: the first path found (tau_raw) and the
  /// edges of tree A and tree B after shortening.
  std::vector<Eigen::Vector3d> raw_path;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> tree_a_edges;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> tree_b_edges;
};

/// Where the wall-clock time of a mission went.
struct FlightTiming {
  /// Wall time of each step. With FlightOptions::map_alongside the insertion (and on_sweep)
  /// runs beside the rest, so lidar_s and mapping_s overlap and may add up to more than wall_s.
  double lidar_s = 0.0;         ///< ray casting
  double mapping_s = 0.0;       ///< OctoMap insertion (and on_sweep, which runs beside it)
  double planning_map_s = 0.0;  ///< building the inflated planning map (EDT)
  double planning_s = 0.0;      ///< path finding and shortening
  double truth_s = 0.0;         ///< ground-truth clearance checks
  double wall_s = 0.0;          ///< the whole mission
};

/// The outcome of a mission.
struct FlightReport {
  bool success = false;
  std::string failure;  ///< why the mission failed; empty on success
  int exit_code = 0;    ///< the rope_* exit code that fits the failure (cli.h)
  int collisions = 0;   ///< contact episodes: the UAV's sphere met the true mesh or
                        ///< crossed it between two control steps
  /// Episodes of the UAV's centre outside the mine's free space (MeshWorld::inFreeSpace: out of
  /// the region, or |winding number| <= 1/2) without touching the mesh: it left through an
  /// opening of an open mesh. A failure of its own (not a contact).
  int left_region = 0;
  std::optional<Eigen::Vector3d> left_region_at;  ///< where the first such episode began
  double left_region_time_s = 0.0;                ///< when (simulated), if left_region > 0
  double min_clearance_m = 0.0;  ///< minimum distance of the UAV centre to the true mesh
  Eigen::Vector3d min_clearance_at = Eigen::Vector3d::Zero();
  std::vector<TrajectorySample> trajectory;
  std::vector<PlanAttempt> plans;  ///< the first is the return plan from mission_end
  double explore_length_m = 0.0;   ///< flown from home to mission_end
  double return_length_m = 0.0;    ///< flown from mission_end back home
  double explore_time_s = 0.0;     ///< simulated
  double flight_time_s = 0.0;      ///< simulated, the whole mission
  int replans = 0;
  /// The return was abandoned (no path, too many replans): the UAV braked along its path at its
  /// deceleration limit and hovered where it stopped, at stopped_at.
  bool stopped = false;
  Eigen::Vector3d stopped_at = Eigen::Vector3d::Zero();
  std::size_t sweeps_dropped = 0;  ///< sweeps lost by FaultOptions::sweep_drop_probability
  int phantoms = 0;  ///< phantom obstacles injected (FaultOptions::phantom_at_s, home_blocked_at_s)
  /// Queries asked again after a failed one, from where the UAV hovered
  /// (FlightOptions::max_plan_retries).
  int plan_retries = 0;
  /// Replans whose start lay within the safety margin in the map and that were planned with the
  /// UAV radius alone (the ground-truth check still applies).
  int margin_fallbacks = 0;
  /// Replans whose start was blocked in the map even with the margin dropped, planned from the
  /// nearest point out of the inflation instead, with the move there first.
  int start_escapes = 0;
  std::size_t sweeps = 0;
  std::size_t rays = 0;
  FlightTiming timing;
};

/// What a progress callback is told.
struct FlightProgress {
  double sim_time_s = 0.0;
  std::string phase;      ///< "explore", "survey", "plan", "return", "done"
  double fraction = 0.0;  ///< of the current phase's path (starts again at 0 on a replan)
  /// Of the whole mission, one fraction per run: simulated time over the mission's planned time
  /// (sim_time_s + remaining_s), revised without going back. Each report advances it by the
  /// share of what remained that the simulated time since the last report took, so it never
  /// decreases, follows sim_time_s / planned time exactly while the plan holds, slows down when
  /// the plan grows (a replan, a longer path home), and is 1 at "done".
  double mission_fraction = 0.0;
  /// The simulated time the mission still plans (the rest of the current leg or hover and the
  /// legs after it: surveys, and before the first plan home the way back along the route). May
  /// grow from one report to the next.
  double remaining_s = 0.0;
};

/// Runs one mission. Not copyable; holds the map, which callers read afterwards.
///
/// Determinism: the simulated clock does not advance while planning, the lidar noise is keyed by
/// the seed, and the mapper's updates are ordered, so the same seed gives the same flight whatever
/// the thread count (the planner's wall-clock budget is the one exception: a query that ends on
/// its deadline may differ from run to run).
class Flight {
 public:
  /// The world is the ground truth; the planner plans on the UAV's own map.
  /// @throws InputError when the scenario or the options are invalid.
  Flight(const Scenario& scenario, const MeshWorld& world, planner::Planner& planner,
         FlightOptions options);
  ~Flight();
  Flight(const Flight&) = delete;
  Flight& operator=(const Flight&) = delete;

  /// Flies the mission, once per Flight (the map it builds persists for mapper()). A failure
  /// (contact, no path, too many replans) is reported, not thrown.
  /// @throws std::logic_error when called a second time.
  /// `on_sweep` sees every lidar sweep that reaches the map (e.g. to accumulate the cloud), in
  /// order, on another thread while the mapper inserts it and the flight goes on: it must not
  /// read the flight's map.
  FlightReport run(const std::function<void(const FlightProgress&)>& progress = {},
                   const std::function<void(const Sweep&)>& on_sweep = {});

  /// The map built so far.
  [[nodiscard]] const Mapper& mapper() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rope::sim
