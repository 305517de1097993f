// Path arithmetic of the closed-loop flight: waypoints, parts of a polyline and leg times.
#pragma once

#include "rope/sim/flight/path_follower.h"

#include <Eigen/Core>

#include <chrono>
#include <vector>

namespace rope::sim::flight_paths {

using Clock = std::chrono::steady_clock;

inline double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Removes consecutive duplicates so that the follower gets distinct waypoints.
std::vector<Eigen::Vector3d> distinctPoints(const std::vector<Eigen::Vector3d>& points);

// The polyline `path` from arc length `from_m` to `to_m` (clamped to its length).
std::vector<Eigen::Vector3d> subPath(const std::vector<Eigen::Vector3d>& path, double from_m,
                                     double to_m);

// The time to fly a path of `length_m` from rest to rest at `limits` (a trapezoid, or a
// triangle when the path is too short to reach the speed): the plan for a leg, corners aside.
double followTime_s(double length_m, const UavLimits& limits);

// The planned time left on a leg flown by `follower` since `started_s` (now `now_s`): the
// plan's rest, or the distance left at full speed once the leg runs late.
double legLeft_s(const PathFollower& follower, const UavLimits& limits, double started_s,
                 double now_s);

}  // namespace rope::sim::flight_paths
