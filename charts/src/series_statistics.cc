#include "rope/charts/series_statistics.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace rope::charts {

MovingStats movingAverage(const std::vector<double>& x, const std::vector<double>& y,
                          std::size_t window) {
  if (x.size() != y.size()) {
    throw std::invalid_argument("movingAverage: x and y differ in size (" +
                                std::to_string(x.size()) + " and " + std::to_string(y.size()) +
                                ")");
  }
  if (window == 0) throw std::invalid_argument("movingAverage: window must be at least 1 (got 0)");
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      throw std::invalid_argument("movingAverage: sample " + std::to_string(i) + " is not finite");
    }
  }
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  const std::size_t n = order.size();
  const std::size_t w = std::min(window, n);
  MovingStats out;
  for (std::size_t g0 = 0; g0 < n;) {
    std::size_t g1 = g0 + 1;
    while (g1 < n && x[order[g1]] == x[order[g0]]) ++g1;
    // The window of w ranks centred on the group's middle rank, kept inside [0, n).
    const double centre = 0.5 * static_cast<double>(g0 + g1 - 1);
    const double first = std::round(centre - 0.5 * static_cast<double>(w - 1));
    const std::size_t lo =
        static_cast<std::size_t>(std::clamp(first, 0.0, static_cast<double>(n - w)));
    double sum = 0.0;
    for (std::size_t k = lo; k < lo + w; ++k) sum += y[order[k]];
    const double mean = sum / static_cast<double>(w);
    double ss = 0.0;
    for (std::size_t k = lo; k < lo + w; ++k) ss += (y[order[k]] - mean) * (y[order[k]] - mean);
    out.x.push_back(x[order[g0]]);
    out.mean.push_back(mean);
    out.sd.push_back(w > 1 ? std::sqrt(ss / static_cast<double>(w - 1)) : 0.0);
    out.n.push_back(w);
    g0 = g1;
  }
  return out;
}

Ellipse standardErrorEllipse(const std::vector<double>& x, const std::vector<double>& y, double k) {
  if (x.size() != y.size() || x.size() < 2) {
    throw std::invalid_argument(
        "standardErrorEllipse: needs at least 2 samples with x and y (got " +
        std::to_string(x.size()) + " and " + std::to_string(y.size()) + ")");
  }
  if (!(k > 0.0) || !std::isfinite(k)) {
    throw std::invalid_argument("standardErrorEllipse: k must be positive (got " +
                                std::to_string(k) + ")");
  }
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      throw std::invalid_argument("standardErrorEllipse: sample " + std::to_string(i) +
                                  " is not finite");
    }
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0, syy = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  // Covariance of the mean: the sample covariance (n - 1) over n.
  sxx /= (n - 1) * n;
  syy /= (n - 1) * n;
  sxy /= (n - 1) * n;
  // Eigen-decomposition of [[sxx, sxy], [sxy, syy]].
  const double tr = sxx + syy;
  const double det = sxx * syy - sxy * sxy;
  const double disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
  const double l1 = 0.5 * tr + disc;
  const double l2 = std::max(0.0, 0.5 * tr - disc);
  Ellipse e;
  e.cx = mx;
  e.cy = my;
  e.a = k * std::sqrt(l1);
  e.b = k * std::sqrt(l2);
  e.angle_rad = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  return e;
}

}  // namespace rope::charts
