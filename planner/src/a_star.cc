#include "rope/planner/a_star.h"

#include "solve_steps.h"
#include "rope/planner/certify.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

namespace rope::planner {
namespace {

constexpr std::uint64_t kMaxIndexable = 0x7fffffffULL;  // parents are 32-bit

enum : std::uint8_t { kUnknown = 0, kFree = 1, kBlocked = 2 };

// The lattice over the bounds and the lazily filled search state.
class Lattice {
 public:
  Lattice(const CollisionChecker& checker, double res, std::array<std::int64_t, 3> n)
      : checker_(checker), min_(checker.bounds().min_m), res_(res), n_(n) {
    const auto total = static_cast<std::size_t>(n[0] * n[1] * n[2]);
    state_.assign(total, kUnknown);
  }
  [[nodiscard]] std::int64_t size() const { return n_[0] * n_[1] * n_[2]; }
  [[nodiscard]] std::int64_t index(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return i + n_[0] * (j + n_[1] * k);
  }
  [[nodiscard]] std::array<std::int64_t, 3> coords(std::int64_t idx) const {
    return {idx % n_[0], (idx / n_[0]) % n_[1], idx / (n_[0] * n_[1])};
  }
  [[nodiscard]] bool inside(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < n_[0] && j < n_[1] && k < n_[2];
  }
  [[nodiscard]] Vec3 position(std::int64_t idx) const {
    const auto c = coords(idx);
    return min_ + res_ * Vec3(static_cast<double>(c[0]), static_cast<double>(c[1]),
                              static_cast<double>(c[2]));
  }
  bool usable(std::int64_t idx) {
    auto& s = state_[static_cast<std::size_t>(idx)];
    if (s == kUnknown) s = checker_.isFree(position(idx)) ? kFree : kBlocked;
    return s == kFree;
  }
  [[nodiscard]] const std::array<std::int64_t, 3>& n() const { return n_; }
  [[nodiscard]] double resolution() const { return res_; }
  [[nodiscard]] const Vec3& origin() const { return min_; }

 private:
  const CollisionChecker& checker_;
  Vec3 min_;
  double res_;
  std::array<std::int64_t, 3> n_;
  std::vector<std::uint8_t> state_;
};

// The nearest usable lattice node seeing p through a free segment, looked for in growing cubes
// around p's cell (candidates by distance, then index). -1 when none within 8 cells.
// -2 when `poll` fired.
std::int64_t attach(Lattice& lattice, const CollisionChecker& checker, const Vec3& p,
                    TerminationPoll& poll) {
  const Vec3 cell = (p - lattice.origin()) / lattice.resolution();
  std::array<std::int64_t, 3> base{};
  for (int d = 0; d < 3; ++d) {
    // p is inside the bounds (checkEndpoints), so the cell lies in [0, n] and the cast is safe;
    // the clamp only guards that precondition.
    base[d] = static_cast<std::int64_t>(
        std::clamp(std::floor(cell[d]), 0.0, static_cast<double>(lattice.n()[d])));
  }
  std::int64_t tried_half = 0;  // the cube of half-width tried_half was already tried
  for (const std::int64_t half : {1, 2, 4, 8}) {
    std::vector<std::pair<double, std::int64_t>> candidates;
    for (std::int64_t k = base[2] - half + 1; k <= base[2] + half; ++k) {
      for (std::int64_t j = base[1] - half + 1; j <= base[1] + half; ++j) {
        for (std::int64_t i = base[0] - half + 1; i <= base[0] + half; ++i) {
          if (!lattice.inside(i, j, k)) continue;
          const bool tried = tried_half > 0 && i > base[0] - tried_half &&
                             i <= base[0] + tried_half && j > base[1] - tried_half &&
                             j <= base[1] + tried_half && k > base[2] - tried_half &&
                             k <= base[2] + tried_half;
          if (tried) continue;
          const std::int64_t idx = lattice.index(i, j, k);
          candidates.emplace_back((lattice.position(idx) - p).norm(), idx);
        }
      }
    }
    std::sort(candidates.begin(), candidates.end());
    for (const auto& [d, idx] : candidates) {
      if (poll.stop()) return -2;
      if (lattice.usable(idx) && checker.isSegmentFree(p, lattice.position(idx))) return idx;
    }
    tried_half = half;
  }
  return -1;
}

// The lattice's spacing and node counts over `bounds`: options.resolution_m, coarsened by
// steps of 1.25 while it has more than max_cells nodes when options.coarsen_to_fit.
struct LatticeSize {
  double res = 0.0;
  std::array<std::int64_t, 3> n{};
  double cells = 1.0;  // the node count, as a double (it may exceed every integer type)
};

LatticeSize fitLattice(const Bounds& bounds, const AStarOptions& options) {
  LatticeSize size;
  size.res = options.resolution_m;
  const auto count = [&] {
    size.cells = 1.0;
    for (int d = 0; d < 3; ++d) {
      const double c = std::floor(bounds.size_m()[d] / size.res + 1e-9) + 1.0;
      size.cells *= c;
      size.n[d] = static_cast<std::int64_t>(std::min(c, 1e12));
    }
  };
  count();
  // Each step divides the node count by about 1.95; a few hundred steps reach any finite box.
  for (int step = 0;
       options.coarsen_to_fit && step < 2000 && size.cells > static_cast<double>(options.max_cells);
       ++step) {
    size.res *= 1.25;
    count();
  }
  return size;
}

// One of the 26 moves between neighbouring lattice nodes, with its length.
struct Move {
  std::array<std::int64_t, 3> d;
  double length_m;
};

// The 26 moves in a fixed order.
std::vector<Move> latticeMoves(double res) {
  std::vector<Move> moves;
  for (std::int64_t dz = -1; dz <= 1; ++dz) {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        moves.push_back(
            {{dx, dy, dz}, res * std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz))});
      }
    }
  }
  return moves;
}

// What A* over the lattice left: each node's parent, the nodes reached, whether the target was
// closed.
struct LatticeSearch {
  std::vector<std::int32_t> parent;
  std::uint64_t reached = 1;
  bool found = false;
};

// A* from source to target over the usable nodes, through free segments; ties broken by the
// largest g, then the lowest index. Counts its iterations in stats; stops when `poll` fires.
LatticeSearch searchLattice(Lattice& lattice, const CollisionChecker& checker, std::int64_t source,
                            std::int64_t target, TerminationPoll& poll, PlannerStats& stats) {
  const std::vector<Move> moves = latticeMoves(lattice.resolution());
  const auto total = static_cast<std::size_t>(lattice.size());
  LatticeSearch out;
  out.parent.assign(total, -1);
  std::vector<double> g(total, std::numeric_limits<double>::infinity());
  std::vector<bool> closed(total, false);
  const Vec3 target_p = lattice.position(target);
  // (f, -g, index): smallest f, then largest g, then lowest index.
  using Entry = std::tuple<double, double, std::int64_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  g[static_cast<std::size_t>(source)] = 0.0;
  open.emplace((lattice.position(source) - target_p).norm(), -0.0, source);
  while (!open.empty()) {
    if (poll.stopNow()) break;
    const auto [f, neg_g, u] = open.top();
    open.pop();
    const auto us = static_cast<std::size_t>(u);
    if (closed[us] || -neg_g > g[us]) continue;
    closed[us] = true;
    ++stats.iterations;
    if (u == target) {
      out.found = true;
      break;
    }
    const auto c = lattice.coords(u);
    const Vec3 up = lattice.position(u);
    for (const Move& m : moves) {
      const std::int64_t i = c[0] + m.d[0];
      const std::int64_t j = c[1] + m.d[1];
      const std::int64_t k = c[2] + m.d[2];
      if (!lattice.inside(i, j, k)) continue;
      const std::int64_t v = lattice.index(i, j, k);
      const auto vs = static_cast<std::size_t>(v);
      const double gv = g[us] + m.length_m;
      if (closed[vs] || gv >= g[vs]) continue;
      if (!lattice.usable(v)) continue;
      const Vec3 vp = lattice.position(v);
      if (!checker.isSegmentFree(up, vp)) continue;
      if (std::isinf(g[vs])) ++out.reached;
      g[vs] = gv;
      out.parent[vs] = static_cast<std::int32_t>(u);
      open.emplace(gv + (vp - target_p).norm(), -gv, v);
    }
  }
  return out;
}

// The path start, source ... target (the lattice nodes where the move direction changes),
// goal, without repeated points.
std::vector<Vec3> latticePath(const Lattice& lattice, const std::vector<std::int32_t>& parent,
                              std::int64_t source, std::int64_t target, const Vec3& start,
                              const Vec3& goal) {
  std::vector<std::int64_t> chain;
  for (std::int64_t v = target; v >= 0; v = parent[static_cast<std::size_t>(v)]) {
    chain.push_back(v);
    if (v == source) break;
  }
  std::reverse(chain.begin(), chain.end());
  std::vector<Vec3> path{start};
  auto push = [&](const Vec3& p) {
    if (p != path.back()) path.push_back(p);
  };
  for (std::size_t s = 0; s < chain.size(); ++s) {
    // Keep a lattice node only where the move direction changes (or at the chain's ends).
    if (s > 0 && s + 1 < chain.size()) {
      const auto a = lattice.coords(chain[s - 1]);
      const auto b = lattice.coords(chain[s]);
      const auto d = lattice.coords(chain[s + 1]);
      if (b[0] - a[0] == d[0] - b[0] && b[1] - a[1] == d[1] - b[1] && b[2] - a[2] == d[2] - b[2]) {
        continue;
      }
    }
    push(lattice.position(chain[s]));
  }
  push(goal);
  if (path.size() == 1) path.push_back(goal);  // start == goal
  return path;
}

}  // namespace

void AStarOptions::validate() const {
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0) {
    throw std::invalid_argument("AStarOptions: resolution_m: must be positive and finite (got " +
                                std::to_string(resolution_m) + ")");
  }
  if (max_cells == 0 || max_cells > kMaxIndexable) {
    throw std::invalid_argument("AStarOptions: max_cells: must be in [1, " +
                                std::to_string(kMaxIndexable) + "] (got " +
                                std::to_string(max_cells) + ")");
  }
}

AStar::AStar(AStarOptions options, std::string name) : options_(options), name_(std::move(name)) {
  options_.validate();
}

PlanResult AStar::solve(const CollisionChecker& checker, const Vec3& start, const Vec3& goal,
                        const TerminationCondition& termination) {
  detail::SolveRun run = detail::beginSolve(checker, start, goal);
  if (!run.endpointsValid()) return run.finish();
  PlanResult& result = run.result;
  const detail::CountingChecker& counted = run.counted;

  const LatticeSize size = fitLattice(counted.bounds(), options_);
  resolution_used_m_ = size.res;
  if (size.cells > static_cast<double>(options_.max_cells)) {
    throw std::invalid_argument("AStar: max_cells: the lattice over the bounds at resolution_m " +
                                std::to_string(size.res) + " has " + std::to_string(size.cells) +
                                " nodes, more than max_cells " +
                                std::to_string(options_.max_cells));
  }

  const auto t0 = std::chrono::steady_clock::now();
  Lattice lattice(counted, size.res, size.n);
  TerminationPoll poll(termination, &result.stats.iterations);
  const std::int64_t source = attach(lattice, counted, start, poll);
  const std::int64_t target = source < 0 ? -1 : attach(lattice, counted, goal, poll);
  auto fail = [&] {
    result.stats.find_s = detail::secondsSince(t0);
    result.status = PlannerStatus::kTimeout;
    return run.finish();
  };
  if (target < 0) return fail();
  const LatticeSearch found = searchLattice(lattice, counted, source, target, poll, result.stats);
  result.stats.find_s = detail::secondsSince(t0);
  result.stats.nodes_a_found = found.reached;
  result.stats.nodes_a = found.reached;
  if (!found.found) return fail();

  const auto t1 = std::chrono::steady_clock::now();
  std::vector<Vec3> path = latticePath(lattice, found.parent, source, target, start, goal);
  result.stats.waypoints_found = path.size();
  result.stats.cost_found_m = pathCost_m(path);
  TerminationPoll certify_poll(termination);
  detail::recordPath(checker, options_.certify, std::move(path), t1, result, certify_poll);
  return run.finish();
}

}  // namespace rope::planner
