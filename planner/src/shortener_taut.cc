// The rope shortener's taut corners (ShortenOptions::taut_corners).

#include "shortener.h"

#include "rope/planner/certify.h"
#include "rope/planner/plan_result.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace rope::planner::detail {

// Whether corner y between a and b may be taken: y keeps a clearance above taut_clearance_m
// and both legs are free (isSegmentFree, exact: no margin on the legs, whose clearance a walk
// would only sample; the pieces are certified once, when the result is spliced in).
bool Shortener::tautFeasible(const Vec3& a, const Vec3& y, const Vec3& b, bool has_clearance) {
  if (heavyTick()) return false;
  if (has_clearance && !(checker_.clearance_m(y) > opt_.taut_clearance_m)) return false;
  if (!checker_.isFree(y)) return false;
  return segmentFree(a, y) && segmentFree(y, b);
}

// Whether the leg [p, q] is free (isSegmentFree) and, with certify_pieces and a clearance,
// each of the pieces it will be resampled into (every delta) is certified from its start.
bool Shortener::tautLegFree(const Vec3& p, const Vec3& q, bool has_clearance) {
  if (!segmentFree(p, q)) return false;
  if (!opt_.certify_pieces || !has_clearance) return true;
  const auto pieces = detail::piecesOf((q - p).norm(), opt_.delta_m, budget_.nodes_left + 1);
  if (!pieces) return false;
  const auto count = static_cast<double>(*pieces);
  Vec3 prev = p;
  for (std::uint64_t n = 1; n <= *pieces; ++n) {
    const Vec3 next = n == *pieces ? q : Vec3(p + (q - p) * (static_cast<double>(n) / count));
    ++stats_.piece_certifications;
    if (certifySegmentByClearance(checker_, prev, next, budget_.poll) == Certification::kBlocked) {
      return false;
    }
    prev = next;
  }
  return !stopped();
}

// The clearance gradient at x by central differences (zero when flat or unavailable).
Vec3 Shortener::clearanceGradient(const Vec3& x, double clr) {
  const double h = std::clamp(0.5 * clr, 1e-7, 1e-2);
  Vec3 n;
  for (int i = 0; i < 3; ++i) {
    const Vec3 e = Vec3::Unit(i) * h;
    n[i] = checker_.clearance_m(x + e) - checker_.clearance_m(x - e);
  }
  if (!n.allFinite() || n.norm() < 1e-12) return Vec3::Zero();
  return n.normalized();
}

// Whether the corners c[k..m] moved by v may be taken (the corners keep the clearance, every
// leg from c[k - 1] to c[m + 1] is free).
bool Shortener::tautGroupFeasible(const std::vector<Vec3>& c, std::size_t k, std::size_t m,
                                  const Vec3& v, bool has_clearance) {
  if (k == m) return tautFeasible(c[k - 1], c[k] + v, c[k + 1], has_clearance);
  for (std::size_t i = k; i <= m; ++i) {
    if (heavyTick()) return false;
    const Vec3 y = c[i] + v;
    if (has_clearance && !(checker_.clearance_m(y) > opt_.taut_clearance_m)) return false;
    if (!checker_.isFree(y)) return false;
  }
  for (std::size_t i = k - 1; i <= m; ++i) {
    const Vec3 p = i < k ? c[i] : Vec3(c[i] + v);
    const Vec3 q = i + 1 > m ? c[i + 1] : Vec3(c[i + 1] + v);
    if (!segmentFree(p, q)) return false;
  }
  return true;
}

// The direction of the obstacle's edge nearest x, when x is near one: the clearance gradient
// at four points around x in its tangent plane (oriented by `along`) turns about the edge,
// and the largest cross product with the gradient at x lies along it. Zero when there is no
// turn (a face, or no obstacle near).
Vec3 Shortener::edgeDirection(const Vec3& x, const Vec3& n, const Vec3& along, double clr) {
  const Vec3 tangent = along - along.dot(n) * n;
  if (tangent.norm() < 1e-12) return Vec3::Zero();
  const Vec3 u = tangent.normalized();
  const Vec3 w = n.cross(u);
  // At two scales, so that a corner beside an edge (on a face, near its rim) finds it too.
  // (On a convex obstacle the tangent plane keeps at least the clearance of x.)
  Vec3 e = Vec3::Zero();
  for (const double scale : {2.0, 16.0}) {
    const double s = std::clamp(scale * clr, 1e-6, 1e-2);
    for (const Vec3& step : {u, Vec3(-u), w, Vec3(-w)}) {
      const Vec3 x2 = x + s * step;
      const Vec3 cross = n.cross(clearanceGradient(x2, checker_.clearance_m(x2)));
      if (cross.norm() > e.norm()) e = cross;
    }
    if (e.norm() > 1e-3) break;
  }
  return e.norm() > 1e-3 ? Vec3(e.normalized()) : Vec3::Zero();
}

// The direction of the obstacle's edge near x (edgeDirection, n the clearance gradient there),
// oriented along `pull`; nullopt when there is no edge or it is across the pull.
std::optional<Vec3> Shortener::pulledEdge(const Vec3& x, const Vec3& n, const Vec3& pull,
                                          double clr) {
  if (n.norm() < 0.5) return std::nullopt;
  Vec3 e = edgeDirection(x, n, pull, clr);
  if (e.dot(pull) < 0.0) e = -e;
  if (!(e.dot(pull) > 1e-9 * pull.norm())) return std::nullopt;
  return e;
}

// The t minimising |xa + t d - a| + |b - xb - t d| (d a unit vector), in closed form: with a and
// b at parameters ta, tb and distances ha, hb from the line, the two legs make equal angles with
// it at (ta hb + tb ha) / (ha + hb).
namespace {
double lineMinimum(const Vec3& a, const Vec3& xa, const Vec3& xb, const Vec3& b, const Vec3& d) {
  const Vec3 pa = a - xa;
  const Vec3 pb = b - xb;
  const double ta = pa.dot(d);
  const double tb = pb.dot(d);
  const double ha = (pa - ta * d).norm();
  const double hb = (pb - tb * d).norm();
  return ha + hb > 1e-15 ? (ta * hb + tb * ha) / (ha + hb) : std::min(ta, tb);
}

// The largest step found feasible by bisection between the feasible 0 and the infeasible
// `bad`, `halvings` times at most; it stops early when the gain left at `bad` is at most
// `floor`, or the bracket's span of gain at most `min_gain`.
template <class Gain, class Feasible, class Stopped>
double bisectStep(double bad, int halvings, const Gain& gain, double floor, double min_gain,
                  const Feasible& feasible, const Stopped& stopped) {
  double ok = 0.0;
  for (int it = 0; it < halvings && !stopped(); ++it) {
    if (gain(bad) <= floor || gain(bad) - gain(ok) <= min_gain) break;
    const double mid = 0.5 * (ok + bad);
    if (feasible(mid)) {
      ok = mid;
    } else {
      bad = mid;
    }
  }
  return ok;
}
}  // namespace

// Further halvings of an edge line whose first ones all failed (tautMove's last resort).
constexpr int kDeeperHalvings = 4;

// Moves the corners c[k..m] (one, or two joined by a short leg, which move as one: the two
// rims of a thin wall) rigidly to lower the length of the outer legs (to c[k - 1] and
// c[m + 1]), along the best of a few directions: the pull of the legs, each outer leg (the
// corner slides along it: always a descent direction), the pull in the tangent plane of the
// nearest obstacle, and the obstacle's edge (see edgeDirection); the pull alone when its
// minimum is feasible. Along each the length is convex: its minimum t* is in closed form, then
// the largest feasible step in [0, t*] is found by bisection on tautGroupFeasible. Returns the
// gain.
double Shortener::tautMove(std::vector<Vec3>& c, std::size_t k, std::size_t m, bool has_clearance) {
  const Vec3 a = c[k - 1];
  const Vec3 xa = c[k];
  const Vec3 xb = c[m];
  const Vec3 b = c[m + 1];
  const double la = (xa - a).norm();
  const double lb = (b - xb).norm();
  if (la < 1e-12 || lb < 1e-12) return 0.0;
  const Vec3 pull = -((xa - a) / la + (xb - b) / lb);
  if (pull.norm() < 1e-12) return 0.0;
  const double f0 = la + lb;
  const auto f = [&](double t, const Vec3& d) {
    return (xa + t * d - a).norm() + (b - xb - t * d).norm();
  };
  double best_gain = 0.0;
  Vec3 best = Vec3::Zero();
  std::vector<Vec3> edges;  // the edge lines tried
  // Tries the line x + t d, t in [0, t_max]; returns whether its free minimum was feasible.
  // `deeper`: the line again after its halvings all failed, halved further from the last.
  const auto tryLine = [&](const Vec3& d, double t_max, bool deeper = false) {
    // The length is convex in t, so clamping to [0, t_max] gives the minimum there.
    const double t_star = std::clamp(lineMinimum(a, xa, xb, b, d), 0.0, t_max);
    const double floor = std::max(best_gain, opt_.taut_min_move_gain_m);
    if (f0 - f(t_star, d) <= floor) return false;
    double t = t_star;
    const bool free_minimum = !deeper && tautGroupFeasible(c, k, m, t * d, has_clearance);
    if (!free_minimum) {
      t = bisectStep(
          deeper ? std::ldexp(t_star, -opt_.taut_halvings) : t_star,
          deeper ? kDeeperHalvings : opt_.taut_halvings, [&](double s) { return f0 - f(s, d); },
          floor, opt_.taut_min_move_gain_m,
          [&](double s) { return tautGroupFeasible(c, k, m, s * d, has_clearance); },
          [&] { return stopped(); });
    }
    const double gain = f0 - f(t, d);
    if (t > 0.0 && gain > floor) {
      best_gain = gain;
      best = t * d;
    }
    return free_minimum;
  };
  // An edge's line, remembered for the last resort below.
  const auto tryEdge = [&](const Vec3& e) {
    tryLine(e, la + lb);
    edges.push_back(e);
  };
  // The pull first: when its minimum is free, the corner goes there.
  if (tryLine(pull.normalized(), la + lb)) {
    for (std::size_t i = k; i <= m; ++i) c[i] += best;
    return best_gain;
  }
  // (Half way at most: a corner slid onto its neighbour would be lost, not moved.)
  tryLine((a - xa) / la, 0.5 * la);
  tryLine((b - xb) / lb, 0.5 * lb);
  if (has_clearance) {
    for (const Vec3& x : {xa, xb}) {
      if (stopped()) break;
      const double clr = checker_.clearance_m(x);
      if (!(clr < 0.25 * std::min(la, lb))) continue;  // no obstacle near enough to hold it
      const Vec3 n = clearanceGradient(x, clr);
      if (n.norm() < 0.5) continue;
      const Vec3 tangent = pull - pull.dot(n) * n;
      if (tangent.norm() > 1e-9 * pull.norm()) tryLine(tangent.normalized(), la + lb);
      if (const auto e = pulledEdge(x, n, pull, clr)) tryEdge(*e);
      if (k == m) break;
    }
  }
  // Nothing moved: a leg that grazes an obstacle's edge may be what holds the corner (every line
  // above turns the leg into it at once). A move along that edge slides the leg along it.
  if (best_gain == 0.0 && has_clearance) {
    const std::array<Vec3, 2> from{xa, xb}, to{a, b};  // the outer legs
    const std::array<double, 2> length{la, lb};
    std::array<double, 2> lowest_s{0.0, 0.0};  // where each comes nearest, from its corner
    for (int i = 0; i < 2 && !stopped(); ++i) {
      const auto q = legGraze(from[i], to[i], &lowest_s[i]);
      if (!q) continue;
      const double clr = checker_.clearance_m(*q);
      if (const auto e = pulledEdge(*q, clearanceGradient(*q, clr), pull, clr)) tryEdge(*e);
    }
    // Still nothing: two last resorts, the best of them taken. Along an edge, the free minimum
    // can be far beyond the first obstacle that a leg meets (a corner on a window's far rim,
    // its leg through the near one), past every halving: the edges again, halved further. And
    // the corner slid along a leg up to where that leg comes nearest (a corner just short of a
    // rim its leg grazes: the slide's halvings from half the leg all overshoot it).
    if (best_gain == 0.0) {
      for (const Vec3& e : edges) {
        if (best_gain > 0.0 || stopped()) break;
        tryLine(e, la + lb, true);
      }
      for (int i = 0; i < 2; ++i) {
        if (!(lowest_s[i] > 0.0 && lowest_s[i] < 0.25 * length[i])) continue;
        tryLine((to[i] - from[i]) / length[i], std::min(lowest_s[i], 0.5 * length[i]));
      }
    }
  }
  if (best_gain > 0.0) {
    for (std::size_t i = k; i <= m; ++i) c[i] += best;
  }
  return best_gain;
}

// Moves the corners c to c + s (c - prev) for the largest s of 1, 2, 4, ... 32 that keeps
// shortening, every moved corner keeping the clearance and every leg free; returns the gain.
double Shortener::extrapolate(std::vector<Vec3>& c, const std::vector<Vec3>& prev,
                              bool has_clearance) {
  std::vector<Vec3> step(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) step[k] = c[k] - prev[k];
  double length = pathCost_m(c);
  const double start = length;
  std::vector<Vec3> trial(c.size());
  for (double s = 1.0; s <= 32.0 && !stopped(); s *= 2.0) {
    if (heavyTick()) break;
    for (std::size_t k = 0; k < c.size(); ++k) trial[k] = c[k] + s * step[k];
    const double trial_length = pathCost_m(trial);
    if (!(trial_length < length - opt_.taut_min_move_gain_m)) break;
    bool ok = true;
    for (std::size_t k = 1; k + 1 < c.size() && ok; ++k) {
      if (step[k].squaredNorm() == 0.0) continue;
      ok = checker_.isFree(trial[k]) &&
           (!has_clearance || checker_.clearance_m(trial[k]) > opt_.taut_clearance_m);
    }
    for (std::size_t k = 0; k + 1 < c.size() && ok; ++k) {
      if (step[k].squaredNorm() == 0.0 && step[k + 1].squaredNorm() == 0.0) continue;
      ok = segmentFree(trial[k], trial[k + 1]);
    }
    if (!ok) break;
    c = trial;
    length = trial_length;
  }
  return start - length;
}

// Pulls the corners of the path taut (see ShortenOptions::taut_corners) and splices the
// result in when it is shorter and every new piece is free and certified. Returns whether it
// changed the path.
bool Shortener::tautCorners() {
  TautCorners t;
  if (!tautCollect(t)) return false;
  const double before = pathCost_m(t.c);
  const double tol = opt_.taut_convergence_ratio * before;
  bool inserted_last = false;
  double length_at_insertion = std::numeric_limits<double>::infinity();
  for (std::uint32_t round = 0; round < opt_.taut_max_rounds && !stopped(); ++round) {
    double gain = 0.0;
    bool merged = false;
    const std::vector<Vec3> before_round = t.c;
    // Corners just put at contacts wait a round for their neighbours (tautRound): a round that
    // starts with one has not converged, whatever it gained.
    const bool had_fresh = std::find(t.fresh.begin(), t.fresh.end(), true) != t.fresh.end();
    tautRound(t, round, gain, merged);
    tautPairs(t, gain);
    // Coordinate moves converge linearly along a chain of corners (each held by its
    // neighbours): the round's displacement is extrapolated, doubling while it shortens. Also
    // after a round that gained less than the convergence test asks: two corners on the rims
    // of a window, each pinning the other's leg, crawl by a fraction of a millimetre a round,
    // centimetres short of their place.
    if (t.c.size() == before_round.size() && gain > 0.0) {
      const double g = extrapolate(t.c, before_round, t.has_clearance);
      gain += g;
      if (g > 0.0) {
        for (std::size_t k = 1; k + 1 < t.c.size(); ++k) {
          if (t.c[k] != before_round[k]) t.touch(k);
        }
      }
    }
    if (gain > tol || merged) {
      inserted_last = false;
      continue;
    }
    if (had_fresh) continue;
    // Converged for these corners: give the legs that graze an obstacle a corner where they
    // touch it, and go on; stop when that adds nothing (or just did, to no avail).
    // Each series of insertions must pay: the corners, converged again, must be shorter than
    // before the last one (on a curved surface a sagging leg always has a contact).
    if (!t.has_clearance || !opt_.taut_contacts || inserted_last) break;
    const double now = pathCost_m(t.c);
    if (!(now < length_at_insertion - tol)) break;
    length_at_insertion = now;
    if (!tautInsertContacts(t)) break;
    inserted_last = true;
  }
  if (stopped()) return false;
  return tautSplice(t, before);
}

void Shortener::TautCorners::erase(std::size_t k) {
  const auto at_k = [k](auto& v) { v.erase(v.begin() + static_cast<long>(k)); };
  at_k(c);
  at_k(at);
  at_k(fresh);
  at_k(changed_at);
  at_k(single_tried_at);
  at_k(pair_tried_at);
  // The corners on either side now share a leg.
  touch(k - 1);
  touch(k);
}

void Shortener::TautCorners::insert(std::size_t k, const Vec3& x, bool is_fresh) {
  const long i = static_cast<long>(k);
  c.insert(c.begin() + i, x);
  at.insert(at.begin() + i, kMoved);
  fresh.insert(fresh.begin() + i, is_fresh);
  changed_at.insert(changed_at.begin() + i, ++clock);
  single_tried_at.insert(single_tried_at.begin() + i, 0);
  pair_tried_at.insert(pair_tried_at.begin() + i, 0);
  touch(k - 1);
  touch(k + 1);
}

bool Shortener::TautCorners::singleStale(std::size_t k) const {
  return single_tried_at[k] > std::max({changed_at[k - 1], changed_at[k], changed_at[k + 1]});
}

bool Shortener::TautCorners::pairStale(std::size_t k) const {
  return pair_tried_at[k] >
         std::max({changed_at[k - 1], changed_at[k], changed_at[k + 1], changed_at[k + 2]});
}

// The path reduced to its corners (its turning elements and its ends); false when it has none.
bool Shortener::tautCollect(TautCorners& t) {
  t.at.push_back(0);
  for (std::size_t k = 1; k + 1 < path_.size(); ++k) {
    if (len_[k + 1] - len_[k - 1] - (path_[k + 1].p - path_[k - 1].p).norm() > 1e-12) {
      t.at.push_back(k);
    }
  }
  t.at.push_back(path_.size() - 1);
  if (t.at.size() < 3) return false;
  for (const auto k : t.at) t.c.push_back(path_[k].p);
  t.original = t.at;
  t.fresh.assign(t.c.size(), false);
  t.changed_at.assign(t.c.size(), 1);
  t.single_tried_at.assign(t.c.size(), 0);
  t.pair_tried_at.assign(t.c.size(), 0);
  t.lossy_merges_left = t.c.size();
  t.has_clearance = !std::isnan(checker_.clearance_m(path_[0].p));
  return true;
}

// One round over the single corners: each is dropped, merged with its neighbour or moved
// (tautMove); the gains are added to `gain`, and `merged` is set by a merge that cost length.
void Shortener::tautRound(TautCorners& t, std::uint32_t round, double& gain, bool& merged) {
  for (std::size_t k = 1; k + 1 < t.c.size() && !stopped(); ++k) {
    if (tautDrop(t, k, round, gain)) {
      --k;
      continue;
    }
    if (tautMerge(t, k, round, gain, merged)) continue;
    if (t.fresh[k]) {  // its neighbours move first
      t.fresh[k] = false;
      continue;
    }
    if (t.singleStale(k)) continue;
    if (heavyTick()) break;
    const double g = tautMove(t.c, k, k, t.has_clearance);
    if (g > 0.0 || (t.has_clearance && tautReseat(t.c, k, gain))) {
      gain += g;  // 0 after a seating, which adds its own change
      t.at[k] = TautCorners::kMoved;
      t.touch(k);
    } else {
      t.single_tried_at[k] = ++t.clock;
    }
  }
}

// A slight corner whose neighbours see each other goes (any in the first round). So does one
// with a leg far shorter than the other, which only couples it to its neighbour (two corners
// on one edge): dropping a corner always shortens the path. A corner just put at a contact is
// straight; it stays until it has moved once. Returns whether corner k went.
bool Shortener::tautDrop(TautCorners& t, std::size_t k, std::uint32_t round, double& gain) {
  auto& c = t.c;
  const double bend =
      (c[k] - c[k - 1]).norm() + (c[k + 1] - c[k]).norm() - (c[k + 1] - c[k - 1]).norm();
  const double short_leg = std::min((c[k] - c[k - 1]).norm(), (c[k + 1] - c[k]).norm());
  if (t.fresh[k] ||
      !(round == 0 ? bend < opt_.min_gain_m
                   : (bend < 1e-6 || short_leg < 10.0 * opt_.taut_clearance_m)) ||
      !segmentFree(c[k - 1], c[k + 1])) {
    return false;
  }
  gain += bend;
  t.erase(k);
  return true;
}

// Two corners closer than 10 taut_clearance_m on one edge, neither of which can go alone: one
// corner in their stead, at their midpoint pushed off the obstacle to twice the clearance.
// Not in the first round. Returns whether corners k and k + 1 became one.
bool Shortener::tautMerge(TautCorners& t, std::size_t k, std::uint32_t round, double& gain,
                          bool& merged) {
  auto& c = t.c;
  if (t.fresh[k] || round == 0 || k + 2 >= c.size() ||
      !((c[k + 1] - c[k]).norm() < 10.0 * opt_.taut_clearance_m)) {
    return false;
  }
  const double old_length =
      (c[k] - c[k - 1]).norm() + (c[k + 1] - c[k]).norm() + (c[k + 2] - c[k + 1]).norm();
  // Pushed along the sum of the two corners' clearance gradients (on the two faces of an edge:
  // its bisector).
  Vec3 away = Vec3::Zero();
  if (t.has_clearance) {
    away = clearanceGradient(c[k], checker_.clearance_m(c[k])) +
           clearanceGradient(c[k + 1], checker_.clearance_m(c[k + 1]));
  }
  const auto y = pushedOff(0.5 * (c[k] + c[k + 1]), t.has_clearance, away);
  if (!y) return false;
  const double new_length = (*y - c[k - 1]).norm() + (c[k + 2] - *y).norm();
  // It may cost a little (the new corner is farther off the edge): corners only merge, so this
  // happens a bounded number of times, and it frees them to move.
  const bool lossy = !(new_length < old_length);
  if (!(!lossy ||
        (t.lossy_merges_left > 0 && new_length < old_length + 10.0 * opt_.taut_clearance_m)) ||
      !tautFeasible(c[k - 1], *y, c[k + 2], t.has_clearance)) {
    return false;
  }
  gain += std::max(0.0, old_length - new_length);
  if (lossy) {
    --t.lossy_merges_left;
    merged = true;
  }
  c[k] = *y;
  t.at[k] = TautCorners::kMoved;
  t.erase(k + 1);
  t.touch(k);
  return true;
}

// Pairs joined by a leg shorter than both outer legs move as one: coordinate moves of either
// alone are held by the other (the rims of a thin wall). Their gains are added to `gain`.
void Shortener::tautPairs(TautCorners& t, double& gain) {
  auto& c = t.c;
  for (std::size_t k = 1; k + 2 < c.size() && !stopped(); ++k) {
    const double mid = (c[k + 1] - c[k]).norm();
    if (mid >= (c[k] - c[k - 1]).norm() || mid >= (c[k + 2] - c[k + 1]).norm()) continue;
    if (t.pairStale(k)) continue;
    if (heavyTick()) break;
    const double g = tautMove(c, k, k + 1, t.has_clearance);
    if (g > 0.0) {
      gain += g;
      t.at[k] = TautCorners::kMoved;
      t.at[k + 1] = TautCorners::kMoved;
      t.touch(k);
      t.touch(k + 1);
    } else {
      t.pair_tried_at[k] = ++t.clock;
    }
  }
}

// Splices the corners' changed span into the path when it is shorter than the path there (and
// than `before`, the corners' first length, by taut_min_move_gain_m) and every leg is free.
bool Shortener::tautSplice(const TautCorners& t, double before) {
  const auto& c = t.c;
  const auto& at = t.at;
  const double after = pathCost_m(c);
  if (!(after < before - opt_.taut_min_move_gain_m)) return false;
  // The changed span: from the last unchanged corner before the first change to the first
  // unchanged one after the last (removed corners change the legs around them).
  auto unchangedPair = [&](std::size_t s) {  // slots s and s + 1 and the leg between unchanged
    if (at[s] == TautCorners::kMoved || at[s + 1] == TautCorners::kMoved) return false;
    const auto pos = std::find(t.original.begin(), t.original.end(), at[s]);
    return pos + 1 != t.original.end() && *(pos + 1) == at[s + 1];
  };
  std::size_t lo = 0;
  while (lo + 1 < c.size() && unchangedPair(lo)) ++lo;
  std::size_t hi = c.size() - 1;
  while (hi > lo && unchangedPair(hi - 1)) --hi;
  if (lo >= hi) return false;
  const std::vector<Vec3> span(c.begin() + static_cast<long>(lo),
                               c.begin() + static_cast<long>(hi) + 1);
  std::optional<std::vector<Vec3>> between = resampled(span);
  if (!between) return false;
  const std::size_t i = at[lo];
  const std::size_t j = at[hi];
  const double old_length = len_[j] - len_[i];
  if (!(pathCost_m(span) < old_length - opt_.taut_min_move_gain_m)) return false;
  // Every leg free (as the moves required) and each of its pieces certified by a clearance
  // walk. Not chainFree, which also asks isSegmentFree of every piece: a planning map's
  // isSegmentFree, a walk on a lower-bound clearance, can refuse a piece of a leg it accepts
  // whole (on env3 it threw away nearly every result); the certified pieces are the proof
  // that counts (and RrtRope certifies the returned path again).
  for (std::size_t q = 0; q + 1 < span.size(); ++q) {
    if (!tautLegFree(span[q], span[q + 1], t.has_clearance)) return false;
  }
  if (!takeNodes(between->size() + 1)) return false;
  splice(i, j, *between);
  ++stats_.taut_splices;
  return true;
}

}  // namespace rope::planner::detail
