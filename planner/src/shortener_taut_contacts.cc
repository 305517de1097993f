// The rope shortener's taut corners (ShortenOptions::taut_corners): where legs touch the
// obstacles, the corners put there, and corners seated off an edge they pin.

#include "shortener.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

namespace rope::planner::detail {

namespace {

// The minimum of f (unimodal on [lo, hi]) by ternary section, `iterations` times: the midpoint
// of the last bracket.
template <class F>
double lowestIn(const F& f, double lo, double hi, int iterations) {
  for (int it = 0; it < iterations; ++it) {
    const double s1 = lo + (hi - lo) / 3.0;
    const double s2 = hi - (hi - lo) / 3.0;
    if (f(s1) < f(s2)) {
      hi = s2;
    } else {
      lo = s1;
    }
  }
  return 0.5 * (lo + hi);
}
}  // namespace

// Where the leg from corner x to `end` comes nearest to the obstacles, when that is well below
// x's own clearance (the leg, not x, touches): the clearance sampled at distances from x that
// double from x's clearance (a small move of x turns the leg most near x), then refined by
// golden section between the lowest sample's neighbours.
std::optional<Vec3> Shortener::legGraze(const Vec3& x, const Vec3& end, double* lowest_s) {
  if (lowest_s != nullptr) *lowest_s = 0.0;
  const double length = (end - x).norm();
  const double cx = checker_.clearance_m(x);
  if (!(length > 0.0) || !(cx > 0.0)) return std::nullopt;
  const Vec3 u = (end - x) / length;
  const auto at = [&](double s) { return checker_.clearance_m(x + s * u); };
  std::vector<double> s{0.0};
  for (double d = std::max(cx, 1e-3 * length); d < 0.5 * length; d *= 2.0) s.push_back(d);
  for (int k = 1; k <= 4; ++k) s.push_back((0.5 + 0.1 * k) * length);
  s.push_back(length);
  std::size_t best = 1;
  double best_c = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k + 1 < s.size(); ++k) {
    const double c = at(s[k]);
    if (c < best_c) {
      best_c = c;
      best = k;
    }
  }
  if (!(best_c < cx)) return std::nullopt;  // the leg keeps x's clearance: x holds itself
  // The bracket to 2% (a graze is flat along the leg).
  const double sq = lowestIn(at, s[best - 1], s[best + 1], 10);
  if (lowest_s != nullptr) *lowest_s = sq;
  const Vec3 q = x + sq * u;
  if (!(checker_.clearance_m(q) < 0.5 * cx)) return std::nullopt;
  return q;
}

// Where the leg [p, q] comes nearest to the obstacles, when that is inside the leg and well
// below its ends' clearance: the point where a new corner lets the leg bend around the
// obstacle (the leg, not its ends, is what holds the corners back). Clearance sampled at 16
// even interior points and at distances doubling from each end, then refined by section
// between the neighbours of the lowest. When the lowest is not such a point (a leg that runs
// close under a ceiling to a tight end), the other samples below both their neighbours are the
// next candidates (a rim grazed just before a tight end), and the last is the sample lowest
// relative to the ends' clearance interpolated along the leg: a dip well below that line, as
// where a leg crosses a near rim on its way to a corner on a far one.
std::optional<Vec3> Shortener::legContact(const Vec3& p, const Vec3& q) {
  const double cp = checker_.clearance_m(p);
  const double cq = checker_.clearance_m(q);
  const double length = (q - p).norm();
  const auto line = [&](double t) { return (1.0 - t) * cp + t * cq; };
  constexpr int kSamples = 16;
  constexpr double kGap = 1.0 / (kSamples + 1);
  // The even samples, and distances doubling from each end's clearance up to the first even
  // sample: a leg that grazes a rim just before a tight end does so between even samples.
  std::vector<double> ts{0.0};
  for (int k = 1; k <= kSamples; ++k) ts.push_back(static_cast<double>(k) * kGap);
  if (length > 0.0) {
    for (double d = std::max(cp, 1e-3 * length); d < kGap * length; d *= 2.0) {
      ts.push_back(d / length);
    }
    for (double d = std::max(cq, 1e-3 * length); d < kGap * length; d *= 2.0) {
      ts.push_back(1.0 - d / length);
    }
  }
  ts.push_back(1.0);
  std::sort(ts.begin(), ts.end());
  std::vector<double> cs(ts.size(), std::numeric_limits<double>::infinity());
  std::size_t best = 1;
  std::size_t dip = 1;
  double dip_ratio = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k + 1 < ts.size(); ++k) {
    cs[k] = checker_.clearance_m(p + ts[k] * (q - p));
    if (cs[k] < cs[best]) best = k;
    if (line(ts[k]) > 0.0 && cs[k] / line(ts[k]) < dip_ratio) {
      dip_ratio = cs[k] / line(ts[k]);
      dip = k;
    }
  }
  // Well below the ends' clearance, or touching, within 10 taut_clearance_m and a millimetre (a
  // leg from a tight corner across a rim).
  const double touching = std::min(10.0 * opt_.taut_clearance_m, 1e-3);
  // The point of the leg between the neighbours of sample k lowest by `score` (of the
  // parameter and clearance): its parameter and clearance.
  const auto lowestNear = [&](std::size_t k, double margin, const auto& score) {
    const auto clr = [&](double s) { return checker_.clearance_m(p + s * (q - p)); };
    const double t = lowestIn([&](double s) { return score(s, clr(s)); },
                              std::max(margin, ts[k - 1]), std::min(1.0 - margin, ts[k + 1]), 30);
    return std::pair{t, clr(t)};
  };
  const auto inside = [&](double t) {
    return t >= 1e-3 && t <= 1.0 - 1e-3 &&
           std::min(t, 1.0 - t) * length >= 20.0 * opt_.taut_clearance_m;
  };
  const auto lowest = [](double, double c) { return c; };
  // Not a structured binding: the lambdas below read t and c (clang 14 refuses to capture one).
  double t = 0.0;
  double c = 0.0;
  std::tie(t, c) = lowestNear(best, 0.0, lowest);
  const double low = std::max(0.5 * std::min(cp, cq), touching);
  const auto touches = [&] { return inside(t) && c < low; };
  bool contact = touches();
  // Then the other samples below both neighbours, lowest first and 3 at most, each a section
  // of its own (the lowest can be the run-up to a tight end, and a graze of a rim just before
  // it a dip of its own). Only samples whose neighbours are samples too (the ends are not
  // sampled), and none where the clearance, were it 1-Lipschitz, could not fall that low
  // between the neighbours.
  const auto canTouch = [&](std::size_t a, std::size_t b) {
    return 0.5 * (cs[a] + cs[b] - (ts[b] - ts[a]) * length) < low;
  };
  std::vector<std::size_t> dips;
  for (std::size_t k = 2; !contact && k + 2 < ts.size(); ++k) {
    if (k != best && cs[k] < cs[k - 1] && cs[k] < cs[k + 1] &&
        (canTouch(k - 1, k) || canTouch(k, k + 1))) {
      dips.push_back(k);
    }
  }
  std::sort(dips.begin(), dips.end(), [&](std::size_t a, std::size_t b) { return cs[a] < cs[b]; });
  for (std::size_t i = 0; !contact && i < std::min<std::size_t>(dips.size(), 3); ++i) {
    std::tie(t, c) = lowestNear(dips[i], 0.0, lowest);
    contact = touches();
  }
  if (!contact && dip_ratio < 0.25) {
    // Refined by the same ratio, and away from the ends: a leg can pass nearer still just
    // before a tight end, a second minimum the section would run off to.
    const double margin = std::min(0.5 * kGap, 0.5 * std::min(ts[dip], 1.0 - ts[dip]));
    std::tie(t, c) = lowestNear(dip, margin, [&](double s, double c) { return c / line(s); });
    contact = inside(t) && c < 0.25 * line(t);
  }
  if (!contact) return std::nullopt;
  // The new corner is pushed off the obstacle, so that it and its legs can move afterwards.
  const auto y = pushedOff(p + t * (q - p), true);
  if (!y || !tautFeasible(p, *y, q, true)) return std::nullopt;
  return y;
}

// x pushed off the obstacle to twice the corners' clearance, along `away` when it is not
// zero, else along the clearance gradient (x itself without a clearance); nullopt when that
// fails.
std::optional<Vec3> Shortener::pushedOff(Vec3 x, bool has_clearance, const Vec3& away) {
  if (!has_clearance) return x;
  const double want = 2.0 * opt_.taut_clearance_m;
  double c = checker_.clearance_m(x);
  for (int it = 0; it < 8 && c < want; ++it) {
    const Vec3 n = away.norm() > 0.1 ? Vec3(away.normalized())
                                     : clearanceGradient(x, std::max(c, opt_.taut_clearance_m));
    if (n.norm() < 0.5) break;
    x += (want - c) * n;
    c = checker_.clearance_m(x);
  }
  if (!(c > opt_.taut_clearance_m)) return std::nullopt;
  return x;
}

// A new corner (legContact) on each leg that grazes an obstacle; returns whether any was put.
bool Shortener::tautInsertContacts(TautCorners& t) {
  bool inserted = false;
  for (std::size_t k = 0; k + 1 < t.c.size() && !stopped(); ++k) {
    if (heavyTick()) break;
    if (const auto x = legContact(t.c[k], t.c[k + 1])) {
      t.insert(k + 1, *x, true);
      ++k;
      inserted = true;
    }
  }
  return inserted;
}

// A corner that cannot move and lies within twice the least clearance of the obstacles may be
// pinned at an edge or a vertex, on the side its legs are pulled towards (a bisection left it
// where a leg just clears the edge): its neighbours' moves turn that leg into the edge at once,
// so two corners hold each other. The corner is moved against its pull by its clearance and
// twice the least, which seats it on the far side of the edge, where both legs clear it and its
// neighbours can move (on a face it only steps off). The length grows by less than a
// millimetre, added (negative) to `gain`. Returns whether the corner moved.
bool Shortener::tautReseat(std::vector<Vec3>& c, std::size_t k, double& gain) {
  const Vec3 x = c[k];
  const double clr = checker_.clearance_m(x);
  if (!(clr > 0.0) || !(clr < 2.0 * opt_.taut_clearance_m)) return false;
  const Vec3 pull = (c[k - 1] - x).normalized() + (c[k + 1] - x).normalized();
  if (pull.norm() < 1e-6) return false;
  const Vec3 seat = x - (clr + 2.0 * opt_.taut_clearance_m) * pull.normalized();
  if (!tautFeasible(c[k - 1], seat, c[k + 1], true)) return false;
  gain += (x - c[k - 1]).norm() + (c[k + 1] - x).norm() - (seat - c[k - 1]).norm() -
          (c[k + 1] - seat).norm();
  c[k] = seat;
  return true;
}

}  // namespace rope::planner::detail
