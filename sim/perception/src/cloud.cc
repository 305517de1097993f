#include "rope/sim/perception/cloud.h"

#include "rope/sim/core/atomic_file.h"
#include "rope/sim/core/errors.h"

#include <pcl/filters/impl/voxel_grid.hpp>
#include <pcl/filters/voxel_grid.h>
#include <pcl/exceptions.h>
#include <pcl/io/pcd_io.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>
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
  writeFileAtomicallyByName(path, [&](const std::string& temp) {
    int status = -1;
    try {
      status = pcl::io::savePCDFileBinary(temp, copy);
    } catch (const pcl::PCLException& e) {
      throw OutputError(path, std::string("cannot write the PCD file: ") + e.what());
    }
    return status == 0;
  });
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

CloudAccumulator::CloudAccumulator(double leaf_m) : leaf_m_(leaf_m) {
  if (!std::isfinite(leaf_m) || leaf_m <= 0.0) {
    throw InputError("", "cloud.leaf_m", std::to_string(leaf_m), "must be positive");
  }
}

void CloudAccumulator::add(const Sweep& sweep) {
  // pcl::VoxelGrid's leaf of a coordinate is floor(c * (1 / leaf)) in float.
  const float inverse = 1.0f / static_cast<float>(leaf_m_);
  constexpr std::int64_t kOffset = 1 << 20;
  // The returns ordered by leaf (then by ray, so each leaf sums its points in ray order, as one
  // pass in ray order would): one look-up of the leaf map per leaf of the sweep, not per return.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> order;
  order.reserve(sweep.rays());
  for (std::size_t i = 0; i < sweep.rays(); ++i) {
    if (!sweep.hasReturn(i)) continue;
    const Eigen::Vector3f p = sweep.point(i);
    std::uint64_t key = 0;
    for (int a = 0; a < 3; ++a) {
      const std::int64_t c = static_cast<std::int64_t>(std::floor(p[a] * inverse)) + kOffset;
      key |= static_cast<std::uint64_t>(c & 0x1FFFFF) << (21 * a);
    }
    order.emplace_back(key, static_cast<std::uint32_t>(i));
  }
  tbb::parallel_sort(order.begin(), order.end());  // pairs are distinct: one order only
  Sum* s = nullptr;
  for (std::size_t j = 0; j < order.size(); ++j) {
    const auto [key, i] = order[j];
    if (j == 0 || key != order[j - 1].first) s = &sums_[key];
    const Eigen::Vector3f p = sweep.point(i);
    s->x += p.x();
    s->y += p.y();
    s->z += p.z();
    s->range += sweep.ranges_m[i];
    s->ring += sweep.beam(i);
    ++s->count;
  }
}

LidarCloud CloudAccumulator::result() const {
  std::vector<std::uint64_t> keys;
  keys.reserve(sums_.size());
  for (const auto& [key, sum] : sums_) keys.push_back(key);
  std::sort(keys.begin(), keys.end());
  LidarCloud centroids;
  centroids.reserve(keys.size());
  for (const std::uint64_t key : keys) {
    const Sum& s = sums_.at(key);
    const double n = static_cast<double>(s.count);
    LidarPoint p;
    p.x = static_cast<float>(s.x / n);
    p.y = static_cast<float>(s.y / n);
    p.z = static_cast<float>(s.z / n);
    p.data[3] = 1.0f;
    p.range = static_cast<float>(s.range / n);
    p.ring = static_cast<std::uint16_t>(std::lround(s.ring / n));
    centroids.push_back(p);
  }
  return voxelFilter(centroids, leaf_m_);
}

}  // namespace rope::sim
