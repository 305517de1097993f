#pragma once
/// @file
/// A rotating multi-beam lidar (Ouster OS1, Velodyne VLP-16) on a tilted, optionally spinning
/// mount, cast against the Bullet triangle mesh of the world.

#include "rope/sim/perception/sweep.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

class btBvhTriangleMeshShape;

namespace rope::sim {

/// Parameters of a rotating lidar. Beams fan out in elevation; the head turns about the sensor z
/// axis, column 0 looking along sensor +x, azimuth growing counter-clockwise.
struct LidarSpec {
  std::string name;
  std::vector<double>
      beam_elevation_deg;            ///< one entry per beam, degrees above the sensor x-y plane
  int columns = 1024;                ///< firings per revolution
  double rate_hz = 10.0;             ///< revolutions per second
  double min_range_m = 0.3;          ///< returns closer than this are dropped
  double max_range_m = 120.0;        ///< nothing is seen farther than this
  double noise_sigma_m = 0.0;        ///< standard deviation of Gaussian range noise
  double dropout_probability = 0.0;  ///< chance that a ray returns nothing, in [0, 1]

  [[nodiscard]] int beams() const { return static_cast<int>(beam_elevation_deg.size()); }
  /// Sets `beams` elevations spread evenly over [-fov/2, +fov/2] degrees (one beam: 0).
  void setUniformBeams(int beams, double vertical_fov_deg);
  /// @throws InputError (file `where`, field "lidar.<name>") on a non-positive count, size or rate,
  ///         min_range_m >= max_range_m, a negative sigma, a probability outside [0, 1], or an
  ///         elevation outside [-90, 90] degrees or not finite.
  void validate(const std::string& where = {}) const;
};

/// Presets with the figures of the datasheets: "os1-64" (64 beams over 33.2 deg, 1024 columns,
/// 10 Hz, 120 m), "os1-128" (128 beams over 45 deg, 2048 columns, 10 Hz, 120 m), "vlp-16" (16 beams
/// over +-15 deg, 1800 columns at 10 Hz, 100 m). Noise and dropout are zero; set them after.
/// @throws InputError (field "lidar.preset") for any other name.
LidarSpec lidarPreset(const std::string& name);

/// How the lidar sits on the UAV: first tilted by tilt_deg about the body y axis (90 deg puts the
/// rotation axis horizontal, so the head sweeps floor and roof), then the tilted sensor turns about
/// the body z axis at spin_rate_hz (0 for a fixed mount), starting at spin_phase_deg at t = 0.
struct LidarMount {
  double tilt_deg = 0.0;
  double spin_rate_hz = 0.0;
  double spin_phase_deg = 0.0;
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  ///< sensor origin in the body frame

  /// Sensor frame in the body frame at time t_s.
  [[nodiscard]] Eigen::Isometry3d sensorInBody(double t_s) const;
};

/// The UAV body pose in the world at a given time (seconds).
using PoseAtTime = std::function<Eigen::Isometry3d(double t_s)>;

/// How far the ray o + t d (|d| = 1) stays in the world's free space up to end_m, given whether
/// Bullet found a triangle at end_m (MeshWorld::freeRayLength): end_m when it stays free, else
/// where it leaves. Thread-safe.
using RayBound = std::function<double(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                      double end_m, bool met_triangle)>;

/// A rotating lidar. Each column is cast from the pose at its own firing time
/// t = start + column / (columns * rate_hz). Rays are cast in parallel (TBB) and written by index;
/// the range noise and the dropouts come from a counter-based generator keyed by (seed, sweep
/// index, column, beam), so a sweep is bit-identical whatever the thread count.
class Lidar {
 public:
  /// @throws InputError as LidarSpec::validate.
  Lidar(LidarSpec spec, LidarMount mount, std::uint64_t seed);

  [[nodiscard]] const LidarSpec& spec() const { return spec_; }
  [[nodiscard]] const LidarMount& mount() const { return mount_; }
  /// Seconds per revolution.
  [[nodiscard]] double period_s() const { return 1.0 / spec_.rate_hz; }
  /// Rays per sweep.
  [[nodiscard]] std::size_t raysPerSweep() const {
    return static_cast<std::size_t>(spec_.columns) * spec_.beams();
  }

  /// Casts one revolution against `shape` (vertices in world coordinates, identity transform, as
  /// MeshWorld::shape()), both triangle faces counting. Bullet's BVH finds the candidate
  /// triangles (btBvhTriangleMeshShape::performRaycast, first over a short stretch guessed from
  /// the neighbouring rays, then over the rest), and the range is computed on them in double
  /// precision, so it does not depend on the guess. A ray returns nothing when it drops out (drawn
  /// before casting), meets nothing within max_range_m, or first meets the mesh closer than
  /// min_range_m; otherwise its range is the exact one plus N(0, noise_sigma_m), floored at 0.
  /// body_pose is called once per column, in column order, from the calling thread.
  ///
  /// With `bound`, a ray cannot leave the world's free space through an opening of the mesh (a
  /// hole in a wall, an open tunnel end, the edge of the mine's region): a ray that meets
  /// nothing, or first meets a triangle from behind (its winding says the ray was already in the
  /// rock), is handed to `bound`, and returns where it left the free space, as a real lidar's
  /// beam would stop at the rock that the mesh is missing there. A ray that meets a triangle from
  /// the front costs nothing more, so a closed, consistently wound mesh gives the same sweep with
  /// and without it.
  /// @param threads 0 for all cores, else the number of worker threads.
  [[nodiscard]] Sweep scan(const btBvhTriangleMeshShape& shape, const PoseAtTime& body_pose,
                           double start_time_s, std::uint64_t sweep_index, int threads = 0,
                           const RayBound& bound = {}) const;

  /// Unit ray direction of (column, beam) in the sensor frame.
  [[nodiscard]] Eigen::Vector3d sensorDirection(int column, int beam) const;

 private:
  LidarSpec spec_;
  LidarMount mount_;
  std::uint64_t seed_;
  std::vector<double> cos_el_, sin_el_;
};

}  // namespace rope::sim
