#pragma once
// Exact nearest neighbours in a Euclidean space by a scan of contiguous coordinates, for the
// trees of RRTRope on an ompl::base::RealVectorStateSpace (internal to rope::planner_ompl).
//
// Why: on the trees of a few hundred states that RRTRope grows on the 3-D box world of
// rope_bench_ompl, OMPL's GNAT evaluated about 80 distances per query through its
// std::function (callgrind: half of the search's instructions); a scan of n x dim contiguous
// doubles is several times cheaper up to a few thousand states. Past `switch_size` elements
// every element moves into OMPL's NearestNeighborsGNATNoThreadSafety, which then answers
// (logarithmic queries on large trees). Results are exact either way: the nearest by the
// Euclidean distance, which is RealVectorStateSpace::distance.

#include <iostream>  // before OMPL 1.5's GNAT header, which uses std::cout without including it

#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/util/Exception.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

namespace rope::geometric::detail {

template <typename T>
class FlatEuclideanNeighbors : public ompl::NearestNeighbors<T> {
 public:
  using Base = ompl::NearestNeighbors<T>;
  // The coordinates (dim doubles) of an element.
  using Coordinates = std::function<const double*(const T&)>;

  FlatEuclideanNeighbors(unsigned dim, Coordinates coordinates, std::size_t switch_size = 2048)
      : dim_(dim), coordinates_(std::move(coordinates)), switch_size_(switch_size) {}

  void setDistanceFunction(const typename Base::DistanceFunction& distance) override {
    Base::setDistanceFunction(distance);
    if (big_) big_->setDistanceFunction(distance);
  }
  [[nodiscard]] bool reportsSortedResults() const override { return true; }

  void clear() override {
    data_.clear();
    coords_.clear();
    big_.reset();
  }

  void add(const T& element) override {
    if (big_) {
      big_->add(element);
      return;
    }
    data_.push_back(element);
    const double* c = coordinates_(element);
    coords_.insert(coords_.end(), c, c + dim_);
    if (data_.size() > switch_size_) moveToGnat();
  }

  bool remove(const T& element) override {
    if (big_) return big_->remove(element);
    const auto it = std::find(data_.begin(), data_.end(), element);
    if (it == data_.end()) return false;
    const auto k = static_cast<std::size_t>(it - data_.begin());
    const std::size_t last = data_.size() - 1;
    data_[k] = data_[last];
    std::copy_n(coords_.begin() + static_cast<std::ptrdiff_t>(last * dim_), dim_,
                coords_.begin() + static_cast<std::ptrdiff_t>(k * dim_));
    data_.pop_back();
    coords_.resize(last * dim_);
    return true;
  }

  [[nodiscard]] T nearest(const T& element) const override {
    if (big_) return big_->nearest(element);
    if (data_.empty()) {
      throw ompl::Exception("No elements found in nearest neighbors data structure");
    }
    const double* q = coordinates_(element);
    std::size_t best = 0;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < data_.size(); ++i) {
      const double d2 = squaredDistance(q, i);
      if (d2 < best_d2) {
        best_d2 = d2;
        best = i;
      }
    }
    return data_[best];
  }

  void nearestK(const T& element, std::size_t k, std::vector<T>& out) const override {
    if (big_) {
      big_->nearestK(element, k, out);
      return;
    }
    auto sorted = byDistance(element, std::numeric_limits<double>::infinity());
    out.clear();
    for (std::size_t i = 0; i < sorted.size() && i < k; ++i) out.push_back(data_[sorted[i].second]);
  }

  void nearestR(const T& element, double radius, std::vector<T>& out) const override {
    if (big_) {
      big_->nearestR(element, radius, out);
      return;
    }
    auto sorted = byDistance(element, radius * radius);
    out.clear();
    for (const auto& [d2, i] : sorted) out.push_back(data_[i]);
  }

  [[nodiscard]] std::size_t size() const override { return big_ ? big_->size() : data_.size(); }

  void list(std::vector<T>& out) const override {
    if (big_) {
      big_->list(out);
      return;
    }
    out = data_;
  }

 private:
  [[nodiscard]] double squaredDistance(const double* q, std::size_t i) const {
    const double* c = coords_.data() + i * dim_;
    double d2 = 0.0;
    for (unsigned k = 0; k < dim_; ++k) {
      const double d = c[k] - q[k];
      d2 += d * d;
    }
    return d2;
  }

  // (squared distance, index) of the elements within sqrt(max_d2), nearest first.
  [[nodiscard]] std::vector<std::pair<double, std::size_t>> byDistance(const T& element,
                                                                       double max_d2) const {
    const double* q = coordinates_(element);
    std::vector<std::pair<double, std::size_t>> sorted;
    for (std::size_t i = 0; i < data_.size(); ++i) {
      const double d2 = squaredDistance(q, i);
      if (d2 <= max_d2) sorted.emplace_back(d2, i);
    }
    std::sort(sorted.begin(), sorted.end());
    return sorted;
  }

  void moveToGnat() {
    big_ = std::make_unique<ompl::NearestNeighborsGNATNoThreadSafety<T>>();
    big_->setDistanceFunction(Base::distFun_);
    big_->add(data_);
    data_.clear();
    coords_.clear();
  }

  unsigned dim_;
  Coordinates coordinates_;
  std::size_t switch_size_;
  std::vector<T> data_;
  std::vector<double> coords_;  // dim_ per element, in the order of data_
  std::unique_ptr<ompl::NearestNeighborsGNATNoThreadSafety<T>> big_;
};

}  // namespace rope::geometric::detail
