#pragma once
/// @file
/// Nearest-neighbour search over a growing set of points: a k-d tree that supports insertion
/// (nanoflann's KDTreeSingleIndexDynamicAdaptor), hidden behind a small interface.

#include "rope/planner/collision_checker.h"

#include <cstddef>
#include <memory>
#include <vector>

namespace rope::planner {

/// Points are identified by their insertion order (0, 1, ...). Not copyable; movable.
class NearestNeighbors {
 public:
  NearestNeighbors();
  ~NearestNeighbors();
  NearestNeighbors(NearestNeighbors&&) noexcept;
  NearestNeighbors& operator=(NearestNeighbors&&) noexcept;
  NearestNeighbors(const NearestNeighbors&) = delete;
  NearestNeighbors& operator=(const NearestNeighbors&) = delete;

  /// Adds a point and returns its index.
  std::size_t add(const Vec3& p);
  [[nodiscard]] std::size_t size() const;
  /// Index of the point nearest to q (ties: the one the k-d tree meets first, deterministic).
  /// @pre size() > 0.
  [[nodiscard]] std::size_t nearest(const Vec3& q) const;
  /// Indices of every point within radius_m of q (Euclidean, not squared), ascending.
  [[nodiscard]] std::vector<std::size_t> withinRadius(const Vec3& q, double radius_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rope::planner
