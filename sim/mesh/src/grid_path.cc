#include "rope/sim/mesh/grid_path.h"

#include "rope/sim/core/errors.h"
#include "clearance_grid.h"
#include "triangle_geometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <sstream>
#include <string>

namespace rope::sim {
namespace {

using V3 = Eigen::Vector3d;

std::string str(const V3& p) {
  std::ostringstream s;
  s << p.x() << "," << p.y() << "," << p.z();
  return s.str();
}

double pathLength(const std::vector<V3>& pts) {
  double len = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) len += (pts[i] - pts[i - 1]).norm();
  return len;
}

// The usable cell nearest to p that p can reach by a sweep-free segment, or SIZE_MAX.
std::size_t attach(const MeshWorld& world, const Grid& g, const V3& p, double clearance_m) {
  const V3 f = (p - g.origin) / g.cell;
  std::vector<std::pair<double, std::size_t>> cand;
  for (int dz = -2; dz <= 2; ++dz) {
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) {
        const int x = static_cast<int>(std::round(f.x())) + dx;
        const int y = static_cast<int>(std::round(f.y())) + dy;
        const int z = static_cast<int>(std::round(f.z())) + dz;
        if (x < 0 || y < 0 || z < 0 || x >= g.n[0] || y >= g.n[1] || z >= g.n[2]) continue;
        const std::size_t i = g.index(x, y, z);
        if (g.blocked[i]) continue;
        cand.emplace_back((g.centre(i) - p).squaredNorm(), i);
      }
    }
  }
  std::sort(cand.begin(), cand.end());
  for (const auto& [d2, i] : cand) {
    if (world.sphereSweepFree(p, g.centre(i), clearance_m)) return i;
  }
  return std::numeric_limits<std::size_t>::max();
}

// Cuts each interior corner V (between A and B) by the widest sweep-free chord V1-V2, with V1 on
// VA and V2 on VB at the same distance from V. A polygon wrapped round a curved wall has its
// vertices outside the clearance surface; cutting them brings it closer to the curve. Only the
// new chord needs a check: A-V1 and V2-B lie on segments already sweep-free.
std::vector<V3> cutCorners(const MeshWorld& world, const std::vector<V3>& pts, double clearance_m) {
  if (pts.size() < 3) return pts;
  std::vector<V3> out{pts.front()};
  for (std::size_t k = 1; k + 1 < pts.size(); ++k) {
    const V3& a = out.back();  // the previous kept point (the path so far stays sweep-free)
    const V3& v = pts[k];
    const V3& b = pts[k + 1];
    const double la = (a - v).norm();
    const double lb = (b - v).norm();
    double d = 0.5 * std::min(la, lb);
    bool cut = false;
    for (int tries = 0; tries < 8 && d > 1e-3; ++tries, d *= 0.5) {
      const V3 v1 = v + (a - v) * (d / la);
      const V3 v2 = v + (b - v) * (d / lb);
      if (world.sphereSweepFree(v1, v2, clearance_m)) {
        out.push_back(v1);
        out.push_back(v2);
        cut = true;
        break;
      }
    }
    if (!cut) out.push_back(v);
  }
  out.push_back(pts.back());
  return out;
}

std::vector<V3> densify(const std::vector<V3>& pts, double step_m) {
  std::vector<V3> out{pts.front()};
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const V3 d = pts[i] - pts[i - 1];
    const int k = std::max(1, static_cast<int>(std::ceil(d.norm() / step_m)));
    for (int s = 1; s <= k; ++s) out.push_back(pts[i - 1] + d * (static_cast<double>(s) / k));
  }
  return out;
}

// Throws unless the cell size and the clearance are positive and both ends are in the free space
// with the clearance round them.
void checkEnds(const MeshWorld& world, const V3& start, const V3& goal, double clearance_m,
               double cell_m) {
  if (!std::isfinite(cell_m) || cell_m <= 0.0) {
    throw InputError("", "cell_m", std::to_string(cell_m), "grid cell must be positive");
  }
  if (!std::isfinite(clearance_m) || clearance_m <= 0.0) {
    throw InputError("", "clearance_m", std::to_string(clearance_m), "clearance must be positive");
  }
  for (const auto& [p, name] : {std::pair{start, "start"}, std::pair{goal, "goal"}}) {
    if (!p.allFinite() || !world.inFreeSpace(p)) {
      throw InputError("", name, str(p), "point is not in the free space of the mesh");
    }
    const double c = world.clearance_m(p, clearance_m);
    if (c < clearance_m) {
      throw InputError("", name, str(p),
                       "point is " + std::to_string(c) +
                           " m from the mesh, closer than the clearance " +
                           std::to_string(clearance_m) + " m");
    }
  }
}

constexpr std::uint32_t kNoParent = std::numeric_limits<std::uint32_t>::max();

// A* over the 26-connected usable cells of `g` from cell s to cell t, each step checked lazily
// against the true mesh.
class GridSearch {
 public:
  GridSearch(const MeshWorld& world, const Grid& g, double clearance_m, double cell_m)
      : world_(world),
        g_(g),
        clearance_m_(clearance_m),
        cost_(g.blocked.size(), std::numeric_limits<float>::infinity()),
        parent_(g.blocked.size(), kNoParent),
        closed_(g.blocked.size(), 0),
        dead_(g.blocked.size(), 0) {
    int k = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          nb_[k] = {dx, dy, dz};
          step_[k] = cell_m * std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
          ++k;
        }
  }

  // Searches; true when t was reached. Counts the cells it expanded in `expanded`.
  bool run(std::size_t s, std::size_t t, std::size_t& expanded) {
    using Item = std::pair<double, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    const V3 tc = g_.centre(t);
    auto h = [&](std::size_t i) { return (g_.centre(i) - tc).norm(); };
    cost_[s] = 0.0F;
    open.emplace(h(s), s);
    while (!open.empty()) {
      const auto [f, i] = open.top();
      open.pop();
      if (closed_[i]) continue;
      closed_[i] = 1;
      ++expanded;
      const auto x = static_cast<int>(i % g_.n[0]);
      const auto y = static_cast<int>((i / g_.n[0]) % g_.n[1]);
      const auto z = static_cast<int>(i / (static_cast<std::size_t>(g_.n[0]) * g_.n[1]));
      // Lazy edge check: the step from the parent must be sweep-free on the true mesh (both cell
      // centres have the clearance, the segment between them need not).
      if (i != s && !world_.sphereSweepFree(g_.centre(parent_[i]), g_.centre(i), clearance_m_) &&
          !reparent(i, x, y, z)) {
        dead_[i] = 1;
        continue;
      }
      if (i == t) break;
      for (int k = 0; k < 26; ++k) {
        const std::size_t j = neighbour(x, y, z, k);
        if (j == kOutside || g_.blocked[j] || closed_[j]) continue;
        const double c = cost_[i] + step_[k];
        if (c < cost_[j]) {
          cost_[j] = static_cast<float>(c);
          parent_[j] = static_cast<std::uint32_t>(i);
          open.emplace(c + h(j), j);
        }
      }
    }
    return closed_[t] && !dead_[t];
  }

  [[nodiscard]] std::size_t parent(std::size_t i) const { return parent_[i]; }

 private:
  static constexpr std::size_t kOutside = std::numeric_limits<std::size_t>::max();

  std::size_t neighbour(int x, int y, int z, int k) const {
    const int xx = x + nb_[k][0];
    const int yy = y + nb_[k][1];
    const int zz = z + nb_[k][2];
    if (xx < 0 || yy < 0 || zz < 0 || xx >= g_.n[0] || yy >= g_.n[1] || zz >= g_.n[2])
      return kOutside;
    return g_.index(xx, yy, zz);
  }

  // Cell i's step from its parent is not sweep-free: takes the best closed neighbour that
  // reaches it sweep-free instead. False when there is none (the cell is dropped).
  bool reparent(std::size_t i, int x, int y, int z) {
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t best_parent = kNoParent;
    for (int k = 0; k < 26; ++k) {
      const std::size_t j = neighbour(x, y, z, k);
      if (j == kOutside) continue;
      if (!closed_[j] || dead_[j] || j == parent_[i]) continue;
      const double c = cost_[j] + step_[k];
      if (c < best && world_.sphereSweepFree(g_.centre(j), g_.centre(i), clearance_m_)) {
        best = c;
        best_parent = static_cast<std::uint32_t>(j);
      }
    }
    if (best_parent == kNoParent) return false;
    parent_[i] = best_parent;
    cost_[i] = static_cast<float>(best);
    return true;
  }

  const MeshWorld& world_;
  const Grid& g_;
  double clearance_m_;
  std::vector<float> cost_;
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint8_t> closed_;
  std::vector<std::uint8_t> dead_;  // closed, but no sweep-free step reaches it
  std::array<std::array<int, 3>, 26> nb_{};
  std::array<double, 26> step_{};
};

// Pulls the path taut; every kept segment is sweep-free on the true mesh. Each round densifies
// the path (finer and finer) and shortcuts it again; a round never lengthens the path. Then
// rounds off the corners against curved clearance surfaces, re-pulling after each pass.
std::vector<V3> tighten(const MeshWorld& world, const std::vector<V3>& pts, double clearance_m,
                        double cell_m, double& best_len) {
  std::vector<V3> best = pullTaut(world, pts, clearance_m);
  best_len = pathLength(best);
  double spacing = cell_m / 2.0;
  for (int round = 0; round < 12; ++round) {
    std::vector<V3> next = pullTaut(world, densify(best, spacing), clearance_m);
    const double len = pathLength(next);
    const bool improved = len < best_len - 1e-4;
    if (len < best_len) {
      best = std::move(next);
      best_len = len;
    }
    if (!improved) {
      if (spacing < 0.02) break;
      spacing /= 2.0;
    }
  }
  for (int pass = 0; pass < 8; ++pass) {
    std::vector<V3> next = pullTaut(world, cutCorners(world, best, clearance_m), clearance_m);
    const double len = pathLength(next);
    if (len >= best_len - 1e-5) break;
    best = std::move(next);
    best_len = len;
  }
  return best;
}

}  // namespace

GridPath shortestPath(const MeshWorld& world, const V3& start, const V3& goal, double clearance_m,
                      double cell_m) {
  checkEnds(world, start, goal, clearance_m, cell_m);
  GridPath result;
  if (world.sphereSweepFree(start, goal, clearance_m)) {
    result.found = true;
    result.points = {start, goal};
    result.length_m = result.grid_length_m = (goal - start).norm();
    return result;
  }
  const Grid g = rasterise(world, clearance_m, cell_m);
  result.free_cells = static_cast<std::size_t>(std::count(g.blocked.begin(), g.blocked.end(), 0));
  const std::size_t s = attach(world, g, start, clearance_m);
  const std::size_t t = attach(world, g, goal, clearance_m);
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  if (s == kNone || t == kNone) return result;
  GridSearch search(world, g, clearance_m, cell_m);
  if (!search.run(s, t, result.expanded_cells)) return result;

  std::vector<V3> pts{goal};
  for (std::size_t i = t;; i = search.parent(i)) {
    pts.push_back(g.centre(i));
    if (i == s) break;
  }
  pts.push_back(start);
  std::reverse(pts.begin(), pts.end());
  result.grid_length_m = pathLength(pts);
  double best_len = 0.0;
  result.points = tighten(world, pts, clearance_m, cell_m, best_len);
  result.found = true;
  result.length_m = best_len;
  return result;
}

double shortestPathLength(const MeshWorld& world, const V3& start, const V3& goal,
                          double clearance_m, double cell_m, std::vector<V3>* path) {
  GridPath r = shortestPath(world, start, goal, clearance_m, cell_m);
  if (path != nullptr) *path = r.points;
  return r.found ? r.length_m : std::numeric_limits<double>::infinity();
}

}  // namespace rope::sim
