#include "free_space_grid.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

namespace rope::sim::detail {
namespace {

using V3 = Eigen::Vector3d;

// Whether the triangle abc meets the axis-aligned box of the given centre and half sizes: the
// separating-axis test of Akenine-Moller (JGT 2001): the triangle's plane first (the test that
// rules out most boxes), then the box's three axes and the nine cross products of edges and axes.
bool triangleMeetsBox(const V3& centre, const V3& half, V3 a, V3 b, V3 c) {
  a -= centre;
  b -= centre;
  c -= centre;
  const V3 e[3] = {b - a, c - b, a - c};
  const V3 n = e[0].cross(e[1]);
  if (std::abs(n.dot(a)) > half.cwiseProduct(n.cwiseAbs()).sum()) return false;
  for (int k = 0; k < 3; ++k) {
    if (std::min({a[k], b[k], c[k]}) > half[k] || std::max({a[k], b[k], c[k]}) < -half[k]) {
      return false;
    }
  }
  const V3 v[3] = {a, b, c};
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      // axis = unit_k x e_i
      V3 axis = V3::Zero();
      axis[(k + 1) % 3] = -e[i][(k + 2) % 3];
      axis[(k + 2) % 3] = e[i][(k + 1) % 3];
      const double p0 = axis.dot(v[0]);
      const double p1 = axis.dot(v[1]);
      const double p2 = axis.dot(v[2]);
      const double r = half.cwiseProduct(axis.cwiseAbs()).sum();
      if (std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r) return false;
    }
  }
  return true;
}

constexpr std::uint64_t kWhole = std::uint64_t{1} << 63;
// Cell values while the grid is built: not yet reached, and reached by the flood under way.
constexpr std::uint8_t kUnset = 0xFE;
constexpr std::uint8_t kReached = 0xFD;

std::uint64_t packVoxel(long x, long y, long z) {
  return static_cast<std::uint64_t>(x) | (static_cast<std::uint64_t>(y) << 21) |
         (static_cast<std::uint64_t>(z) << 42);
}

// A triangle's vote for the component its front (side +1) or back (-1) looks into.
struct Probe {
  std::uint64_t key;  // packVoxel of a voxel in a mixed block, or kWhole | block index
  float area;
  std::int8_t side;
  bool operator<(const Probe& o) const { return key < o.key; }
};

}  // namespace

// The construction's state and steps (FreeSpaceGrid's file comment says what they compute).
struct FreeSpaceGrid::Builder {
  FreeSpaceGrid& g;
  const TriangleMesh& mesh;
  const FastWindingNumber& winding;
  const Options& options;
  V3 lo;
  double band = 0.0;
  std::vector<Probe> probes;
  std::vector<std::uint8_t> block_probed;                  // a probe lies in the (uniform) block
  std::vector<std::array<std::uint64_t, 8>> voxel_probed;  // per mixed block, per voxel

  struct Component {
    std::size_t voxels = 0;
    double front = 0.0;  // triangle area facing into it
    double back = 0.0;   // triangle area turning its back on it
    std::vector<V3> samples;
  };

  void corners(std::size_t i, V3& a, V3& b, V3& c) const {
    const auto& t = mesh.triangles[i];
    a = mesh.vertices[t[0]].cast<double>();
    b = mesh.vertices[t[1]].cast<double>();
    c = mesh.vertices[t[2]].cast<double>();
  }
  // The cells of size `cell` along axis k that the triangle's box, grown by the band, meets.
  bool range(const V3& a, const V3& b, const V3& c, double cell, const std::array<long, 3>& n,
             std::array<long, 3>& first, std::array<long, 3>& last) const {
    for (int k = 0; k < 3; ++k) {
      const double mn = std::min({a[k], b[k], c[k]}) - band - lo[k];
      const double mx = std::max({a[k], b[k], c[k]}) + band - lo[k];
      first[k] = std::max(0L, static_cast<long>(std::floor(mn / cell - 1e-6)));
      last[k] = std::min(n[k] - 1, static_cast<long>(std::floor(mx / cell + 1e-6)));
      if (first[k] > last[k]) return false;
    }
    return true;
  }
  std::uint8_t& cell(long x, long y, long z) {
    const std::size_t bi = g.blockIndex(x / kB, y / kB, z / kB);
    const std::int32_t mi = g.block_mixed_[bi];
    if (mi < 0) return g.block_state_[bi];
    return g.mixed_[static_cast<std::size_t>(mi)][local(x, y, z)];
  }
  static int local(long x, long y, long z) {
    return static_cast<int>(((z % kB) * kB + (y % kB)) * kB + (x % kB));
  }

  void chooseResolution();
  void markSurface();
  void markMixedBlocks();
  void markSurfaceVoxels();
  void placeProbes();
  void classify();
  // Moves every node reachable from (x0, y0, z0) through cells of value `from` to value `to`;
  // on_node(node key, voxels, centre) for each.
  template <class OnNode>
  void flood(long x0, long y0, long z0, std::uint8_t from, std::uint8_t to, const OnNode& on_node);
  void floodVisit(long x, long y, long z, std::uint8_t from, std::uint8_t to);
  void floodAcrossFaces(const long (&at)[3], const long (&base)[3], std::uint8_t from,
                        std::uint8_t to);
  void classifyComponent(long x0, long y0, long z0);
  void addProbedArea(std::uint64_t key, Component& comp) const;
  Cell judgeComponent(const Component& comp);
  std::vector<std::uint64_t> flood_stack;  // flood()'s nodes to expand
  void freeDistances();
};

void FreeSpaceGrid::Builder::chooseResolution() {
  // The finest resolution whose blocks fit the cap and whose estimated memory fits the budget
  // (a surface of area A crosses about 2 A / b^2 blocks of edge b).
  double area = 0.0;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    V3 a, b, c;
    corners(i, a, b, c);
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  const V3 size = g.box_.sizes().cwiseMax(V3::Constant(1e-9));
  auto blocksAt = [&](double h) {
    double n = 1.0;
    for (int k = 0; k < 3; ++k) n *= std::ceil(std::ceil(size[k] / h) / kB);
    return n;
  };
  auto bytesAt = [&](double h) {
    const double bh = kB * h;
    const double blocks = blocksAt(h);
    const double mixed = std::min(blocks, 2.0 * area / (bh * bh));
    return blocks * 8.0 + mixed * (kBV + 64.0 + 32.0);
  };
  // Voxel coordinates are packed in 21 bits each (packVoxel).
  constexpr double kMaxVoxelsPerAxis = double((1 << 21) - 1);
  auto fitsAxes = [&](double h) { return (size / h).maxCoeff() <= kMaxVoxelsPerAxis; };
  g.h_ = options.resolution_m;
  while (blocksAt(g.h_) > static_cast<double>(options.max_blocks) ||
         bytesAt(g.h_) > static_cast<double>(options.max_bytes) || !fitsAxes(g.h_)) {
    g.h_ *= 1.25;
  }
  band = options.band_voxels * g.h_;
  g.band_rings_ = 2 + static_cast<int>(std::ceil(2.0 * options.band_voxels));
  for (int k = 0; k < 3; ++k) {
    g.nv_[k] = std::max(1L, static_cast<long>(std::ceil(size[k] / g.h_)));
    g.nb_[k] = (g.nv_[k] + kB - 1) / kB;
  }
}

// Blocks first (the triangle against each block of its box), then voxels in those blocks.
void FreeSpaceGrid::Builder::markSurface() {
  const std::size_t blocks = static_cast<std::size_t>(g.nb_[0] * g.nb_[1] * g.nb_[2]);
  g.block_state_.assign(blocks, kUnset);
  g.block_mixed_.assign(blocks, -1);
  markMixedBlocks();
  g.mixed_.reserve(
      static_cast<std::size_t>(std::count(g.block_state_.begin(), g.block_state_.end(), kMixed)));
  for (std::size_t bi = 0; bi < blocks; ++bi) {
    if (g.block_state_[bi] != kMixed) continue;
    g.block_mixed_[bi] = static_cast<std::int32_t>(g.mixed_.size());
    g.mixed_.emplace_back();
    g.mixed_.back().fill(kUnset);
  }
  markSurfaceVoxels();
}

// The blocks that a triangle's band meets are mixed.
void FreeSpaceGrid::Builder::markMixedBlocks() {
  const double bh = kB * g.h_;
  const std::size_t n = mesh.triangles.size();
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, 64), [&](const tbb::blocked_range<std::size_t>& r) {
        const V3 half = V3::Constant(0.5 * bh * (1.0 + 1e-6) + band);
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          V3 a, b, c;
          corners(i, a, b, c);
          std::array<long, 3> f{}, l{};
          if (!range(a, b, c, bh, g.nb_, f, l)) continue;
          for (long z = f[2]; z <= l[2]; ++z) {
            for (long y = f[1]; y <= l[1]; ++y) {
              for (long x = f[0]; x <= l[0]; ++x) {
                std::atomic_ref<std::uint8_t> state(g.block_state_[g.blockIndex(x, y, z)]);
                if (state.load(std::memory_order_relaxed) == kMixed) continue;
                if (triangleMeetsBox(lo + bh * V3(x + 0.5, y + 0.5, z + 0.5), half, a, b, c)) {
                  state.store(kMixed, std::memory_order_relaxed);
                }
              }
            }
          }
        }
      });
}

// In the mixed blocks, the voxels that a triangle's band meets are surface.
void FreeSpaceGrid::Builder::markSurfaceVoxels() {
  const double h = g.h_;
  const double bh = kB * h;
  const std::size_t n = mesh.triangles.size();
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, 16), [&](const tbb::blocked_range<std::size_t>& r) {
        const V3 half = V3::Constant(0.5 * h * (1.0 + 1e-6) + band);
        const V3 block_half = V3::Constant(0.5 * bh * (1.0 + 1e-6) + band);
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          V3 a, b, c;
          corners(i, a, b, c);
          std::array<long, 3> fb{}, lb{}, fv{}, lv{};
          if (!range(a, b, c, bh, g.nb_, fb, lb) || !range(a, b, c, h, g.nv_, fv, lv)) continue;
          const V3 n = (b - a).cross(c - a);
          int k = 0;
          n.cwiseAbs().maxCoeff(&k);
          if (!(std::abs(n[k]) > 0.0)) continue;  // degenerate: no area, no voxel
          const double plane_d = n.dot(a);
          const double reach = half.cwiseProduct(n.cwiseAbs()).sum() * (1.0 + 1e-9);
          for (long bz = fb[2]; bz <= lb[2]; ++bz) {
            for (long by = fb[1]; by <= lb[1]; ++by) {
              for (long bx = fb[0]; bx <= lb[0]; ++bx) {
                const std::int32_t mi = g.block_mixed_[g.blockIndex(bx, by, bz)];
                if (mi < 0) continue;
                if (!triangleMeetsBox(lo + bh * V3(bx + 0.5, by + 0.5, bz + 0.5), block_half, a, b,
                                      c)) {
                  continue;
                }
                auto& cells = g.mixed_[static_cast<std::size_t>(mi)];
                // Columns along the normal's largest axis k: only the voxels whose box the plane
                // can meet, |n . (centre - a)| <= half . |n|, are tested in full.
                const long bb[3] = {bx, by, bz};
                std::array<long, 3> from{}, to{};
                for (int j = 0; j < 3; ++j) {
                  from[j] = std::max(fv[j], bb[j] * kB);
                  to[j] = std::min(lv[j], bb[j] * kB + kB - 1);
                }
                const int ua = (k + 1) % 3, va = (k + 2) % 3;
                std::array<long, 3> q{};
                for (q[ua] = from[ua]; q[ua] <= to[ua]; ++q[ua]) {
                  for (q[va] = from[va]; q[va] <= to[va]; ++q[va]) {
                    // n_k (lo_k + h (q_k + 1/2)) in [d - r - rest, d + r - rest]
                    const double rest =
                        n[ua] * (lo[ua] + h * (q[ua] + 0.5)) + n[va] * (lo[va] + h * (q[va] + 0.5));
                    const double t0 = (plane_d - reach - rest) / n[k];
                    const double t1 = (plane_d + reach - rest) / n[k];
                    const long k0 = std::max(
                        from[k],
                        static_cast<long>(std::floor((std::min(t0, t1) - lo[k]) / h - 0.5 - 1e-6)));
                    const long k1 = std::min(
                        to[k],
                        static_cast<long>(std::ceil((std::max(t0, t1) - lo[k]) / h - 0.5 + 1e-6)));
                    for (q[k] = k0; q[k] <= k1; ++q[k]) {
                      std::atomic_ref<std::uint8_t> cell(cells[local(q[0], q[1], q[2])]);
                      constexpr auto kSurface = static_cast<std::uint8_t>(Cell::kSurface);
                      if (cell.load(std::memory_order_relaxed) == kSurface) continue;
                      if (triangleMeetsBox(lo + h * V3(q[0] + 0.5, q[1] + 0.5, q[2] + 0.5), half, a,
                                           b, c)) {
                        cell.store(kSurface, std::memory_order_relaxed);
                      }
                    }
                  }
                }
              }
            }
          }
        }
      });
}

void FreeSpaceGrid::Builder::placeProbes() {
  // Each triangle, from its centroid, probes the first voxel off the surface band in front of it
  // and behind it. Very large meshes probe every k-th triangle (each vote weighs its area).
  constexpr std::size_t kMaxProbed = 4'000'000;
  const std::size_t n = mesh.triangles.size();
  const std::size_t stride = std::max<std::size_t>(1, (n + kMaxProbed - 1) / kMaxProbed);
  const double h = g.h_;
  for (std::size_t i = 0; i < n; i += stride) {
    V3 a, b, c;
    corners(i, a, b, c);
    V3 nrm = (b - a).cross(c - a);
    const double twice = nrm.norm();
    if (!(twice > 0.0)) continue;
    nrm /= twice;
    const V3 centroid = (a + b + c) / 3.0;
    for (int side = 1; side >= -1; side -= 2) {
      const int max_steps = 4 + static_cast<int>(std::ceil(band / h));
      for (int k = 1; k <= max_steps; ++k) {
        const V3 q = (centroid + side * k * h * nrm - lo) / h;
        const long x = static_cast<long>(std::floor(q.x()));
        const long y = static_cast<long>(std::floor(q.y()));
        const long z = static_cast<long>(std::floor(q.z()));
        if (!q.allFinite() || x < 0 || y < 0 || z < 0 || x >= g.nv_[0] || y >= g.nv_[1] ||
            z >= g.nv_[2]) {
          break;
        }
        const std::size_t bi = g.blockIndex(x / kB, y / kB, z / kB);
        const std::int32_t mi = g.block_mixed_[bi];
        if (mi >= 0 && g.mixed_[static_cast<std::size_t>(mi)][local(x, y, z)] ==
                           static_cast<std::uint8_t>(Cell::kSurface)) {
          continue;
        }
        probes.push_back({mi < 0 ? (kWhole | bi) : packVoxel(x, y, z),
                          static_cast<float>(0.5 * twice * static_cast<double>(stride)),
                          static_cast<std::int8_t>(side)});
        break;
      }
    }
  }
  std::stable_sort(probes.begin(), probes.end());
  block_probed.assign(g.block_state_.size(), 0);
  voxel_probed.assign(g.mixed_.size(), {});
  for (const Probe& p : probes) {
    if (p.key & kWhole) {
      block_probed[p.key & ~kWhole] = 1;
      continue;
    }
    const long x = static_cast<long>(p.key & 0x1FFFFF);
    const long y = static_cast<long>((p.key >> 21) & 0x1FFFFF);
    const long z = static_cast<long>((p.key >> 42) & 0x1FFFFF);
    const auto mi = static_cast<std::size_t>(g.block_mixed_[g.blockIndex(x / kB, y / kB, z / kB)]);
    const int l = local(x, y, z);
    voxel_probed[mi][static_cast<std::size_t>(l / 64)] |= std::uint64_t{1} << (l % 64);
  }
}

void FreeSpaceGrid::Builder::floodVisit(long x, long y, long z, std::uint8_t from,
                                        std::uint8_t to) {
  if (x < 0 || y < 0 || z < 0 || x >= g.nv_[0] || y >= g.nv_[1] || z >= g.nv_[2]) return;
  const std::size_t bi = g.blockIndex(x / kB, y / kB, z / kB);
  const std::int32_t mi = g.block_mixed_[bi];
  std::uint8_t& c =
      mi < 0 ? g.block_state_[bi] : g.mixed_[static_cast<std::size_t>(mi)][local(x, y, z)];
  if (c != from) return;
  c = to;
  flood_stack.push_back(mi < 0 ? (kWhole | bi) : packVoxel(x, y, z));
}

// The six faces of the whole block at block key `at` (first voxel `base`): a neighbour block the
// surface misses takes one visit, a mixed one a visit of each voxel just across the face.
void FreeSpaceGrid::Builder::floodAcrossFaces(const long (&at)[3], const long (&base)[3],
                                              std::uint8_t from, std::uint8_t to) {
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = -1; side <= 1; side += 2) {
      long nbc[3] = {at[0], at[1], at[2]};
      nbc[axis] += side;
      if (nbc[axis] < 0 || nbc[axis] >= g.nb_[axis]) continue;
      const long across = side < 0 ? base[axis] - 1 : base[axis] + kB;
      long q[3] = {base[0], base[1], base[2]};
      q[axis] = across;
      if (g.block_mixed_[g.blockIndex(nbc[0], nbc[1], nbc[2])] < 0) {
        floodVisit(q[0], q[1], q[2], from, to);
        continue;
      }
      const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
      for (long u = 0; u < kB; ++u) {
        for (long w = 0; w < kB; ++w) {
          q[ua] = base[ua] + u;
          q[va] = base[va] + w;
          floodVisit(q[0], q[1], q[2], from, to);
        }
      }
    }
  }
}

template <class OnNode>
void FreeSpaceGrid::Builder::flood(long x0, long y0, long z0, std::uint8_t from, std::uint8_t to,
                                   const OnNode& on_node) {
  const double h = g.h_;
  const double bh = kB * h;
  flood_stack.clear();
  floodVisit(x0, y0, z0, from, to);
  while (!flood_stack.empty()) {
    const std::uint64_t node = flood_stack.back();
    flood_stack.pop_back();
    if (node & kWhole) {
      const std::size_t bi = node & ~kWhole;
      const long bx = static_cast<long>(bi % static_cast<std::size_t>(g.nb_[0]));
      const long by = static_cast<long>((bi / static_cast<std::size_t>(g.nb_[0])) %
                                        static_cast<std::size_t>(g.nb_[1]));
      const long bz = static_cast<long>(bi / static_cast<std::size_t>(g.nb_[0] * g.nb_[1]));
      const long base[3] = {bx * kB, by * kB, bz * kB};
      // Voxels of a block at the grid's far end may lie past it: count the ones inside.
      std::size_t voxels = 1;
      for (int k = 0; k < 3; ++k) {
        voxels *= static_cast<std::size_t>(std::min<long>(kB, g.nv_[k] - base[k]));
      }
      on_node(node, voxels, V3(lo + bh * V3(bx + 0.5, by + 0.5, bz + 0.5)));
      const long at[3] = {bx, by, bz};
      floodAcrossFaces(at, base, from, to);
    } else {
      const long x = static_cast<long>(node & 0x1FFFFF);
      const long y = static_cast<long>((node >> 21) & 0x1FFFFF);
      const long z = static_cast<long>((node >> 42) & 0x1FFFFF);
      on_node(node, 1, V3(lo + h * V3(x + 0.5, y + 0.5, z + 0.5)));
      floodVisit(x - 1, y, z, from, to);
      floodVisit(x + 1, y, z, from, to);
      floodVisit(x, y - 1, z, from, to);
      floodVisit(x, y + 1, z, from, to);
      floodVisit(x, y, z - 1, from, to);
      floodVisit(x, y, z + 1, from, to);
    }
  }
}

// Pockets smaller than a UAV could ever fill, sealed off inside the surface band, count as
// free, so that a beam passing one before it meets the wall is not cut. A component is called
// free or rock only when the surfaces round it nearly all face one way: a cavity open to the
// rock through an opening sees fronts and backs both, and goes to the winding number, as does
// one bounded by a mesh too noisy to say.
constexpr std::size_t kPocketVoxels = 64;
constexpr double kOneSided = 0.02;
constexpr std::size_t kSamples = 16;

// The probes' facing areas at node `key` of a component, added to its front and back.
void FreeSpaceGrid::Builder::addProbedArea(std::uint64_t key, Component& comp) const {
  bool probed = false;
  if (key & kWhole) {
    probed = block_probed[key & ~kWhole] != 0;
  } else {
    const long x = static_cast<long>(key & 0x1FFFFF);
    const long y = static_cast<long>((key >> 21) & 0x1FFFFF);
    const long z = static_cast<long>((key >> 42) & 0x1FFFFF);
    const auto mi = static_cast<std::size_t>(g.block_mixed_[g.blockIndex(x / kB, y / kB, z / kB)]);
    const int l = local(x, y, z);
    probed = (voxel_probed[mi][static_cast<std::size_t>(l / 64)] >> (l % 64)) & 1U;
  }
  if (!probed) return;
  const auto [first, last] = std::equal_range(probes.begin(), probes.end(), Probe{key, 0.0F, 0});
  for (auto it = first; it != last; ++it) (it->side > 0 ? comp.front : comp.back) += it->area;
}

FreeSpaceGrid::Cell FreeSpaceGrid::Builder::judgeComponent(const Component& comp) {
  Cell c = Cell::kRock;
  if (comp.voxels < kPocketVoxels) {
    c = Cell::kFree;
  } else {
    double w = 0.0;
    for (const V3& p : comp.samples) w += std::abs(winding(p));
    w /= static_cast<double>(std::max<std::size_t>(1, comp.samples.size()));
    const double total = comp.front + comp.back;
    if (options.encloses_rock) {
      c = w < 0.5 ? Cell::kFree : Cell::kRock;
    } else if (comp.front > 0.0 && comp.back <= kOneSided * total) {
      c = w >= 0.05 ? Cell::kFree : Cell::kRock;  // faced, and wrapped at least a little
    } else if (comp.back > 0.0 && comp.front <= kOneSided * total) {
      c = w > 0.5 ? Cell::kFree : Cell::kRock;  // an inside-out cavity is still wrapped
    } else {
      c = Cell::kLeaky;
    }
  }
  return c;
}

void FreeSpaceGrid::Builder::classifyComponent(long x0, long y0, long z0) {
  const double h = g.h_;
  const double voxel_m3 = h * h * h;
  Component comp;
  // splitmix64: a cheap, fixed sequence per component.
  std::uint64_t state = 0x9E3779B97F4A7C15ULL ^ g.stats_.components;
  auto rng = [&state] {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  };
  std::size_t nodes = 0;
  flood(x0, y0, z0, kUnset, kReached, [&](std::uint64_t key, std::size_t voxels, const V3& p) {
    comp.voxels += voxels;
    // Reservoir sample of the component's nodes, for the winding number.
    if (comp.samples.size() < kSamples) {
      comp.samples.push_back(p);
    } else if (const std::size_t j = rng() % (nodes + 1); j < kSamples) {
      comp.samples[j] = p;
    }
    ++nodes;
    addProbedArea(key, comp);
  });
  const Cell c = judgeComponent(comp);
  flood(x0, y0, z0, kReached, static_cast<std::uint8_t>(c),
        [](std::uint64_t, std::size_t, const V3&) {});
  ++g.stats_.components;
  const double volume = static_cast<double>(comp.voxels) * voxel_m3;
  if (c == Cell::kFree) {
    ++g.stats_.free_components;
    g.stats_.free_volume_m3 += volume;
  } else if (c == Cell::kRock) {
    ++g.stats_.rock_components;
  } else {
    ++g.stats_.leaky_components;
    g.stats_.leaky_volume_m3 += volume;
  }
}

void FreeSpaceGrid::Builder::classify() {
  // Components in scan order, so that the result does not depend on threads.
  for (long bz = 0; bz < g.nb_[2]; ++bz) {
    for (long by = 0; by < g.nb_[1]; ++by) {
      for (long bx = 0; bx < g.nb_[0]; ++bx) {
        const std::size_t bi = g.blockIndex(bx, by, bz);
        const std::int32_t mi = g.block_mixed_[bi];
        if (mi < 0) {
          if (g.block_state_[bi] == kUnset) classifyComponent(bx * kB, by * kB, bz * kB);
          continue;
        }
        auto& cells = g.mixed_[static_cast<std::size_t>(mi)];
        for (int l = 0; l < kBV; ++l) {
          if (cells[static_cast<std::size_t>(l)] != kUnset) continue;
          const long x = bx * kB + l % kB;
          const long y = by * kB + (l / kB) % kB;
          const long z = bz * kB + l / (kB * kB);
          if (x >= g.nv_[0] || y >= g.nv_[1] || z >= g.nv_[2]) {
            cells[static_cast<std::size_t>(l)] = static_cast<std::uint8_t>(Cell::kRock);
            continue;  // past the grid's far end
          }
          classifyComponent(x, y, z);
        }
      }
    }
  }
  probes = {};
  block_probed = {};
  voxel_probed = {};
}

void FreeSpaceGrid::Builder::freeDistances() {
  // Chebyshev distance, in blocks, to the nearest block that is not wholly free (the grid's
  // outside counts as not free): two raster passes of the 3x3x3 mask.
  const std::size_t blocks = g.block_state_.size();
  g.block_free_distance_.assign(blocks, 0);
  for (std::size_t bi = 0; bi < blocks; ++bi) {
    if (g.block_mixed_[bi] < 0 && g.block_state_[bi] == static_cast<std::uint8_t>(Cell::kFree)) {
      g.block_free_distance_[bi] = 255;
    }
  }
  auto pass = [&](int dir) {
    const long z0 = dir > 0 ? 0 : g.nb_[2] - 1, z1 = dir > 0 ? g.nb_[2] : -1;
    const long y0 = dir > 0 ? 0 : g.nb_[1] - 1, y1 = dir > 0 ? g.nb_[1] : -1;
    const long x0 = dir > 0 ? 0 : g.nb_[0] - 1, x1 = dir > 0 ? g.nb_[0] : -1;
    for (long z = z0; z != z1; z += dir) {
      for (long y = y0; y != y1; y += dir) {
        for (long x = x0; x != x1; x += dir) {
          std::uint8_t& d = g.block_free_distance_[g.blockIndex(x, y, z)];
          if (d == 0) continue;
          int best = d;
          for (long dz = -1; dz <= 1; ++dz) {
            for (long dy = -1; dy <= 1; ++dy) {
              for (long dx = -1; dx <= 1; ++dx) {
                // The half of the mask already scanned in this pass's order.
                const long key = (dz * 3 + dy) * 3 + dx;
                if (dir > 0 ? key >= 0 : key <= 0) continue;
                const long nx = x + dx, ny = y + dy, nz = z + dz;
                if (nx < 0 || ny < 0 || nz < 0 || nx >= g.nb_[0] || ny >= g.nb_[1] ||
                    nz >= g.nb_[2]) {
                  best = std::min(best, 1);
                  continue;
                }
                best = std::min(best, g.block_free_distance_[g.blockIndex(nx, ny, nz)] + 1);
              }
            }
          }
          d = static_cast<std::uint8_t>(std::min(best, 255));
        }
      }
    }
  };
  pass(1);
  pass(-1);
}

FreeSpaceGrid::FreeSpaceGrid(const TriangleMesh& mesh, const Eigen::AlignedBox3d& box,
                             const FastWindingNumber& winding, const Options& options)
    : box_(box) {
  Builder b{*this, mesh, winding, options, box.min(), 0.0, {}, {}, {}, {}};
  b.chooseResolution();
  b.markSurface();
  b.placeProbes();
  b.classify();
  b.freeDistances();
  stats_.resolution_m = h_;
}

}  // namespace rope::sim::detail
