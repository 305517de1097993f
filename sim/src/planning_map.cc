#include "rope/sim/planning_map.h"

#include "rope/sim/errors.h"
#include "rope/sim/limits.h"
#include "rope/sim/octree_file.h"

#include <octomap/OcTree.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

namespace rope::sim {
namespace {

constexpr float kFar = std::numeric_limits<float>::infinity();
constexpr unsigned char kUnknown = 0, kFree = 1, kOccupied = 2;

// One line of the separable squared distance transform from cell centres to blocked voxel *boxes*
// (half-size 1/2 in grid units): d[x] = min_q f[q] + g(x - q) with g(0) = 0 and
// g(n) = (|n| - 1/2)^2. For q < x, g(x - q) = (y - q)^2 at y = x - 1/2, and for q > x at
// y = x + 1/2 (the other half-offset only gives more), so d[x] = min(f[x], E(x - 1/2), E(x + 1/2))
// where E(y) = min_q f[q] + (y - q)^2 is the lower envelope of parabolas of Felzenszwalb and
// Huttenlocher ("Distance transforms of sampled functions", 2012). v, z and env are scratch.
void boxDistanceTransform1d(const float* f, std::size_t stride, int n, float* d,
                            std::vector<int>& v, std::vector<double>& z, std::vector<double>& env,
                            std::vector<float>& line) {
  line.resize(n);
  for (int q = 0; q < n; ++q) line[q] = f[q * stride];
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(line[q])) continue;
    const double fq = line[q] + static_cast<double>(q) * q;
    double s = -std::numeric_limits<double>::infinity();
    while (k >= 0) {
      const int p = v[k];
      s = (fq - (line[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = k == 0 ? -std::numeric_limits<double>::infinity() : s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) d[q * stride] = kFar;
    return;
  }
  // The envelope at the half-integers y = m - 1/2, m = 0..n.
  env.resize(n + 1);
  int j = 0;
  for (int m = 0; m <= n; ++m) {
    const double y = m - 0.5;
    while (z[j + 1] < y) ++j;
    const double dy = y - v[j];
    env[m] = dy * dy + line[v[j]];
  }
  for (int q = 0; q < n; ++q) {
    const double here = line[q];
    d[q * stride] = static_cast<float>(std::min({here, env[q], env[q + 1]}));
  }
}

}  // namespace

void PlanningMapOptions::validate(const std::string& where) const {
  if (!std::isfinite(radius_m) || radius_m < 0.0) {
    throw InputError(where, "planning_map.radius_m", std::to_string(radius_m), "must be >= 0");
  }
  if (!std::isfinite(margin_m) || margin_m < 0.0) {
    throw InputError(where, "planning_map.margin_m", std::to_string(margin_m), "must be >= 0");
  }
}

PlanningMap::PlanningMap(const octomap::OcTree& tree, PlanningMapOptions options)
    : options_(options) {
  options_.validate();
  if (tree.getRoot() == nullptr || tree.size() == 0) {
    throw InputError("", "map", "", "the OcTree is empty");
  }
  resolution_m_ = tree.getResolution();
  inflation_m_ = options_.radius_m + options_.margin_m;
  const double h = resolution_m_;
  double x0, y0, z0, x1, y1, z1;
  tree.getMetricMin(x0, y0, z0);
  tree.getMetricMax(x1, y1, z1);
  // Snap to the voxel lattice: cell centres are the leaf centres of the finest level.
  const octomap::OcTreeKey kmin = tree.coordToKey(x0 + 0.5 * h, y0 + 0.5 * h, z0 + 0.5 * h);
  const octomap::OcTreeKey kmax = tree.coordToKey(x1 - 0.5 * h, y1 - 0.5 * h, z1 - 0.5 * h);
  const octomap::point3d cmin = tree.keyToCoord(kmin);
  pad_ = options_.unknown_is_blocked ? 1 : 0;
  Eigen::Vector3i inner;
  for (int a = 0; a < 3; ++a) inner[a] = static_cast<int>(kmax[a]) - static_cast<int>(kmin[a]) + 1;
  if (inner.minCoeff() <= 0) throw InputError("", "map", "", "the OcTree has no extent");
  dims_ = inner + Eigen::Vector3i::Constant(2 * pad_);
  const double cells = static_cast<double>(dims_.x()) * dims_.y() * dims_.z();
  if (cells > static_cast<double>(limits::kMaxPlanningMapCells)) {  // checked before allocating
    throw InputError("", "map", numberText(cells) + " cells",
                     "bounding box too large for the planning map at this resolution (limit " +
                         std::to_string(limits::kMaxPlanningMapCells) + " cells)");
  }
  const Eigen::Vector3d first_centre(cmin.x(), cmin.y(), cmin.z());
  grid_min_m_ = first_centre - Eigen::Vector3d::Constant((pad_ + 0.5) * h);
  bounds_.min_m = first_centre - Eigen::Vector3d::Constant(0.5 * h);
  bounds_.max_m = bounds_.min_m + inner.cast<double>() * h;

  const std::size_t n = static_cast<std::size_t>(cells);
  const std::size_t sx = 1, sy = dims_.x(), sz = static_cast<std::size_t>(dims_.x()) * dims_.y();
  std::vector<unsigned char> state(n, kUnknown);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const int span = 1 << (tree.getTreeDepth() - it.getDepth());
    const octomap::point3d c = it.getCoordinate();
    const double half = 0.5 * it.getSize();
    int lo[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = static_cast<int>(std::floor((c(a) - half - grid_min_m_[a]) / h + 0.5));
    }
    const unsigned char v = tree.isNodeOccupied(*it) ? kOccupied : kFree;
    for (int k = std::max(lo[2], 0); k < std::min(lo[2] + span, dims_.z()); ++k) {
      for (int j = std::max(lo[1], 0); j < std::min(lo[1] + span, dims_.y()); ++j) {
        for (int i = std::max(lo[0], 0); i < std::min(lo[0] + span, dims_.x()); ++i) {
          state[i * sx + j * sy + k * sz] = v;
        }
      }
    }
  }
  distance_m_.resize(n);
  for (std::size_t c = 0; c < n; ++c) {
    const bool b = state[c] == kOccupied || (state[c] == kUnknown && options_.unknown_is_blocked);
    distance_m_[c] = b ? 0.0f : kFar;
  }

  // Separable exact EDT: lines along x, then y, then z, each pass in parallel over its lines.
  auto pass = [&](int axis) {
    const int len = dims_[axis];
    const std::size_t stride = axis == 0 ? sx : axis == 1 ? sy : sz;
    const int u = axis == 0 ? 1 : 0, w = axis == 2 ? 1 : 2;
    const std::size_t su = u == 0 ? sx : sy, sw = w == 1 ? sy : sz;
    const std::size_t lines = static_cast<std::size_t>(dims_[u]) * dims_[w];
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, lines, 64),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        std::vector<int> v(len);
                        std::vector<double> z(len + 1);
                        std::vector<double> env;
                        std::vector<float> line;
                        for (std::size_t l = r.begin(); l != r.end(); ++l) {
                          const std::size_t iu = l % dims_[u], iw = l / dims_[u];
                          float* base = distance_m_.data() + iu * su + iw * sw;
                          boxDistanceTransform1d(base, stride, len, base, v, z, env, line);
                        }
                      });
  };
  pass(0);
  pass(1);
  pass(2);
  // Metres, rounded down so that every stored value stays a lower bound despite float rounding.
  for (float& d : distance_m_) {
    d = std::isfinite(d) ? static_cast<float>(std::sqrt(static_cast<double>(d)) * h * (1.0 - 1e-6))
                         : kFar;
  }
  inv_resolution_ = 1.0 / h;
  half_diagonal_m_ = 0.5 * std::sqrt(3.0) * h;
  strides_ = {1, dims_.x(), static_cast<std::ptrdiff_t>(dims_.x()) * dims_.y()};
}

PlanningMap::~PlanningMap() = default;

std::unique_ptr<PlanningMap> PlanningMap::load(const std::string& bt_path,
                                               PlanningMapOptions options) {
  options.validate(bt_path);
  // Header, depth, node count and end of file checked before OctoMap builds the tree.
  const std::unique_ptr<octomap::OcTree> read = readOcTreeFile(bt_path);
  const octomap::OcTree& tree = *read;
  try {
    return std::make_unique<PlanningMap>(tree, options);
  } catch (const InputError& e) {
    throw InputError(bt_path, "", "", e.what());  // e.what() names the field and value
  }
}

planner::Bounds PlanningMap::bounds() const { return bounds_; }

std::size_t PlanningMap::cellIndex(const planner::Vec3& g, Eigen::Vector3i* cell) const {
  Eigen::Vector3i c;
  for (int a = 0; a < 3; ++a) {
    c[a] = std::clamp(static_cast<int>(g[a]), pad_, dims_[a] - 1 - pad_);  // g >= 0: floor
  }
  if (cell != nullptr) *cell = c;
  return static_cast<std::size_t>(c.x() * strides_[0] + c.y() * strides_[1] + c.z() * strides_[2]);
}

bool PlanningMap::cellBlocked(const planner::Vec3& p) const {
  // A blocked cell's centre lies in its own box: its stored distance is 0 exactly.
  return distance_m_[cellIndex((p - grid_min_m_) * inv_resolution_, nullptr)] <= 0.0f;
}

double PlanningMap::clearance_m(const planner::Vec3& p) const {
  return obstacleDistance_m(p) - inflation_m_;
}

// D(p) denotes the distance from p to the union of blocked voxel boxes, and E the stored D at the
// cell centres (rounded down). Two lower bounds, of which the larger is returned:
// - the cone: D is 1-Lipschitz, so D(p) >= E(c) - |p - c| for the centre c of p's cell;
// - the interpolation: on the cube of the 8 centres around p, D >= r > 0 with
//   r = min(E) - half-diagonal (every point of the cube is within a half-diagonal of a corner).
//   There D is a minimum of distances to points at least r away, each of Hessian <= 1/r, so
//   D - |x|^2 / (2r) is concave and its trilinear interpolation lies below it (Jensen; trilinear
//   weights reproduce linear functions). As the interpolation of |x|^2 exceeds |x|^2 by
//   h^2 sum_a t_a (1 - t_a), D(p) >= trilinear(E)(p) - h^2 / (2r) sum_a t_a (1 - t_a).
//   This bound is continuous inside a cube and has no dip at the cell borders, where the cone
//   loses up to a half-diagonal: taut paths see a smooth wall instead of one scallop per voxel.
double PlanningMap::lowerBound(const planner::Vec3& p, double enough_m, double floor_m) const {
  const Eigen::Vector3d g = (p - grid_min_m_) * inv_resolution_;  // >= 0 inside bounds_
  Eigen::Vector3i c;
  const double e = distance_m_[cellIndex(g, &c)];  // 0 exactly in blocked cells, >= h / 2 in the others
  if (e <= 0.0) return 0.0;
  // Both bounds are at most e + sqrt(3) h: the cone at most e, the interpolation at most its
  // largest corner, a centre within sqrt(3) h of this one (E is 1-Lipschitz).
  if (e + 2.0 * half_diagonal_m_ <= floor_m) return 0.0;
  if (e - half_diagonal_m_ > enough_m) return e - half_diagonal_m_;  // the cone's worst case
  double best = e - (g - c.cast<double>() - Eigen::Vector3d::Constant(0.5)).norm() * resolution_m_;
  if (best > enough_m) return best;
  Eigen::Vector3i l;
  Eigen::Vector3d t;
  for (int a = 0; a < 3; ++a) {
    const double u = g[a] - 0.5;  // >= -0.5
    l[a] = static_cast<int>(u + 1.0) - 1;  // floor
    t[a] = u - l[a];
    if (l[a] < 0 || l[a] + 1 >= dims_[a]) return std::max(0.0, best);
  }
  const float* v =
      distance_m_.data() + l.x() * strides_[0] + l.y() * strides_[1] + l.z() * strides_[2];
  const std::ptrdiff_t sy = strides_[1], sz = strides_[2];
  const double v000 = v[0], v100 = v[1], v010 = v[sy], v110 = v[sy + 1];
  const double v001 = v[sz], v101 = v[sz + 1], v011 = v[sz + sy], v111 = v[sz + sy + 1];
  const double r = std::min({v000, v100, v010, v110, v001, v101, v011, v111}) - half_diagonal_m_;
  if (r > 0.0) {
    const double x00 = v000 + t.x() * (v100 - v000), x10 = v010 + t.x() * (v110 - v010);
    const double x01 = v001 + t.x() * (v101 - v001), x11 = v011 + t.x() * (v111 - v011);
    const double y0 = x00 + t.y() * (x10 - x00), y1 = x01 + t.y() * (x11 - x01);
    const double interp = y0 + t.z() * (y1 - y0);
    const double spread = t.x() * (1 - t.x()) + t.y() * (1 - t.y()) + t.z() * (1 - t.z());
    best = std::max(best, interp - resolution_m_ * resolution_m_ / (2.0 * r) * spread);
  }
  return std::max(0.0, best);
}

double PlanningMap::obstacleDistance_m(const planner::Vec3& p) const {
  if (!p.allFinite() || !bounds_.contains(p)) return 0.0;
  return lowerBound(p, std::numeric_limits<double>::infinity(), 0.0);
}

namespace {
// Below this excess clearance a point counts as blocked: keeps isSegmentFree's steps finite.
double minStep(double resolution_m) { return 0.05 * resolution_m; }
}  // namespace

bool PlanningMap::isFree(const planner::Vec3& p) const {
  if (!p.allFinite() || !bounds_.contains(p)) return false;
  const double threshold = inflation_m_ + minStep(resolution_m_);
  return lowerBound(p, threshold, threshold) > threshold;
}

bool PlanningMap::isSegmentFree(const planner::Vec3& a, const planner::Vec3& b) const {
  if (!a.allFinite() || !b.allFinite() || !bounds_.contains(a) || !bounds_.contains(b)) return false;
  const double length = (b - a).norm();
  const planner::Vec3 u = length > 0.0 ? planner::Vec3((b - a) / length) : planner::Vec3::Zero();
  const double eps = minStep(resolution_m_);
  // Far from obstacles a cone bound is a good enough step; near them the full bound.
  const double enough = inflation_m_ + resolution_m_;
  double t = 0.0;
  while (true) {
    // Inside bounds_ (a box) like both ends.
    const double excess = lowerBound(a + t * u, enough, inflation_m_ + eps) - inflation_m_;
    if (excess <= eps) return false;
    if (t >= length) return true;
    // Every point within `excess` of a + t u keeps a clearance above the inflation.
    t = std::min(length, t + excess);
  }
}

}  // namespace rope::sim
