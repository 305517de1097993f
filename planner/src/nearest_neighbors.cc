#include "rope/planner/nearest_neighbors.h"

// nanoflann 1.4 copies a KDTree whose root_bbox is not yet set (in init()); GCC 12 flags it.
// clang has no such warning (and would flag the unknown name).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <nanoflann.hpp>

#include <algorithm>

namespace rope::planner {

struct NearestNeighbors::Impl {
  // nanoflann's dataset interface over our own point storage.
  struct Cloud {
    std::vector<Vec3> points;
    [[nodiscard]] std::size_t kdtree_get_point_count() const { return points.size(); }
    [[nodiscard]] double kdtree_get_pt(std::size_t i, std::size_t dim) const {
      return points[i][static_cast<Eigen::Index>(dim)];
    }
    template <class BBox>
    bool kdtree_get_bbox(BBox& /*bb*/) const {
      return false;
    }
  };
  using Index = nanoflann::KDTreeSingleIndexDynamicAdaptor<
      nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 3, std::size_t>;

  Cloud cloud;
  // At most 2^24 points (16.7 M), far more than any tree here.
  Index index{3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10), std::size_t{1} << 24};
};

NearestNeighbors::NearestNeighbors() : impl_(std::make_unique<Impl>()) {}
NearestNeighbors::~NearestNeighbors() = default;
NearestNeighbors::NearestNeighbors(NearestNeighbors&&) noexcept = default;
NearestNeighbors& NearestNeighbors::operator=(NearestNeighbors&&) noexcept = default;

std::size_t NearestNeighbors::add(const Vec3& p) {
  impl_->cloud.points.push_back(p);
  const std::size_t i = impl_->cloud.points.size() - 1;
  impl_->index.addPoints(i, i);
  return i;
}

std::size_t NearestNeighbors::size() const { return impl_->cloud.points.size(); }

std::size_t NearestNeighbors::nearest(const Vec3& q) const {
  std::size_t index = 0;
  double d2 = 0.0;
  nanoflann::KNNResultSet<double, std::size_t> result(1);
  result.init(&index, &d2);
  impl_->index.findNeighbors(result, q.data(), nanoflann::SearchParams());
  return index;
}

std::vector<std::size_t> NearestNeighbors::withinRadius(const Vec3& q, double radius_m) const {
  std::vector<std::pair<std::size_t, double>> matches;
  nanoflann::RadiusResultSet<double, std::size_t> result(radius_m * radius_m, matches);
  impl_->index.findNeighbors(result, q.data(), nanoflann::SearchParams());
  std::vector<std::size_t> out;
  out.reserve(matches.size());
  for (const auto& m : matches) out.push_back(m.first);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace rope::planner
