#pragma once
// Private: how many pieces of at most delta a segment is cut into, with the range check that
// keeps the float-to-integer conversion defined.

#include <cmath>
#include <cstdint>
#include <optional>

namespace rope::planner::detail {

// ceil(length_m / delta_m), at least 1; nullopt when that is not finite or above max_pieces
// (so that a tiny delta over a long segment is a clean refusal, never an overflowing cast).
inline std::optional<std::uint64_t> piecesOf(double length_m, double delta_m,
                                             std::uint64_t max_pieces) {
  const double n = std::ceil(length_m / delta_m);
  if (!(n <= static_cast<double>(max_pieces))) return std::nullopt;  // NaN, inf, too many
  return n < 1.0 ? std::uint64_t{1} : static_cast<std::uint64_t>(n);
}

}  // namespace rope::planner::detail
