#include "escape_gate.h"

#include <algorithm>
#include <cmath>

namespace rope::planner::detail {
namespace {

constexpr std::size_t kMaxRun = 4;  // corners in a run, at most
constexpr int kSamples = 32;        // lookups along a chord

// The path's corners: its ends and the nodes where it turns.
std::vector<Vec3> cornersOf(const std::vector<Vec3>& path) {
  std::vector<Vec3> c{path.front()};
  for (std::size_t k = 1; k + 1 < path.size(); ++k) {
    const double bend = (path[k] - c.back()).norm() + (path[k + 1] - path[k]).norm() -
                        (path[k + 1] - c.back()).norm();
    if (bend > 1e-6) c.push_back(path[k]);
  }
  c.push_back(path.back());
  return c;
}

// Whether the far side of the obstacle that corners c[i..j] wrap is within paying reach (see
// escapeCanPay); false when the chord is free or the run lies on it.
bool farSideWithinReach(const CollisionChecker& checker, const std::vector<Vec3>& c, std::size_t i,
                        std::size_t j, TerminationPoll& poll) {
  const Vec3& a = c[i - 1];
  const Vec3& b = c[j + 1];
  const double chord = (b - a).norm();
  double run = 0.0;
  for (std::size_t k = i - 1; k <= j; ++k) run += (c[k + 1] - c[k]).norm();
  if (!(chord > 1e-9) || !(run > chord * (1.0 + 1e-6))) return false;
  const Vec3 u = (b - a) / chord;
  Vec3 centroid = Vec3::Zero();
  for (std::size_t k = i; k <= j; ++k) centroid += c[k];
  centroid /= static_cast<double>(j - i + 1);
  const Vec3 offset = centroid - (a + u.dot(centroid - a) * u);
  if (!(offset.norm() > 1e-9)) return false;
  const Vec3 away = -offset.normalized();
  // The middle of the chord's longest blocked stretch.
  int best_from = -1, best_len = 0, from = -1;
  for (int s = 1; s <= kSamples; ++s) {
    const bool blocked = s < kSamples && !checker.isFree(a + (chord * s / kSamples) * u);
    if (blocked && from < 0) from = s;
    if (!blocked && from >= 0) {
      if (s - from > best_len) {
        best_len = s - from;
        best_from = from;
      }
      from = -1;
    }
  }
  if (best_from < 0) return false;
  const Vec3 inside = a + (chord * (best_from + 0.5 * (best_len - 1)) / kSamples) * u;
  // A corner at distance h from the chord gives a path at least 2 sqrt((chord / 2)^2 + h^2) long.
  const double reach = std::sqrt(std::max(0.0, 0.25 * (run * run - chord * chord)));
  const double step = chord / kSamples;
  for (double h = step; h <= reach; h += step) {
    if (poll.stop()) return true;
    if (checker.isFree(inside + h * away)) return true;
  }
  return false;
}

}  // namespace

bool escapeCanPay(const CollisionChecker& checker, const std::vector<Vec3>& path,
                  TerminationPoll& poll) {
  if (path.size() < 3) return false;
  const std::vector<Vec3> c = cornersOf(path);
  for (std::size_t i = 1; i + 1 < c.size(); ++i) {
    for (std::size_t j = i; j < std::min(i + kMaxRun, c.size() - 1); ++j) {
      if (poll.fired()) return true;
      if (farSideWithinReach(checker, c, i, j, poll)) return true;
    }
  }
  return false;
}

}  // namespace rope::planner::detail
