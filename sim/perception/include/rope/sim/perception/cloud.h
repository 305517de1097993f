#pragma once
/// @file
/// Lidar sweeps as PCL point clouds, with binary PCD output and voxel filtering (pcl::VoxelGrid).
/// This header pulls PCL in: include it only where clouds are built or written.

#define PCL_NO_PRECOMPILE
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

#include "rope/sim/perception/sweep.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>

namespace rope::sim {

/// A lidar return in the world frame: position (metres), measured range (metres), beam index
/// ("ring", 0 = lowest beam, as the Ouster and Velodyne drivers number them).
// PCL_ADD_POINT4D is PCL's anonymous union of anonymous structs: clang's -Wpedantic names both.
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wgnu-anonymous-struct"
#pragma clang diagnostic ignored "-Wnested-anon-types"
#endif
struct EIGEN_ALIGN16 LidarPoint {
  PCL_ADD_POINT4D;
  float range;
  std::uint16_t ring;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};
#if defined(__clang__)
#pragma clang diagnostic pop
#endif

using LidarCloud = pcl::PointCloud<LidarPoint>;

/// The returns of a sweep (rays without a return are left out), in ray order.
LidarCloud toCloud(const Sweep& sweep);
/// Appends the returns of a sweep to `cloud`.
void appendCloud(const Sweep& sweep, LidarCloud& cloud);

/// pcl::VoxelGrid with cubic leaves of leaf_m metres: one point per occupied leaf, the centroid of
/// its points (range and ring averaged too). @throws InputError when leaf_m is not positive.
LidarCloud voxelFilter(const LidarCloud& cloud, double leaf_m);

/// Writes the cloud as binary PCD, whole or not at all (atomic_file.h).
/// @throws InputError for an empty cloud; OutputError (naming the file) when it cannot be written.
void savePcd(const LidarCloud& cloud, const std::string& path);
/// Reads a PCD written by savePcd. @throws InputError when it is missing or unreadable.
LidarCloud loadPcd(const std::string& path);

/// Accumulates sweeps into one voxel-filtered cloud in memory proportional to the leaves: each
/// point is summed into its leaf (the leaves of pcl::VoxelGrid: floor(coordinate / leaf_m)) as it
/// arrives; result() makes the leaf centroids (range and ring averaged too) and passes them
/// through pcl::VoxelGrid, which leaves one point per leaf. The same cloud as one VoxelGrid over
/// every point, without holding the points; leaves in a fixed order, so deterministic.
class CloudAccumulator {
 public:
  /// @throws InputError when leaf_m is not positive.
  explicit CloudAccumulator(double leaf_m);
  void add(const Sweep& sweep);
  [[nodiscard]] LidarCloud result() const;
  [[nodiscard]] std::size_t leaves() const { return sums_.size(); }

 private:
  struct Sum {
    double x = 0, y = 0, z = 0, range = 0, ring = 0;
    std::uint64_t count = 0;
  };
  double leaf_m_;
  std::unordered_map<std::uint64_t, Sum> sums_;
};

}  // namespace rope::sim

POINT_CLOUD_REGISTER_POINT_STRUCT(rope::sim::LidarPoint,
                                  (float, x, x)(float, y, y)(float, z, z)(float, range,
                                                                          range)(std::uint16_t,
                                                                                 ring, ring))
