#include "rope/sim/perception/lidar.h"

#include "rope/sim/core/errors.h"
#include "random_hash.h"

#include <BulletCollision/CollisionShapes/btBvhTriangleMeshShape.h>
#include <BulletCollision/CollisionShapes/btTriangleCallback.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace rope::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
// Barycentric slack, so that a ray through a shared edge or vertex is not lost between the two
// triangles by rounding.
constexpr double kEdgeTolerance = 1e-9;

// Closest two-sided hit of the ray o + t d, t in [0, t_max], among the triangles Bullet's BVH
// reports; the hit parameter is computed in double precision (Moller-Trumbore), so it does not
// depend on the segment that was handed to the traversal.
class ClosestHit final : public btTriangleCallback {
 public:
  ClosestHit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max)
      : o_(o), d_(d), t_max_(t_max) {}

  void processTriangle(btVector3* tri, int /*part*/, int /*index*/) override {
    const Eigen::Vector3d a(tri[0].x(), tri[0].y(), tri[0].z());
    const Eigen::Vector3d e1 = Eigen::Vector3d(tri[1].x(), tri[1].y(), tri[1].z()) - a;
    const Eigen::Vector3d e2 = Eigen::Vector3d(tri[2].x(), tri[2].y(), tri[2].z()) - a;
    const Eigen::Vector3d p = d_.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-300) return;
    const double inv = 1.0 / det;
    const Eigen::Vector3d s = o_ - a;
    const double u = s.dot(p) * inv;
    if (u < -kEdgeTolerance || u > 1.0 + kEdgeTolerance) return;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d_.dot(q) * inv;
    if (v < -kEdgeTolerance || u + v > 1.0 + kEdgeTolerance) return;
    const double t = e2.dot(q) * inv;
    if (t >= 0.0 && t <= t_max_ && t < best_) {
      best_ = t;
      // d . (e1 x e2) = -det: the triangle faces the ray (its front towards the origin) when
      // det > 0.
      front_ = det > 0.0;
    }
  }

  [[nodiscard]] double best() const { return best_; }
  [[nodiscard]] bool front() const { return front_; }

 private:
  Eigen::Vector3d o_, d_;
  double t_max_;
  double best_ = std::numeric_limits<double>::infinity();
  bool front_ = true;
};

btVector3 bt(const Eigen::Vector3d& v) {
  return {static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z())};
}

// First hit within [0, max_m], trying the short segment [0, guess_m] first, then a little farther,
// then the rest: the BVH traversal visits every node the segment overlaps, so a segment that stops
// just past the wall is cheaper.
// `front` is set to whether the hit triangle faces the ray (true when nothing is hit).
double castRange(const btBvhTriangleMeshShape& shape, const Eigen::Vector3d& o,
                 const Eigen::Vector3d& d, double guess_m, double max_m, bool& front) {
  // performRaycast only reads the shape; Bullet just does not declare it const.
  auto* mesh_shape = const_cast<btBvhTriangleMeshShape*>(&shape);
  const double near_m = std::min(max_m, guess_m);
  ClosestHit near(o, d, near_m);
  mesh_shape->performRaycast(&near, bt(o), bt(o + near_m * d));
  front = near.front();
  if (near.best() <= near_m || near_m >= max_m) return near.best();
  const double mid_m = std::min(max_m, 1.2 * near_m + 1.0);
  ClosestHit mid(o, d, mid_m);
  mesh_shape->performRaycast(&mid, bt(o + (near_m - 1e-3) * d), bt(o + mid_m * d));
  front = mid.front();
  if (mid.best() <= mid_m || mid_m >= max_m) return mid.best();
  ClosestHit far(o, d, max_m);
  mesh_shape->performRaycast(&far, bt(o + (mid_m - 1e-3) * d), bt(o + max_m * d));
  front = far.front();
  return far.best();
}

}  // namespace

std::size_t Sweep::returns() const {
  return static_cast<std::size_t>(
      std::count_if(ranges_m.begin(), ranges_m.end(), [](float r) { return !std::isnan(r); }));
}

void LidarSpec::setUniformBeams(int beams, double vertical_fov_deg) {
  beam_elevation_deg.clear();
  if (beams <= 0) return;
  for (int b = 0; b < beams; ++b) {
    const double f = beams == 1 ? 0.5 : static_cast<double>(b) / (beams - 1);
    beam_elevation_deg.push_back(-0.5 * vertical_fov_deg + f * vertical_fov_deg);
  }
}

void LidarSpec::validate(const std::string& where) const {
  const std::string f = "lidar." + (name.empty() ? std::string("spec") : name);
  auto bad = [&](const std::string& field, double v, const std::string& why) {
    throw InputError(where, f + "." + field, std::to_string(v), why);
  };
  if (beam_elevation_deg.empty()) bad("beams", 0, "needs at least one beam");
  for (double e : beam_elevation_deg) {
    if (!std::isfinite(e) || e < -90.0 || e > 90.0)
      bad("beam_elevation_deg", e, "must be in [-90, 90]");
  }
  if (columns <= 0) bad("columns", columns, "must be positive");
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0) bad("rate_hz", rate_hz, "must be positive");
  if (!std::isfinite(min_range_m) || min_range_m < 0.0)
    bad("min_range_m", min_range_m, "must be >= 0");
  if (!std::isfinite(max_range_m) || max_range_m <= min_range_m) {
    bad("max_range_m", max_range_m, "must be finite and above min_range_m");
  }
  if (!std::isfinite(noise_sigma_m) || noise_sigma_m < 0.0)
    bad("noise_sigma_m", noise_sigma_m, "must be >= 0");
  if (!(dropout_probability >= 0.0 && dropout_probability <= 1.0)) {
    bad("dropout_probability", dropout_probability, "must be in [0, 1]");
  }
}

LidarSpec lidarPreset(const std::string& name) {
  LidarSpec s;
  s.name = name;
  if (name == "os1-64") {
    s.setUniformBeams(64, 33.2);
    s.columns = 1024;
    s.max_range_m = 120.0;
    s.min_range_m = 0.3;
  } else if (name == "os1-128") {
    s.setUniformBeams(128, 45.0);
    s.columns = 2048;
    s.max_range_m = 120.0;
    s.min_range_m = 0.3;
  } else if (name == "vlp-16") {
    s.setUniformBeams(16, 30.0);
    s.columns = 1800;
    s.max_range_m = 100.0;
    s.min_range_m = 0.5;
  } else {
    throw InputError("", "lidar.preset", name, "unknown lidar preset (os1-64, os1-128, vlp-16)");
  }
  s.rate_hz = 10.0;
  return s;
}

Eigen::Isometry3d LidarMount::sensorInBody(double t_s) const {
  const double spin = (spin_phase_deg + 360.0 * spin_rate_hz * t_s) * kDegToRad;
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.translation() = offset_m;
  m.linear() = (Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(tilt_deg * kDegToRad, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  return m;
}

Lidar::Lidar(LidarSpec spec, LidarMount mount, std::uint64_t seed)
    : spec_(std::move(spec)), mount_(std::move(mount)), seed_(seed) {
  spec_.validate();
  for (const double e : spec_.beam_elevation_deg) {
    cos_el_.push_back(std::cos(e * kDegToRad));
    sin_el_.push_back(std::sin(e * kDegToRad));
  }
}

Eigen::Vector3d Lidar::sensorDirection(int column, int beam) const {
  const double az = 2.0 * std::numbers::pi * column / spec_.columns;
  return {cos_el_[beam] * std::cos(az), cos_el_[beam] * std::sin(az), sin_el_[beam]};
}

Sweep Lidar::scan(const btBvhTriangleMeshShape& shape, const PoseAtTime& body_pose,
                  double start_time_s, std::uint64_t sweep_index, int threads,
                  const RayBound& bound) const {
  Sweep s;
  s.index = sweep_index;
  s.start_time_s = start_time_s;
  s.duration_s = period_s();
  s.beams = spec_.beams();
  s.columns = spec_.columns;
  s.max_range_m = spec_.max_range_m;
  s.origins.resize(s.columns);
  s.directions.resize(raysPerSweep());
  s.ranges_m.resize(raysPerSweep());
  const double column_dt = s.duration_s / s.columns;

  // Body poses are asked for in column order by one thread: the callback need not be thread-safe.
  std::vector<Eigen::Isometry3d> sensor_pose(s.columns);
  for (int c = 0; c < s.columns; ++c) {
    const double t = start_time_s + c * column_dt;
    sensor_pose[c] = body_pose(t) * mount_.sensorInBody(t);
  }

  // The first hit is searched for on a short segment first (castRange), its length guessed from
  // the same beam in the previous column of this task, or else the previous beam. Ranges do not
  // depend on the guess, so neither do the results on how the columns are split among threads.
  auto cast_columns = [&](const tbb::blocked_range<int>& r) {
    std::vector<double> previous_column(s.beams, -1.0);
    for (int c = r.begin(); c != r.end(); ++c) {
      const Eigen::Isometry3d& pose = sensor_pose[c];
      const double az = 2.0 * std::numbers::pi * c / spec_.columns;
      const double cos_az = std::cos(az), sin_az = std::sin(az);
      const Eigen::Vector3d o = pose.translation();
      s.origins[c] = o.cast<float>();
      double previous_m = -1.0;
      for (int b = 0; b < s.beams; ++b) {
        const std::size_t i = static_cast<std::size_t>(c) * s.beams + b;
        const Eigen::Vector3d local(cos_el_[b] * cos_az, cos_el_[b] * sin_az, sin_el_[b]);
        const Eigen::Vector3d d = (pose.linear() * local).normalized();
        s.directions[i] = d.cast<float>();
        const std::uint64_t key = detail::rayKey(seed_, sweep_index, c, b);
        if (spec_.dropout_probability > 0.0 &&
            detail::uniform01(key, 0) < spec_.dropout_probability) {
          s.ranges_m[i] = std::numeric_limits<float>::quiet_NaN();
          continue;
        }
        const double neighbour = previous_column[b] > 0.0 ? previous_column[b] : previous_m;
        const double guess = neighbour > 0.0 ? 1.01 * neighbour + 0.05 : 16.0;
        bool front = true;
        double r_m = castRange(shape, o, d, guess, spec_.max_range_m, front);
        if (bound && (!std::isfinite(r_m) || !front)) {
          // Nothing met, or a triangle met from the rock side: did the ray leave the free space
          // through an opening? Asked just short of the hit (or at the full range).
          const bool met = std::isfinite(r_m);
          const double end_m = met ? std::max(0.0, r_m - 0.02) : spec_.max_range_m;
          const double until_m = bound(o, d, end_m, met);
          if (until_m < end_m) r_m = std::max(0.0, until_m);
        }
        previous_m = std::isfinite(r_m) ? r_m : -1.0;
        previous_column[b] = previous_m;
        if (!std::isfinite(r_m) || r_m < spec_.min_range_m) {
          s.ranges_m[i] = std::numeric_limits<float>::quiet_NaN();
          continue;
        }
        double noisy = r_m;
        if (spec_.noise_sigma_m > 0.0) noisy += spec_.noise_sigma_m * detail::gaussian(key, 1);
        s.ranges_m[i] = static_cast<float>(std::max(noisy, 0.0));
      }
    }
  };
  const tbb::blocked_range<int> all(0, s.columns, 8);
  if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute([&] { tbb::parallel_for(all, cast_columns); });
  } else {
    tbb::parallel_for(all, cast_columns);
  }
  return s;
}

}  // namespace rope::sim
