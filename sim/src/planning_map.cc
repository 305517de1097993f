#include "rope/sim/planning_map.h"

#include "rope/sim/errors.h"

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

// Squared distance transform of one line (Felzenszwalb and Huttenlocher): d[q] = min_p f[p] +
// (q - p)^2, over the p with finite f. v and z are scratch of size n and n + 1.
void distanceTransform1d(const float* f, std::size_t stride, int n, float* d, std::vector<int>& v,
                         std::vector<double>& z, std::vector<float>& line) {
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
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    const double dq = q - v[j];
    d[q * stride] = static_cast<float>(dq * dq + line[v[j]]);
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
  if (cells > 2147483647.0) {
    throw InputError("", "map", std::to_string(cells) + " cells",
                     "bounding box too large for the planning map at this resolution");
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
  blocked_.resize(n);
  distance_m_.resize(n);
  for (std::size_t c = 0; c < n; ++c) {
    const bool b = state[c] == kOccupied || (state[c] == kUnknown && options_.unknown_is_blocked);
    blocked_[c] = b ? 1 : 0;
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
                        std::vector<float> line;
                        for (std::size_t l = r.begin(); l != r.end(); ++l) {
                          const std::size_t iu = l % dims_[u], iw = l / dims_[u];
                          float* base = distance_m_.data() + iu * su + iw * sw;
                          distanceTransform1d(base, stride, len, base, v, z, line);
                        }
                      });
  };
  pass(0);
  pass(1);
  pass(2);
  for (float& d : distance_m_) d = std::isfinite(d) ? static_cast<float>(std::sqrt(d) * h) : kFar;
}

PlanningMap::~PlanningMap() = default;

std::unique_ptr<PlanningMap> PlanningMap::load(const std::string& bt_path,
                                               PlanningMapOptions options) {
  options.validate(bt_path);
  if (!std::filesystem::is_regular_file(bt_path)) {
    throw InputError(bt_path, "map", bt_path, "no such OctoMap file");
  }
  std::ifstream in(bt_path, std::ios::binary);
  if (!in) throw InputError(bt_path, "map", bt_path, "cannot open the OctoMap file");
  octomap::OcTree tree(0.1);
  // readBinary checks the "# Octomap OcTree binary file" header and the tree id.
  if (!tree.readBinary(in)) {
    throw InputError(bt_path, "map", bt_path, "not a binary OctoMap OcTree (.bt)");
  }
  try {
    return std::make_unique<PlanningMap>(tree, options);
  } catch (const InputError& e) {
    throw InputError(bt_path, e.field(), e.value(), e.what());
  }
}

planner::Bounds PlanningMap::bounds() const { return bounds_; }

std::size_t PlanningMap::cellIndex(const planner::Vec3& p, Eigen::Vector3d* centre) const {
  Eigen::Vector3i c;
  for (int a = 0; a < 3; ++a) {
    c[a] = std::clamp(static_cast<int>(std::floor((p[a] - grid_min_m_[a]) / resolution_m_)), pad_,
                      dims_[a] - 1 - pad_);
  }
  if (centre != nullptr) *centre = grid_min_m_ + (c.cast<double>() + Eigen::Vector3d::Constant(0.5)) * resolution_m_;
  return static_cast<std::size_t>(c.x()) +
         static_cast<std::size_t>(dims_.x()) * (c.y() + static_cast<std::size_t>(dims_.y()) * c.z());
}

bool PlanningMap::cellBlocked(const planner::Vec3& p) const {
  return blocked_[cellIndex(p, nullptr)] != 0;
}

double PlanningMap::clearance_m(const planner::Vec3& p) const {
  return obstacleDistance_m(p) - inflation_m_;
}

double PlanningMap::obstacleDistance_m(const planner::Vec3& p) const {
  if (!p.allFinite() || !bounds_.contains(p)) return 0.0;
  Eigen::Vector3d centre;
  const std::size_t i = cellIndex(p, &centre);
  if (blocked_[i] != 0) return 0.0;
  // Nearest blocked box is at least (distance between centres - its half-diagonal) from the cell
  // centre, and p is at most one half-diagonal from that centre.
  const double half_diagonal = 0.5 * std::sqrt(3.0) * resolution_m_;
  return std::max(0.0, static_cast<double>(distance_m_[i]) - half_diagonal - (p - centre).norm());
}

namespace {
// Below this excess clearance a point counts as blocked: keeps isSegmentFree's steps finite.
double minStep(double resolution_m) { return 1e-4 * resolution_m; }
}  // namespace

bool PlanningMap::isFree(const planner::Vec3& p) const {
  return clearance_m(p) > minStep(resolution_m_);
}

bool PlanningMap::isSegmentFree(const planner::Vec3& a, const planner::Vec3& b) const {
  if (!a.allFinite() || !b.allFinite() || !bounds_.contains(a) || !bounds_.contains(b)) return false;
  const double length = (b - a).norm();
  const planner::Vec3 u = length > 0.0 ? planner::Vec3((b - a) / length) : planner::Vec3::Zero();
  const double eps = minStep(resolution_m_);
  double t = 0.0;
  while (true) {
    const double excess = clearance_m(a + t * u);
    if (excess <= eps) return false;
    if (t >= length) return true;
    // Every point within `excess` of a + t u keeps a clearance above the inflation.
    t = std::min(length, t + excess);
  }
}

}  // namespace rope::sim
