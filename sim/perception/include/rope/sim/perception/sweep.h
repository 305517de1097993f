#pragma once
/// @file
/// One revolution of a rotating lidar: per-column sensor origins, per-ray directions and ranges, in
/// the world frame.

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rope::sim {

/// A lidar sweep in the world frame. Ray i belongs to column i / beams and beam i % beams.
/// A ray without a return (dropout, nothing within range, hit closer than the minimum range) has a
/// NaN range; its direction is still set, so mappers can clear free space along it.
struct Sweep {
  std::uint64_t index = 0;    ///< sweep counter (keys the noise generator)
  double start_time_s = 0.0;  ///< time of column 0, seconds
  double duration_s = 0.0;    ///< one revolution, seconds
  int beams = 0;
  int columns = 0;
  double max_range_m = 0.0;                 ///< the sensor's maximum range
  std::vector<Eigen::Vector3f> origins;     ///< per column: sensor origin, metres, world frame
  std::vector<Eigen::Vector3f> directions;  ///< per ray: unit direction, world frame
  std::vector<float> ranges_m;              ///< per ray: measured range (noise included) or NaN

  [[nodiscard]] std::size_t rays() const { return ranges_m.size(); }
  [[nodiscard]] bool hasReturn(std::size_t i) const { return !std::isnan(ranges_m[i]); }
  [[nodiscard]] int column(std::size_t i) const { return static_cast<int>(i / beams); }
  [[nodiscard]] int beam(std::size_t i) const { return static_cast<int>(i % beams); }
  [[nodiscard]] const Eigen::Vector3f& origin(std::size_t i) const { return origins[i / beams]; }
  /// End point of ray i (metres, world frame). @pre hasReturn(i).
  [[nodiscard]] Eigen::Vector3f point(std::size_t i) const {
    return origin(i) + ranges_m[i] * directions[i];
  }
  /// Number of rays with a return.
  [[nodiscard]] std::size_t returns() const;
};

}  // namespace rope::sim
