#include "rope/sim/scenario/scenario_proposal.h"

#include "clearance_grid.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/scenario/scenario_check.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <sstream>
#include <string>
#include <utility>

namespace rope::sim {
namespace {

using V3 = Eigen::Vector3d;
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void requirePositive(double v, const char* field) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw InputError("", std::string("proposal.") + field, num(v),
                     "must be a positive finite number");
  }
}

struct Neighbours {
  std::array<std::array<int, 3>, 26> offset{};
  std::array<double, 26> length{};
  explicit Neighbours(double cell) {
    int k = 0;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          offset[k] = {dx, dy, dz};
          length[k] = cell * std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
          ++k;
        }
      }
    }
  }
};

// Calls f(j, step length) for every usable 26-neighbour j of cell i.
template <class F>
void forNeighbours(const Grid& g, const Neighbours& nb, std::size_t i, F&& f) {
  const auto c = g.coords(i);
  for (int k = 0; k < 26; ++k) {
    const int x = c[0] + nb.offset[k][0];
    const int y = c[1] + nb.offset[k][1];
    const int z = c[2] + nb.offset[k][2];
    if (x < 0 || y < 0 || z < 0 || x >= g.n[0] || y >= g.n[1] || z >= g.n[2]) continue;
    const std::size_t j = g.index(x, y, z);
    if (!g.blocked[j]) f(j, nb.length[k]);
  }
}

// Labels the 26-connected groups of usable cells in scan order; returns each group's size.
std::vector<std::size_t> label(const Grid& g, const Neighbours& nb,
                               std::vector<std::uint32_t>& id) {
  id.assign(g.size(), kNone);
  std::vector<std::size_t> sizes;
  std::vector<std::size_t> stack;
  for (std::size_t s = 0; s < g.size(); ++s) {
    if (g.blocked[s] || id[s] != kNone) continue;
    const auto c = static_cast<std::uint32_t>(sizes.size());
    std::size_t count = 0;
    id[s] = c;
    stack.push_back(s);
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      ++count;
      forNeighbours(g, nb, i, [&](std::size_t j, double) {
        if (id[j] == kNone) {
          id[j] = c;
          stack.push_back(j);
        }
      });
    }
    sizes.push_back(count);
  }
  return sizes;
}

// Dijkstra over usable cells from `source`; returns the farthest cell reached (lowest index on
// ties) and fills dist and parent.
std::size_t farthest(const Grid& g, const Neighbours& nb, std::size_t source,
                     std::vector<double>& dist, std::vector<std::uint32_t>& parent) {
  dist.assign(g.size(), std::numeric_limits<double>::infinity());
  parent.assign(g.size(), kNone);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[source] = 0.0;
  open.emplace(0.0, source);
  std::size_t best = source;
  double best_d = 0.0;
  while (!open.empty()) {
    // Plain names, not a structured binding: the lambda below captures them (clang 14).
    const double d = open.top().first;
    const std::size_t i = open.top().second;
    open.pop();
    if (d > dist[i]) continue;
    if (d > best_d || (d == best_d && i < best)) {
      best_d = d;
      best = i;
    }
    forNeighbours(g, nb, i, [&](std::size_t j, double step) {
      const double dj = d + step;
      if (dj < dist[j]) {
        dist[j] = dj;
        parent[j] = static_cast<std::uint32_t>(i);
        open.emplace(dj, j);
      }
    });
  }
  return best;
}

// The grid cell: options.cell_m, coarsened until the grid fits options.max_cells.
double fittingCell(const MeshWorld& world, const ProposalOptions& options, MissionProposal& out) {
  const V3 size = world.freeRegion().sizes();
  double cell = options.cell_m;
  auto cellsAt = [&](double h) {
    double n = 1.0;
    for (int k = 0; k < 3; ++k) n *= std::max(1.0, std::ceil(size[k] / h));
    return n;
  };
  while (cellsAt(cell) > static_cast<double>(options.max_cells)) cell *= 1.25;
  if (cell > options.cell_m) {
    out.warnings.push_back("the grid was coarsened from " + num(options.cell_m) + " m to " +
                           num(cell) + " m cells to fit " + std::to_string(options.max_cells) +
                           " cells; narrow drifts may be missed");
  }
  return cell;
}

// Throws when no component is left: the reason depends on whether any cell kept the clearance.
void requireComponents(const std::vector<std::size_t>& sizes, std::size_t clear_cells, double keep,
                       double cell) {
  if (sizes.empty() && clear_cells > 0) {
    throw InputError("", "mesh", "",
                     "none of the " + std::to_string(clear_cells) + " grid cells that keep " +
                         num(keep) +
                         " m from the mesh lies in the mesh's free space: the mesh "
                         "may model solid rock bodies in open space (mesh_options.encloses: "
                         "rock), face the rock (mesh_options.flip_winding: auto) or leak "
                         "through openings no region closes; see rope_mesh inspect");
  }
  if (sizes.empty()) {
    throw InputError("", "mesh", "",
                     "no grid cell keeps " + num(keep) +
                         " m from the mesh: the mine is narrower "
                         "than the UAV's clearance, or the grid (" +
                         num(cell) + " m) is too coarse");
  }
}

// The largest components, each sampled evenly (by rank in scan order) for free space: the first
// that lies mostly in it. `first_cell` gets each candidate's first cell in scan order.
std::uint32_t chooseComponent(const Grid& g, const std::vector<std::uint32_t>& id,
                              const std::vector<std::size_t>& sizes, const ProposalOptions& options,
                              const std::function<bool(const V3&)>& inside, MissionProposal& out,
                              std::vector<std::size_t>& first_cell) {
  std::vector<std::uint32_t> order(sizes.size());
  for (std::uint32_t c = 0; c < order.size(); ++c) order[c] = c;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return sizes[a] > sizes[b]; });
  constexpr std::size_t kCandidates = 8;
  const std::size_t candidates = std::min(kCandidates, order.size());
  std::vector<std::size_t> rank(sizes.size(), 0);
  std::vector<int> sampled(sizes.size(), 0);
  std::vector<int> free_votes(sizes.size(), 0);
  first_cell.assign(sizes.size(), 0);
  std::vector<char> is_candidate(sizes.size(), 0);
  for (std::size_t k = 0; k < candidates; ++k) is_candidate[order[k]] = 1;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g.blocked[i]) continue;
    const std::uint32_t c = id[i];
    if (!is_candidate[c]) continue;
    if (rank[c] == 0) first_cell[c] = i;
    const std::size_t stride =
        std::max<std::size_t>(1, sizes[c] / static_cast<std::size_t>(options.free_samples));
    if (rank[c] % stride == 0 && sampled[c] < options.free_samples) {
      ++sampled[c];
      if (inside(g.centre(i))) ++free_votes[c];
    }
    ++rank[c];
  }
  std::uint32_t chosen = kNone;
  for (std::size_t k = 0; k < candidates; ++k) {
    const std::uint32_t c = order[k];
    const double fraction = static_cast<double>(free_votes[c]) / std::max(1, sampled[c]);
    if (fraction >= 0.5) {
      chosen = c;
      out.free_fraction = fraction;
      break;
    }
  }
  if (chosen == kNone) {
    throw InputError("", "mesh", "",
                     "none of the " + std::to_string(candidates) +
                         " largest open regions lies in "
                         "the mesh's free space: the mesh may model solid rock bodies in open "
                         "space (mesh_options.encloses: rock) or leak through openings (a region); "
                         "see rope_mesh inspect");
  }
  if (out.free_fraction < 0.9) {
    out.warnings.push_back(
        "only " + num(100.0 * out.free_fraction) +
        "% of the chosen region lies in free space: "
        "it leaks out of the mine through an opening; close the mine with a region");
  }
  return chosen;
}

// Double sweep: the farthest cell from any cell of the component, then the farthest from it; the
// chain between them, pulled taut, is the route, home at its higher end.
void routeThrough(const MeshWorld& world, const Grid& g, const Neighbours& nb, std::size_t from,
                  const ProposalOptions& options, double cell, MissionProposal& out) {
  std::vector<double> dist;
  std::vector<std::uint32_t> parent;
  const std::size_t a = farthest(g, nb, from, dist, parent);
  const std::size_t b = farthest(g, nb, a, dist, parent);
  out.grid_path_m = dist[b];
  std::vector<V3> chain;  // b -> a
  for (std::size_t i = b; i != kNone && chain.size() <= g.size(); i = parent[i]) {
    chain.push_back(g.centre(i));
    if (i == a) break;
  }
  // The chain runs from b to a; home is the higher end.
  if (g.centre(a).z() > g.centre(b).z()) std::reverse(chain.begin(), chain.end());

  std::vector<V3> route =
      chain.size() > 1
          ? pullTaut(world, chain, options.clearance_m + 0.5 * options.extra_clearance_m)
          : chain;
  out.home = route.front();
  out.mission_end = route.back();
  out.route.assign(route.begin() + 1, route.end() - (route.size() > 1 ? 1 : 0));
  for (std::size_t i = 1; i < route.size(); ++i)
    out.route_length_m += (route[i] - route[i - 1]).norm();
  if (route.size() < 2 || (out.home - out.mission_end).norm() < 2.0 * cell) {
    out.warnings.push_back("the free region is tiny: home and mission_end are " +
                           num((out.home - out.mission_end).norm()) + " m apart");
  }
}

}  // namespace

void ProposalOptions::validate() const {
  requirePositive(clearance_m, "clearance_m");
  if (!std::isfinite(extra_clearance_m) || extra_clearance_m < 0.0) {
    throw InputError("", "proposal.extra_clearance_m", num(extra_clearance_m), "must be >= 0");
  }
  requirePositive(cell_m, "cell_m");
  if (!std::isfinite(map_resolution_m) || map_resolution_m < 0.0) {
    throw InputError("", "proposal.map_resolution_m", num(map_resolution_m), "must be >= 0");
  }
  if (max_cells < 1000) {
    throw InputError("", "proposal.max_cells", std::to_string(max_cells), "must be >= 1000");
  }
  if (free_samples < 1) {
    throw InputError("", "proposal.free_samples", std::to_string(free_samples), "must be >= 1");
  }
}
MissionProposal proposeMission(const MeshWorld& world, const ProposalOptions& options,
                               const std::function<bool(const V3&)>& inside_in) {
  options.validate();
  const std::function<bool(const V3&)> inside =
      inside_in ? inside_in : [&world](const V3& p) { return world.inFreeSpace(p); };
  MissionProposal out;
  // The points must be free in the UAV's map too: the clearance the scenario check asks of them.
  const double keep = (options.map_resolution_m > 0.0
                           ? mapPointClearance_m(options.clearance_m, options.map_resolution_m)
                           : options.clearance_m) +
                      options.extra_clearance_m;

  const double cell = fittingCell(world, options, out);
  out.cell_m = cell;
  Grid g = rasterise(world, keep, cell, options.max_cells);
  const auto clear_cells =
      static_cast<std::size_t>(std::count(g.blocked.begin(), g.blocked.end(), std::uint8_t{0}));
  // Only cells in the free space: every point and leg proposed is one the check accepts.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, g.size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        if (!g.blocked[i] && !inside(g.centre(i))) g.blocked[i] = 1;
                      }
                    });
  const Neighbours nb(cell);
  std::vector<std::uint32_t> id;
  const std::vector<std::size_t> sizes = label(g, nb, id);
  out.components = sizes.size();
  requireComponents(sizes, clear_cells, keep, cell);
  std::vector<std::size_t> first_cell;
  const std::uint32_t chosen = chooseComponent(g, id, sizes, options, inside, out, first_cell);
  out.component_cells = sizes[chosen];
  out.component_volume_m3 = static_cast<double>(sizes[chosen]) * cell * cell * cell;
  routeThrough(world, g, nb, first_cell[chosen], options, cell, out);
  return out;
}

}  // namespace rope::sim
