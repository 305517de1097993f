#pragma once
// The small-room flights of the sim tests: one set of lidar, UAV, map and planner settings
// (as tests/fly_cli_test.cc writes them for rope_fly), and one way to fly a scenario with
// RRT-Rope on a single thread.

#include "rope/planner/rrt_rope.h"
#include "rope/sim/flight/flight.h"
#include "rope/sim/scenario/scenario.h"

#include <functional>
#include <string>

namespace rope::sim::test {

// The blocks of a room scenario after its mesh and points: a vlp-16 on a spinning mount, a
// 0.2 m UAV with a 0.15 m margin, a 0.1 m map that treats unknown space as blocked.
inline std::string roomFlightSettingsYaml() {
  return "lidar:\n  preset: vlp-16\n  mount_tilt_deg: 90\n  mount_spin_rate_hz: 1.0\n"
         "  noise_sigma_m: 0.0\n  dropout_probability: 0.0\n"
         "uav:\n  radius_m: 0.2\n  safety_margin_m: 0.15\n  speed_mps: 2.0\n"
         "  max_speed_mps: 2.0\n  max_accel_mps2: 2.0\n"
         "map:\n  resolution_m: 0.1\n  unknown_is_blocked: true\n  max_clear_range_m: 15\n"
         "planner:\n  delta_m: 0.3\n  seed: 3\n  time_limit_s: 5\n";
}

// Flies `scenario` in `world` with RRT-Rope (the scenario's delta and seed), flight seed 5, one
// thread (unless `tweak` changes the options), and the given faults; `progress` gets the flight's
// progress reports; `after` sees the flight once it has flown (e.g. its map).
inline FlightReport flyRoom(const Scenario& scenario, const MeshWorld& world,
                            const FaultOptions& faults = {},
                            const std::function<void(FlightOptions&)>& tweak = {},
                            const std::function<void(const Flight&)>& after = {},
                            const std::function<void(const FlightProgress&)>& progress = {}) {
  planner::RrtRopeOptions o;
  o.delta_m = scenario.planner.delta_m;
  o.seed = scenario.planner.seed;
  planner::RrtRope rope(o);
  FlightOptions options;
  options.seed = 5;
  options.threads = 1;
  options.faults = faults;
  if (tweak) tweak(options);
  Flight flight(scenario, world, rope, options);
  FlightReport report = flight.run(progress);
  if (after) after(flight);
  return report;
}

}  // namespace rope::sim::test
