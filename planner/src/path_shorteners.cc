#include "rope/planner/path_shorteners.h"

#include "pieces.h"
#include "solve_steps.h"
#include "rope/planner/certify.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace rope::planner {
namespace {

[[noreturn]] void fail(const char* where, const char* field, const char* what,
                       const std::string& value) {
  throw std::invalid_argument(std::string(where) + ": " + field + ": " + what + " (got " + value +
                              ")");
}

void requirePositive(const char* where, const char* field, double v) {
  if (!std::isfinite(v) || v <= 0.0)
    fail(where, field, "must be positive and finite", std::to_string(v));
}

void requireNonNegative(const char* where, const char* field, double v) {
  if (!std::isfinite(v) || v < 0.0)
    fail(where, field, "must be finite and >= 0", std::to_string(v));
}

std::vector<double> arcLengths(const std::vector<Vec3>& path) {
  std::vector<double> s(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) s[i] = s[i - 1] + (path[i] - path[i - 1]).norm();
  return s;
}

// The segment [i, i+1] holding arc length t, and the point there.
std::pair<std::size_t, Vec3> pointAt(const std::vector<Vec3>& path, const std::vector<double>& s,
                                     double t) {
  const auto it = std::upper_bound(s.begin(), s.end(), t);
  std::size_t i = it == s.begin() ? 0 : static_cast<std::size_t>(it - s.begin()) - 1;
  i = std::min(i, path.size() - 2);
  const double len = s[i + 1] - s[i];
  const double f = len > 0.0 ? std::clamp((t - s[i]) / len, 0.0, 1.0) : 0.0;
  return {i, path[i] + (path[i + 1] - path[i]) * f};
}

void appendDistinct(std::vector<Vec3>& out, const Vec3& p) {
  if (out.empty() || out.back() != p) out.push_back(p);
}

// Every segment of the polyline free (zero-length ones skipped); false once `poll` fired.
bool polylineFree(const CollisionChecker& checker, const std::vector<Vec3>& pts,
                  TerminationPoll& poll) {
  for (std::size_t k = 1; k < pts.size(); ++k) {
    if (poll.stop()) return false;
    if (pts[k] != pts[k - 1] && !checker.isSegmentFree(pts[k - 1], pts[k])) return false;
  }
  return true;
}

const TerminationCondition& neverStop() {
  static const TerminationCondition never = TerminationCondition::never();
  return never;
}

}  // namespace

void PartialShortcutOptions::validate() const {
  if (attempts == 0) fail("PartialShortcutOptions", "attempts", "must be positive", "0");
}

void NodePruningOptions::validate() const {
  if (attempts == 0) fail("NodePruningOptions", "attempts", "must be positive", "0");
}

void ElasticStripsOptions::validate() const {
  const char* w = "ElasticStripsOptions";
  requirePositive(w, "delta_m", delta_m);
  if (iterations == 0) fail(w, "iterations", "must be positive", "0");
  if (!(contraction_gain > 0.0 && contraction_gain <= 1.0)) {
    fail(w, "contraction_gain", "must be in (0, 1]", std::to_string(contraction_gain));
  }
  requireNonNegative(w, "repulsion_gain", repulsion_gain);
  requireNonNegative(w, "clearance_threshold_m", clearance_threshold_m);
  requirePositive(w, "gradient_step_m", gradient_step_m);
  requireNonNegative(w, "min_drop_m", min_drop_m);
  if (max_waypoints < 2) fail(w, "max_waypoints", "must be >= 2", std::to_string(max_waypoints));
}

std::vector<Vec3> partialShortcut(const CollisionChecker& checker, std::vector<Vec3> path,
                                  const PartialShortcutOptions& options, SplitMix64& rng,
                                  PlannerStats* stats) {
  return partialShortcut(checker, std::move(path), options, rng, neverStop(), stats);
}

std::vector<Vec3> partialShortcut(const CollisionChecker& checker, std::vector<Vec3> path,
                                  const PartialShortcutOptions& options, SplitMix64& rng,
                                  const TerminationCondition& termination, PlannerStats* stats) {
  options.validate();
  if (path.size() < 3) return path;
  TerminationPoll poll(termination);
  std::vector<double> s = arcLengths(path);
  for (std::uint64_t attempt = 0; attempt < options.attempts && !poll.stopNow(); ++attempt) {
    if (stats != nullptr) ++stats->shorten_passes;
    const double total = s.back();
    double a = rng.uniform(0.0, total);
    double b = rng.uniform(0.0, total);
    const auto axis = static_cast<int>(rng.next() % 3);
    if (a > b) std::swap(a, b);
    const auto [ia, pa] = pointAt(path, s, a);
    const auto [ib, pb] = pointAt(path, s, b);
    if (ia == ib || b - a <= 0.0) continue;  // one straight segment: nothing to gain
    // The new piece pa, m_{ia+1} .. m_{ib}, pb: only `axis` is interpolated along the arc.
    std::vector<Vec3> piece{pa};
    for (std::size_t k = ia + 1; k <= ib; ++k) {
      Vec3 m = path[k];
      m[axis] = pa[axis] + (pb[axis] - pa[axis]) * ((s[k] - a) / (b - a));
      piece.push_back(m);
    }
    piece.push_back(pb);
    const double old_length =
        (path[ia + 1] - pa).norm() + (s[ib] - s[ia + 1]) + (pb - path[ib]).norm();
    if (!(pathCost_m(piece) < old_length - 1e-12)) continue;
    if (!polylineFree(checker, piece, poll)) continue;
    // pa and pb split two old segments; their halves are re-checked too.
    if (!polylineFree(checker, {path[ia], pa}, poll) ||
        !polylineFree(checker, {pb, path[ib + 1]}, poll)) {
      continue;
    }
    std::vector<Vec3> out;
    out.reserve(path.size() + 2);
    for (std::size_t k = 0; k <= ia; ++k) appendDistinct(out, path[k]);
    for (const Vec3& p : piece) appendDistinct(out, p);
    for (std::size_t k = ib + 1; k < path.size(); ++k) appendDistinct(out, path[k]);
    path = std::move(out);
    s = arcLengths(path);
    if (stats != nullptr) ++stats->shortcuts;
    if (path.size() < 3) break;
  }
  return path;
}

std::vector<Vec3> randomNodePruning(const CollisionChecker& checker, std::vector<Vec3> path,
                                    const NodePruningOptions& options, SplitMix64& rng,
                                    PlannerStats* stats) {
  return randomNodePruning(checker, std::move(path), options, rng, neverStop(), stats);
}

std::vector<Vec3> randomNodePruning(const CollisionChecker& checker, std::vector<Vec3> path,
                                    const NodePruningOptions& options, SplitMix64& rng,
                                    const TerminationCondition& termination, PlannerStats* stats) {
  options.validate();
  TerminationPoll poll(termination);
  auto tryRemove = [&](std::size_t i) {
    const Vec3& a = path[i - 1];
    const Vec3& c = path[i + 1];
    // The triangle inequality makes the bypass never longer; the guard only absorbs rounding.
    if ((c - a).norm() > (path[i] - a).norm() + (c - path[i]).norm()) return false;
    if (!checker.isSegmentFree(a, c)) return false;
    path.erase(path.begin() + static_cast<std::ptrdiff_t>(i));
    if (stats != nullptr) ++stats->shortcuts;
    return true;
  };
  for (std::uint64_t attempt = 0; attempt < options.attempts && path.size() > 2; ++attempt) {
    if (poll.stopNow()) return path;
    if (stats != nullptr) ++stats->shorten_passes;
    tryRemove(1 + static_cast<std::size_t>(rng.next() % (path.size() - 2)));
  }
  if (options.final_sweep) {
    if (stats != nullptr) ++stats->shorten_passes;
    for (std::size_t i = 1; i + 1 < path.size();) {
      if (poll.stop()) return path;
      if (!tryRemove(i)) ++i;
    }
  }
  return path;
}

std::vector<Vec3> elasticStrips(const CollisionChecker& checker, std::vector<Vec3> path,
                                const ElasticStripsOptions& options, PlannerStats* stats) {
  return elasticStrips(checker, std::move(path), options, neverStop(), stats);
}

std::vector<Vec3> elasticStrips(const CollisionChecker& checker, std::vector<Vec3> path,
                                const ElasticStripsOptions& options,
                                const TerminationCondition& termination, PlannerStats* stats) {
  options.validate();
  if (path.size() < 2) return path;
  TerminationPoll poll(termination);
  // Resample every delta_m, corners kept; more than max_waypoints leaves the path as it is.
  std::vector<Vec3> strip{path.front()};
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Vec3 from = path[k - 1];
    const auto pieces =
        detail::piecesOf((path[k] - from).norm(), options.delta_m,
                         options.max_waypoints - std::min(options.max_waypoints, strip.size()));
    if (!pieces) {
      if (stats != nullptr) stats->node_limit_reached = true;
      return path;
    }
    const auto count = static_cast<double>(*pieces);
    for (std::uint64_t j = 1; j < *pieces; ++j) {
      if (poll.stop()) return path;
      appendDistinct(strip, from + (path[k] - from) * (static_cast<double>(j) / count));
    }
    appendDistinct(strip, path[k]);
  }
  if (strip.size() == 1) strip.push_back(path.back());

  std::vector<Vec3> best = strip;
  double best_cost = pathCost_m(strip);
  double previous = best_cost;
  const double h = options.gradient_step_m;
  for (std::uint64_t it = 0; it < options.iterations && !poll.fired(); ++it) {
    if (stats != nullptr) ++stats->shorten_passes;
    for (std::size_t i = 1; i + 1 < strip.size(); ++i) {
      if (poll.stop()) break;
      const Vec3 p = strip[i];
      Vec3 move = options.contraction_gain * ((strip[i - 1] + strip[i + 1]) / 2.0 - p);
      const double c = checker.clearance_m(p);
      if (std::isfinite(c) && c < options.clearance_threshold_m && options.repulsion_gain > 0.0) {
        Vec3 grad;
        for (int d = 0; d < 3; ++d) {
          Vec3 e = Vec3::Zero();
          e[d] = h;
          grad[d] = (checker.clearance_m(p + e) - checker.clearance_m(p - e)) / (2.0 * h);
        }
        if (grad.allFinite() && grad.norm() > 0.0) {
          move += options.repulsion_gain * (options.clearance_threshold_m - c) * grad.normalized();
        }
      }
      const double step = move.norm();
      if (step > options.delta_m) move *= options.delta_m / step;
      if (!(step > 1e-12)) continue;
      const Vec3 q = p + move;
      if (checker.isSegmentFree(strip[i - 1], q) && checker.isSegmentFree(q, strip[i + 1])) {
        strip[i] = q;
        if (stats != nullptr) ++stats->shortcuts;
      }
    }
    if (poll.fired()) break;  // the last iteration is incomplete: the best one is kept
    const double cost = pathCost_m(strip);
    if (cost < best_cost) {
      best = strip;
      best_cost = cost;
    }
    if (previous - cost < options.min_drop_m) break;
    previous = cost;
  }
  // Remove collinear waypoints (removal never lengthens; each merged segment is checked).
  for (std::size_t i = 1; i + 1 < best.size();) {
    if (poll.stop()) break;  // the collinear waypoints left are harmless
    const Vec3& a = best[i - 1];
    const Vec3& c = best[i + 1];
    const double bend = (best[i] - a).norm() + (c - best[i]).norm() - (c - a).norm();
    if (bend <= 1e-9 && checker.isSegmentFree(a, c)) {
      best.erase(best.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }
  return best;
}

std::string toString(PathShortener shortener) {
  switch (shortener) {
    case PathShortener::kPartialShortcut:
      return "rrt-connect-partial-shortcut";
    case PathShortener::kNodePruning:
      return "rrt-connect-node-pruning";
    case PathShortener::kElasticStrips:
      return "rrt-connect-elastic-strips";
  }
  return "rrt-connect-unknown-shortener";
}

void ShortenedRrtConnectOptions::validate() const {
  requirePositive("ShortenedRrtConnectOptions", "delta_m", delta_m);
  RrtConnectOptions{delta_m, false, delta_m, max_tree_nodes}.validate();
  partial_shortcut.validate();
  node_pruning.validate();
  elastic_strips.validate();
}

ShortenedRrtConnect::ShortenedRrtConnect(ShortenedRrtConnectOptions options, std::string name)
    : options_(std::move(options)),
      name_(name.empty() ? toString(options_.shortener) : std::move(name)),
      rng_(options_.seed) {
  options_.validate();
}

PlanResult ShortenedRrtConnect::solve(const CollisionChecker& checker, const Vec3& start,
                                      const Vec3& goal, const TerminationCondition& termination) {
  detail::SolveRun run = detail::beginSolve(checker, start, goal, rng_, options_.seed);
  if (!run.endpointsValid()) return run.finish();
  PlanResult& result = run.result;
  const detail::CountingChecker& counted = run.counted;

  const auto t0 = std::chrono::steady_clock::now();
  Forest forest(start, goal);
  result.status =
      growRrtConnect(counted, {options_.delta_m, false, options_.delta_m, options_.max_tree_nodes},
                     termination, rng_, forest, result.stats);
  result.stats.find_s = detail::secondsSince(t0);
  result.stats.nodes_a_found = result.stats.nodes_a = forest.a.size();
  result.stats.nodes_b_found = result.stats.nodes_b = forest.b.size();
  if (result.status != PlannerStatus::kExact) return run.finish();

  const auto t1 = std::chrono::steady_clock::now();
  std::vector<Vec3> path = rawPath(forest);
  result.stats.waypoints_found = path.size();
  result.stats.cost_found_m = pathCost_m(path);
  const std::uint64_t before = counted.segment_checks;
  switch (options_.shortener) {
    case PathShortener::kPartialShortcut:
      path = partialShortcut(counted, std::move(path), options_.partial_shortcut, rng_, termination,
                             &result.stats);
      break;
    case PathShortener::kNodePruning:
      path = randomNodePruning(counted, std::move(path), options_.node_pruning, rng_, termination,
                               &result.stats);
      break;
    case PathShortener::kElasticStrips:
      path = elasticStrips(counted, std::move(path), options_.elastic_strips, termination,
                           &result.stats);
      break;
  }
  result.stats.shorten_segment_checks = counted.segment_checks - before;
  TerminationPoll poll(termination);
  result.stats.stopped_shortening = poll.stopNow();
  detail::recordPath(checker, options_.certify, std::move(path), t1, result, poll);
  return run.finish();
}

}  // namespace rope::planner
