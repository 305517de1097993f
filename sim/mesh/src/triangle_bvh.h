#pragma once
// A bounding-volume hierarchy over triangles for exact nearest-distance and segment-distance
// queries in double precision (internal to rope::sim). Immutable after construction, so every query
// is safe from many threads.

#include "rope/sim/mesh/mesh.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace rope::sim::detail {

class TriangleBvh {
 public:
  explicit TriangleBvh(const TriangleMesh& mesh);

  struct Nearest {
    double distance_m;
    int triangle;  // -1 when nothing is closer than the limit
  };
  // Nearest triangle to p closer than max_distance_m.
  [[nodiscard]] Nearest nearest(const Eigen::Vector3d& p, double max_distance_m) const;
  // Distance from segment [a, b] to the nearest triangle, or max_distance_m if none is closer.
  [[nodiscard]] double segmentDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       double max_distance_m) const;
  // Whether some triangle is closer than radius_m to segment [a, b] (early exit).
  [[nodiscard]] bool segmentTouches(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    double radius_m) const;

 private:
  struct Node {
    Eigen::Vector3d lo = Eigen::Vector3d::Zero();
    Eigen::Vector3d hi = Eigen::Vector3d::Zero();
    std::int32_t left = 0;  // child index, or first triangle slot for a leaf
    std::int32_t count =
        0;  // 0 for an inner node (children left, left + 1), else triangles in the leaf
  };
  struct Tri {
    Eigen::Vector3d a, b, c;
    int index;
  };
  std::vector<Node> nodes_;
  std::vector<Tri> tris_;
};

}  // namespace rope::sim::detail
