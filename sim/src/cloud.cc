#include "rope/sim/cloud.h"

#include "rope/sim/errors.h"

#include <pcl/filters/impl/voxel_grid.hpp>
#include <pcl/filters/voxel_grid.h>
#include <pcl/exceptions.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <filesystem>

namespace rope::sim {

void appendCloud(const Sweep& sweep, LidarCloud& cloud) {
  cloud.reserve(cloud.size() + sweep.returns());
  for (std::size_t i = 0; i < sweep.rays(); ++i) {
    if (!sweep.hasReturn(i)) continue;
    LidarPoint p;
    const Eigen::Vector3f q = sweep.point(i);
    p.x = q.x();
    p.y = q.y();
    p.z = q.z();
    p.data[3] = 1.0f;
    p.range = sweep.ranges_m[i];
    p.ring = static_cast<std::uint16_t>(sweep.beam(i));
    cloud.push_back(p);
  }
}

LidarCloud toCloud(const Sweep& sweep) {
  LidarCloud cloud;
  appendCloud(sweep, cloud);
  return cloud;
}

LidarCloud voxelFilter(const LidarCloud& cloud, double leaf_m) {
  if (!std::isfinite(leaf_m) || leaf_m <= 0.0) {
    throw InputError("", "cloud.leaf_m", std::to_string(leaf_m), "must be positive");
  }
  LidarCloud out;
  if (cloud.empty()) return out;
  pcl::VoxelGrid<LidarPoint> grid;
  grid.setInputCloud(LidarCloud::ConstPtr(new LidarCloud(cloud)));
  const float leaf = static_cast<float>(leaf_m);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setDownsampleAllData(true);
  grid.filter(out);
  return out;
}

void savePcd(const LidarCloud& cloud, const std::string& path) {
  LidarCloud copy = cloud;
  copy.width = static_cast<std::uint32_t>(copy.size());
  copy.height = 1;
  if (copy.empty()) throw InputError(path, "cloud", "0 points", "nothing to write");
  int status = -1;
  try {
    status = pcl::io::savePCDFileBinary(path, copy);
  } catch (const pcl::PCLException& e) {
    throw InputError(path, "cloud", "", std::string("cannot write the PCD file: ") + e.what());
  }
  if (status != 0) throw InputError(path, "cloud", "", "cannot write the PCD file");
}

LidarCloud loadPcd(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(path, "cloud", path, "no such PCD file");
  }
  LidarCloud cloud;
  int status = -1;
  try {
    status = pcl::io::loadPCDFile(path, cloud);
  } catch (const pcl::PCLException& e) {
    throw InputError(path, "cloud", path, std::string("unreadable PCD file: ") + e.what());
  }
  if (status != 0) throw InputError(path, "cloud", path, "unreadable PCD file");
  return cloud;
}

CloudAccumulator::CloudAccumulator(double leaf_m, std::size_t flush_points)
    : leaf_m_(leaf_m), flush_points_(flush_points) {
  if (!std::isfinite(leaf_m) || leaf_m <= 0.0) {
    throw InputError("", "cloud.leaf_m", std::to_string(leaf_m), "must be positive");
  }
}

void CloudAccumulator::add(const Sweep& sweep) {
  appendCloud(sweep, pending_);
  if (pending_.size() >= flush_points_) flush();
}

void CloudAccumulator::flush() {
  if (pending_.empty()) return;
  pending_ += filtered_;
  filtered_ = voxelFilter(pending_, leaf_m_);
  pending_.clear();
}

LidarCloud CloudAccumulator::result() {
  flush();
  return filtered_;
}

}  // namespace rope::sim
