#include "rope/planner/nearest_neighbors.h"

// nanoflann 1.4 copies a KDTree whose root_bbox is not yet set (in init()); GCC 12 flags it.
// clang has no such warning (and would flag the unknown name).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <nanoflann.hpp>

#include <algorithm>
#include <limits>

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
  using Index =
      nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud,
                                                 3, std::size_t>;

  Cloud cloud;
  // At most 2^24 points (16.7 M), far more than any tree here.
  Index index{3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10), std::size_t{1} << 24};
  // Points [0, indexed) are in the k-d tree; the newest ones, fewer than kTail, are scanned:
  // a search of a few dozen nodes (env2's return) spent a tenth of its time in nanoflann's
  // insertions, which rebuild its sub-trees.
  std::size_t indexed = 0;
  static constexpr std::size_t kTail = 32;
};

NearestNeighbors::NearestNeighbors() : impl_(std::make_unique<Impl>()) {}
NearestNeighbors::~NearestNeighbors() = default;
NearestNeighbors::NearestNeighbors(NearestNeighbors&&) noexcept = default;
NearestNeighbors& NearestNeighbors::operator=(NearestNeighbors&&) noexcept = default;

std::size_t NearestNeighbors::add(const Vec3& p) {
  impl_->cloud.points.push_back(p);
  const std::size_t i = impl_->cloud.points.size() - 1;
  if (i + 1 - impl_->indexed >= Impl::kTail) {
    impl_->index.addPoints(impl_->indexed, i);
    impl_->indexed = i + 1;
  }
  return i;
}

std::size_t NearestNeighbors::size() const { return impl_->cloud.points.size(); }

std::size_t NearestNeighbors::nearest(const Vec3& q) const {
  std::size_t best = 0;
  double best_d2 = std::numeric_limits<double>::infinity();
  if (impl_->indexed > 0) {
    nanoflann::KNNResultSet<double, std::size_t> result(1);
    result.init(&best, &best_d2);
    impl_->index.findNeighbors(result, q.data(), nanoflann::SearchParams());
  }
  // The tail after the tree: a tie keeps the earlier point.
  const auto& points = impl_->cloud.points;
  for (std::size_t i = impl_->indexed; i < points.size(); ++i) {
    const double d2 = (points[i] - q).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  return best;
}

std::vector<std::size_t> NearestNeighbors::withinRadius(const Vec3& q, double radius_m) const {
  std::vector<std::size_t> out;
  const double r2 = radius_m * radius_m;
  if (impl_->indexed > 0) {
    std::vector<std::pair<std::size_t, double>> matches;
    nanoflann::RadiusResultSet<double, std::size_t> result(r2, matches);
    impl_->index.findNeighbors(result, q.data(), nanoflann::SearchParams());
    out.reserve(matches.size());
    for (const auto& m : matches) out.push_back(m.first);
  }
  // nanoflann's radius set keeps distances below r^2 (strictly): the tail does the same.
  const auto& points = impl_->cloud.points;
  for (std::size_t i = impl_->indexed; i < points.size(); ++i) {
    if ((points[i] - q).squaredNorm() < r2) out.push_back(i);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace rope::planner
