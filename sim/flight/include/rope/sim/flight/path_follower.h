#pragma once
/// @file
/// A point UAV that flies a polyline: it tracks the straight segments exactly and limits its speed
/// and acceleration along the path.

#include <Eigen/Core>

#include <vector>

namespace rope::sim {

/// Limits of the point-UAV model.
struct UavLimits {
  double max_speed_mps = 2.0;   ///< cruise speed cap along the path
  double max_accel_mps2 = 1.0;  ///< along-path acceleration and braking cap
  /// Time over which a real multirotor would round a corner. At a corner of turn angle theta the
  /// velocity vector changes by 2 v sin(theta/2); the follower slows so that this change needs no
  /// more than max_accel_mps2 * corner_time_s.
  double corner_time_s = 0.5;

  /// @throws InputError when a limit is not a positive finite number.
  void validate() const;
};

/// The UAV's state on the path at one instant.
struct UavState {
  double time_s = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double arc_m = 0.0;  ///< distance flown along the path so far
};

/// Flies a polyline with a trapezoidal speed profile along arc length: accelerate at
/// max_accel_mps2 up to max_speed_mps, brake in time for every corner's speed limit, stop at the
/// last waypoint. The position always lies on the polyline, so a certified path stays certified.
///
/// A new path (after a replan) starts from the UAV's current speed projected on the new first
/// segment, clamped by that segment's limits.
class PathFollower {
 public:
  /// @pre path has at least two points, consecutive points distinct, all finite.
  /// @throws InputError otherwise, or when limits are invalid.
  PathFollower(std::vector<Eigen::Vector3d> path, UavLimits limits, double initial_speed_mps = 0.0);

  /// Advances the simulated clock by dt_s (> 0) and returns the new state.
  UavState step(double dt_s);

  [[nodiscard]] const UavState& state() const { return state_; }
  [[nodiscard]] bool finished() const { return finished_; }
  [[nodiscard]] double length_m() const { return cumulative_m_.back(); }
  [[nodiscard]] const std::vector<Eigen::Vector3d>& path() const { return path_; }
  /// Index of the segment the UAV is on (segment k joins path[k] and path[k+1]).
  [[nodiscard]] std::size_t segment() const { return segment_; }
  /// Current speed along the path.
  [[nodiscard]] double speed_mps() const { return speed_; }

 private:
  [[nodiscard]] double speedLimitAt(double arc_m) const;
  [[nodiscard]] Eigen::Vector3d positionAt(double arc_m, std::size_t* segment) const;

  std::vector<Eigen::Vector3d> path_;
  std::vector<double> cumulative_m_;  ///< arc length at each waypoint
  std::vector<double> vertex_speed_;  ///< speed cap at each waypoint after the backward pass
  UavLimits limits_;
  UavState state_;
  double speed_ = 0.0;
  std::size_t segment_ = 0;
  bool finished_ = false;
};

}  // namespace rope::sim
