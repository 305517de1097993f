#include "rope/sim/flight/explorer.h"

#include "random_hash.h"
#include "rope/sim/core/errors.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

namespace rope::sim {
namespace {

double seconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

}  // namespace

ExplorerOptions explorerOptions(const Scenario& scenario) {
  ExplorerOptions o;
  try {
    o.lidar = lidarPreset(scenario.lidar.preset);
  } catch (const InputError& e) {
    throw InputError(scenario.file, "lidar.preset", scenario.lidar.preset, e.what());
  }
  o.lidar.noise_sigma_m = scenario.lidar.noise_sigma_m;
  o.lidar.dropout_probability = scenario.lidar.dropout_probability;
  o.mount.tilt_deg = scenario.lidar.mount_tilt_deg;
  o.mount.spin_rate_hz = scenario.lidar.mount_spin_rate_hz;
  o.seed = scenario.planner.seed;
  o.map.resolution_m = scenario.map.resolution_m;
  o.map.max_clear_range_m = scenario.map.max_clear_range_m;
  o.map.max_range_m = scenario.map.max_range_m;
  o.limits.max_speed_mps = scenario.uav.speed_mps;
  o.limits.max_accel_mps2 = scenario.uav.max_accel_mps2;
  o.waypoints.push_back(scenario.home);
  o.waypoints.insert(o.waypoints.end(), scenario.route.begin(), scenario.route.end());
  o.waypoints.push_back(scenario.mission_end);
  return o;
}

Explorer::Explorer(const MeshWorld& world, ExplorerOptions options)
    : world_(world),
      options_(std::move(options)),
      lidar_(options_.lidar, options_.mount, options_.seed),
      mapper_([&] {
        MapperOptions m = options_.map;
        m.threads = options_.threads;
        if (!m.clear_region && world.hasRegion()) m.clear_region = world.freeRegion();
        return m;
      }()) {
  options_.limits.validate();
  if (options_.waypoints.size() < 2) {
    throw InputError("", "waypoints", std::to_string(options_.waypoints.size()),
                     "the route needs at least two points");
  }
}

Sweep Explorer::scanAndMap(const PoseAtTime& body_pose, double start_time_s) {
  Sweep sweep = scan(body_pose, start_time_s);
  map(sweep);
  return sweep;
}

Sweep Explorer::scan(const PoseAtTime& body_pose, double start_time_s) {
  const auto t0 = std::chrono::steady_clock::now();
  // The world's free space bounds every ray: none leaves the mine through a hole in its mesh.
  const MeshWorld& world = world_;
  const RayBound bound = [&world](const Eigen::Vector3d& o, const Eigen::Vector3d& d, double end_m,
                                  bool met) { return world.freeRayLength(o, d, end_m, met); };
  Sweep sweep =
      lidar_.scan(world_.shape(), body_pose, start_time_s, sweep_index_++, options_.threads, bound);
  scan_wall_s_ += seconds(std::chrono::steady_clock::now() - t0);
  return sweep;
}

void Explorer::map(const Sweep& sweep, const SweepCallback& alongside) {
  const auto t0 = std::chrono::steady_clock::now();
  if (alongside) {
    // The callback (often serial, such as the cloud's accumulation) fills the cores that the
    // mapper's serial steps leave idle. Neither writes what the other reads.
    tbb::task_group group;
    group.run([&] { alongside(sweep); });
    mapper_.insert(sweep);
    group.wait();
  } else {
    mapper_.insert(sweep);
  }
  map_wall_s_ += seconds(std::chrono::steady_clock::now() - t0);
}

void Explorer::addPhantom(const Eigen::Vector3d& centre, double radius_m) {
  mapper_.markOccupied(centre, radius_m);
}

ExplorationStats Explorer::run(const SweepCallback& on_sweep, const ProgressCallback& progress,
                               std::size_t max_sweeps, const SweepCallback& alongside) {
  const auto start = std::chrono::steady_clock::now();
  const double scan0 = scan_wall_s_, map0 = map_wall_s_;
  ExplorationStats stats;
  // Consecutive duplicates would make a zero-length segment, which the follower rejects.
  std::vector<Eigen::Vector3d> path;
  for (const Eigen::Vector3d& p : options_.waypoints) {
    if (path.empty() || (p - path.back()).norm() > 1e-9) path.push_back(p);
  }
  if (path.size() < 2) {
    throw InputError("", "waypoints", std::to_string(path.size()),
                     "the route needs at least two distinct points");
  }
  PathFollower follower(path, options_.limits);
  stats.route_length_m = follower.length_m();
  const double period = lidar_.period_s();
  UavState before = follower.state();
  const Eigen::Vector3d first = path[1] - path[0];
  double yaw_before =
      std::hypot(first.x(), first.y()) > 1e-9 ? std::atan2(first.y(), first.x()) : 0.0;
  while (!follower.finished() && (max_sweeps == 0 || stats.sweeps < max_sweeps)) {
    const UavState after = follower.step(period);
    const Eigen::Vector3d v = after.velocity;
    const double yaw_after =
        std::hypot(v.x(), v.y()) > 1e-3 ? std::atan2(v.y(), v.x()) : yaw_before;
    const double turn = std::remainder(yaw_after - yaw_before, 2.0 * std::numbers::pi);
    const double t_before = before.time_s, span = std::max(after.time_s - before.time_s, 1e-9);
    const Eigen::Vector3d p_before = before.position, p_after = after.position;
    const double yaw0 = yaw_before;
    const PoseAtTime pose = [=](double t) {
      const double f = std::clamp((t - t_before) / span, 0.0, 1.0);
      Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
      body.translation() = p_before + f * (p_after - p_before);
      body.linear() =
          Eigen::AngleAxisd(yaw0 + f * turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      return body;
    };
    const Sweep sweep = scan(pose, t_before);
    map(sweep, alongside);
    ++stats.sweeps;
    stats.rays += sweep.rays();
    stats.returns += sweep.returns();
    if (on_sweep) on_sweep(sweep);
    if (progress) progress(after.arc_m / stats.route_length_m);
    before = after;
    yaw_before = yaw_after;
  }
  stats.sim_time_s = before.time_s;
  stats.wall_time_s = seconds(std::chrono::steady_clock::now() - start);
  stats.scan_wall_s = scan_wall_s_ - scan0;
  stats.map_wall_s = map_wall_s_ - map0;
  return stats;
}

MapAudit auditMap(const octomap::OcTree& tree, const MeshWorld& world, std::size_t surface_samples,
                  std::uint64_t seed) {
  MapAudit a;
  const TriangleMesh& mesh = world.mesh();
  const double h = tree.getResolution();

  // Surface coverage: area-weighted samples, each within one voxel of an occupied voxel box?
  std::vector<double> cumulative(mesh.triangles.size());
  double area = 0.0, volume6 = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3d p0 = mesh.vertices[mesh.triangles[t][0]].cast<double>();
    const Eigen::Vector3d p1 = mesh.vertices[mesh.triangles[t][1]].cast<double>();
    const Eigen::Vector3d p2 = mesh.vertices[mesh.triangles[t][2]].cast<double>();
    area += 0.5 * (p1 - p0).cross(p2 - p0).norm();
    cumulative[t] = area;
    volume6 += p0.dot(p1.cross(p2));
  }
  a.cavity_m3 = std::abs(volume6) / 6.0;
  a.surface_samples = surface_samples;
  std::vector<unsigned char> covered(surface_samples, 0);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, surface_samples, 1024),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const std::uint64_t key = detail::rayKey(seed, 0x5u, static_cast<int>(i >> 31),
                                                   static_cast<int>(i & 0x7FFFFFFF));
          const double pick = detail::uniform01(key, 0) * area;
          const std::size_t t = static_cast<std::size_t>(std::min<std::ptrdiff_t>(
              std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(),
              static_cast<std::ptrdiff_t>(cumulative.size()) - 1));
          const double s = std::sqrt(detail::uniform01(key, 1)), u = detail::uniform01(key, 2);
          const Eigen::Vector3d p0 = mesh.vertices[mesh.triangles[t][0]].cast<double>();
          const Eigen::Vector3d p1 = mesh.vertices[mesh.triangles[t][1]].cast<double>();
          const Eigen::Vector3d p2 = mesh.vertices[mesh.triangles[t][2]].cast<double>();
          const Eigen::Vector3d p = (1.0 - s) * p0 + s * (1.0 - u) * p1 + s * u * p2;
          octomap::OcTreeKey k;
          if (!tree.coordToKeyChecked(octomap::point3d(p.x(), p.y(), p.z()), k)) continue;
          bool hit = false;
          for (int dz = -1; dz <= 1 && !hit; ++dz) {
            for (int dy = -1; dy <= 1 && !hit; ++dy) {
              for (int dx = -1; dx <= 1 && !hit; ++dx) {
                const octomap::OcTreeKey n(static_cast<std::uint16_t>(k[0] + dx),
                                           static_cast<std::uint16_t>(k[1] + dy),
                                           static_cast<std::uint16_t>(k[2] + dz));
                const octomap::OcTreeNode* node = tree.search(n);
                if (node == nullptr || !tree.isNodeOccupied(node)) continue;
                const octomap::point3d c = tree.keyToCoord(n);
                const Eigen::Vector3d lo =
                    Eigen::Vector3d(c.x(), c.y(), c.z()) - Eigen::Vector3d::Constant(0.5 * h);
                const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(h);
                hit = (p - p.cwiseMax(lo).cwiseMin(hi)).norm() <= h;
              }
            }
          }
          covered[i] = hit ? 1 : 0;
        }
      });
  std::size_t n_covered = 0;
  for (unsigned char c : covered) n_covered += c;
  a.surface_coverage = surface_samples > 0 ? static_cast<double>(n_covered) / surface_samples : 0.0;

  // Free leaves against the true mesh.
  struct Leaf {
    Eigen::Vector3d centre;
    double size;
  };
  std::vector<Leaf> free_leaves;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const double s = it.getSize();
    if (tree.isNodeOccupied(*it)) {
      a.occupied_m3 += s * s * s;
    } else {
      const octomap::point3d c = it.getCoordinate();
      free_leaves.push_back({Eigen::Vector3d(c.x(), c.y(), c.z()), s});
    }
  }
  std::vector<unsigned char> in_rock(free_leaves.size()), crossing(free_leaves.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, free_leaves.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        const Leaf& l = free_leaves[i];
                        const double half_diagonal = 0.5 * std::sqrt(3.0) * l.size;
                        in_rock[i] = world.inFreeSpace(l.centre) ? 0 : 1;
                        crossing[i] =
                            world.clearance_m(l.centre, half_diagonal) < half_diagonal ? 1 : 0;
                      }
                    });
  a.free_leaves = free_leaves.size();
  for (std::size_t i = 0; i < free_leaves.size(); ++i) {
    const double v = std::pow(free_leaves[i].size, 3);
    a.free_m3 += v;
    if (in_rock[i] != 0) a.free_in_rock_m3 += v;
    a.free_leaves_crossing_wall += crossing[i];
  }
  a.free_outside_region_m3 = freeOutsideRegion_m3(tree, world);
  a.free_in_rock_fraction = a.free_m3 > 0.0 ? a.free_in_rock_m3 / a.free_m3 : 0.0;
  a.unknown_m3 = std::max(0.0, a.cavity_m3 - (a.free_m3 - a.free_in_rock_m3));
  return a;
}

double freeOutsideRegion_m3(const octomap::OcTree& tree, const MeshWorld& world) {
  if (!world.hasRegion()) return 0.0;
  double v = 0.0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it)) continue;
    const octomap::point3d c = it.getCoordinate();
    if (!world.freeRegion().contains(Eigen::Vector3d(c.x(), c.y(), c.z())))
      v += std::pow(it.getSize(), 3);
  }
  return v;
}

}  // namespace rope::sim
