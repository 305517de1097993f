#include "rope/sim/flight/path_follower.h"

#include "rope/sim/core/errors.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace rope::sim {
namespace {

void requirePositive(double v, const char* field) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw InputError("", field, std::to_string(v), "must be a positive finite number");
  }
}

}  // namespace

void UavLimits::validate() const {
  requirePositive(max_speed_mps, "uav.max_speed_mps");
  requirePositive(max_accel_mps2, "uav.max_accel_mps2");
  requirePositive(corner_time_s, "uav.corner_time_s");
}

PathFollower::PathFollower(std::vector<Eigen::Vector3d> path, UavLimits limits,
                           double initial_speed_mps)
    : path_(std::move(path)), limits_(limits) {
  limits_.validate();
  if (path_.size() < 2)
    throw InputError("", "path", std::to_string(path_.size()), "needs 2 points");
  for (std::size_t k = 0; k < path_.size(); ++k) {
    if (!path_[k].allFinite()) {
      throw InputError("", "path[" + std::to_string(k) + "]", "", "coordinates must be finite");
    }
  }
  const std::size_t n = path_.size();
  cumulative_m_.assign(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) {
    const double len = (path_[k] - path_[k - 1]).norm();
    if (len <= 0.0) {
      throw InputError("", "path[" + std::to_string(k) + "]", "", "repeats the previous point");
    }
    cumulative_m_[k] = cumulative_m_[k - 1] + len;
  }

  // Corner caps, then a backward pass so that every cap is reachable by braking at max_accel.
  const double a = limits_.max_accel_mps2;
  vertex_speed_.assign(n, limits_.max_speed_mps);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const Eigen::Vector3d d0 = (path_[k] - path_[k - 1]).normalized();
    const Eigen::Vector3d d1 = (path_[k + 1] - path_[k]).normalized();
    const double half_sin = 0.5 * (d1 - d0).norm();  // sin(theta/2)
    if (half_sin > 1e-9) {
      vertex_speed_[k] =
          std::min(limits_.max_speed_mps, a * limits_.corner_time_s / (2.0 * half_sin));
    }
  }
  vertex_speed_[n - 1] = 0.0;
  for (std::size_t k = n - 1; k-- > 0;) {
    const double len = cumulative_m_[k + 1] - cumulative_m_[k];
    vertex_speed_[k] = std::min(
        vertex_speed_[k], std::sqrt(vertex_speed_[k + 1] * vertex_speed_[k + 1] + 2 * a * len));
  }

  speed_ =
      std::clamp(std::isfinite(initial_speed_mps) ? initial_speed_mps : 0.0, 0.0, vertex_speed_[0]);
  state_.position = path_.front();
  state_.velocity = speed_ * (path_[1] - path_[0]).normalized();
}

double PathFollower::speedLimitAt(double arc_m) const {
  const auto it = std::upper_bound(cumulative_m_.begin(), cumulative_m_.end(), arc_m);
  if (it == cumulative_m_.end()) return 0.0;
  const std::size_t next = static_cast<std::size_t>(it - cumulative_m_.begin());
  const double to_next = cumulative_m_[next] - arc_m;
  const double v_next = vertex_speed_[next];
  return std::min(limits_.max_speed_mps,
                  std::sqrt(v_next * v_next + 2.0 * limits_.max_accel_mps2 * to_next));
}

Eigen::Vector3d PathFollower::positionAt(double arc_m, std::size_t* segment) const {
  const auto it = std::upper_bound(cumulative_m_.begin(), cumulative_m_.end(), arc_m);
  std::size_t k =
      it == cumulative_m_.begin() ? 0 : static_cast<std::size_t>(it - cumulative_m_.begin()) - 1;
  k = std::min(k, path_.size() - 2);
  *segment = k;
  const double len = cumulative_m_[k + 1] - cumulative_m_[k];
  const double t = std::clamp((arc_m - cumulative_m_[k]) / len, 0.0, 1.0);
  return path_[k] + t * (path_[k + 1] - path_[k]);
}

UavState PathFollower::step(double dt_s) {
  if (!std::isfinite(dt_s) || dt_s <= 0.0) {
    throw InputError("", "dt_s", std::to_string(dt_s), "must be a positive finite number");
  }
  state_.time_s += dt_s;
  if (finished_) {
    state_.velocity.setZero();
    return state_;
  }
  const double a = limits_.max_accel_mps2;
  const double length = cumulative_m_.back();
  double v_new = std::min(speed_ + a * dt_s, limits_.max_speed_mps);
  double s_new = state_.arc_m + 0.5 * (speed_ + v_new) * dt_s;
  const double allowed = speedLimitAt(std::min(s_new, length));
  if (v_new > allowed) {
    v_new = std::max(allowed, speed_ - a * dt_s);
    s_new = state_.arc_m + 0.5 * (speed_ + v_new) * dt_s;
  }
  // On the braking curve v = sqrt(2 a d) the end is reached within a step once d < 2 a dt^2,
  // at a speed of about 2 a dt: that last step stops the UAV (as does a remainder shorter than
  // what one step at rest would cover).
  if (s_new >= length - 0.5 * a * dt_s * dt_s) {
    s_new = length;
    v_new = 0.0;
    finished_ = true;
  }
  speed_ = v_new;
  state_.arc_m = s_new;
  state_.position = positionAt(s_new, &segment_);
  state_.velocity = speed_ * (path_[segment_ + 1] - path_[segment_]).normalized();
  return state_;
}

}  // namespace rope::sim
