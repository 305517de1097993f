#include "flight_paths.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace rope::sim::flight_paths {

std::vector<Eigen::Vector3d> distinctPoints(const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : points) {
    if (out.empty() || (p - out.back()).norm() > 1e-9) out.push_back(p);
  }
  return out;
}

// The polyline `path` from arc length `from_m` to `to_m` (clamped to its length).
std::vector<Eigen::Vector3d> subPath(const std::vector<Eigen::Vector3d>& path, double from_m,
                                     double to_m) {
  std::vector<Eigen::Vector3d> out;
  double at = 0.0;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const double len = (path[k + 1] - path[k]).norm();
    const double a = std::clamp(from_m - at, 0.0, len);
    const double b = std::clamp(to_m - at, 0.0, len);
    if (b > a || (out.empty() && b >= a && at + len >= from_m)) {
      const Eigen::Vector3d dir =
          len > 0.0 ? Eigen::Vector3d((path[k + 1] - path[k]) / len) : Eigen::Vector3d::Zero();
      const Eigen::Vector3d pa = path[k] + a * dir;
      if (out.empty() || (pa - out.back()).norm() > 1e-9) out.push_back(pa);
      const Eigen::Vector3d pb = path[k] + b * dir;
      if ((pb - out.back()).norm() > 1e-9) out.push_back(pb);
    }
    at += len;
    if (at >= to_m) break;
  }
  return out;
}

// The time to fly a path of `length_m` from rest to rest at `limits` (a trapezoid, or a
// triangle when the path is too short to reach the speed): the plan for a leg, corners aside.
double followTime_s(double length_m, const UavLimits& limits) {
  const double v = limits.max_speed_mps;
  const double a = limits.max_accel_mps2;
  if (!(length_m > 0.0) || !(v > 0.0) || !(a > 0.0)) return 0.0;
  if (length_m >= v * v / a) return length_m / v + v / a;
  return 2.0 * std::sqrt(length_m / a);
}

// The planned time left on a leg flown by `follower` since `started_s` (now `now_s`): the
// plan's rest, or the distance left at full speed once the leg runs late.
double legLeft_s(const PathFollower& follower, const UavLimits& limits, double started_s,
                 double now_s) {
  const double planned = followTime_s(follower.length_m(), limits) - (now_s - started_s);
  const double at_speed = (follower.length_m() - follower.state().arc_m) / limits.max_speed_mps;
  return std::max({planned, at_speed, 0.0});
}

}  // namespace rope::sim::flight_paths
