#pragma once
/// @file
/// The statistics the paper's figures draw: a moving average with its standard deviation (the
/// shaded bands of Figs. 6, 8 and 9) and the standard-error ellipse of a mean (Fig. 7).

#include <cstddef>
#include <vector>

namespace rope::charts {

/// A moving average: at each distinct x, in increasing order, the mean and the (sample, n - 1)
/// standard deviation of the y of the `window` samples nearest in rank (centred, shifted inwards
/// at the ends).
struct MovingStats {
  std::vector<double> x;
  std::vector<double> mean;
  std::vector<double> sd;      ///< 0 when the window holds one sample
  std::vector<std::size_t> n;  ///< samples in each window
};

/// The moving average of the samples (x[i], y[i]), sorted by x (stable: ties keep their order).
/// @pre x.size() == y.size(), values finite, window >= 1.
/// @throws std::invalid_argument otherwise.
[[nodiscard]] MovingStats movingAverage(const std::vector<double>& x, const std::vector<double>& y,
                                        std::size_t window);

/// An ellipse: centre, semi-axes (a along angle_rad from the x axis, b across), radians.
struct Ellipse {
  double cx = 0, cy = 0, a = 0, b = 0, angle_rad = 0;
};

/// The standard-error ellipse of the mean of the samples (x[i], y[i]): the `k`-sigma contour of
/// the sample covariance divided by n (so its semi-axes shrink as 1/sqrt(n)).
/// @pre at least 2 samples, finite, k > 0. @throws std::invalid_argument otherwise.
[[nodiscard]] Ellipse standardErrorEllipse(const std::vector<double>& x,
                                           const std::vector<double>& y, double k = 1.0);

}  // namespace rope::charts
