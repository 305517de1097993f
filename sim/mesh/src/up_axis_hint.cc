#include "rope/sim/mesh/mesh_inspection.h"

#include "mesh_inspection_util.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

// The up-axis hint: which axis the floors face, from the areas and patches of the faces that
// face each way, the normals' spread, the mesh's flatness and its openings.

namespace rope::sim {
namespace {

using inspection::axisOf;
using inspection::findRoot;
using inspection::fmt;
using inspection::isMinus;
using inspection::opposite;
using inspection::pairOf;
using inspection::unit;

constexpr double kPi = 3.14159265358979323846;
// Faces within this of an axis count as floors or roofs for it.
const double kHorizontalCos = std::cos(25.0 * kPi / 180.0);
// Faces within this of an axis are level ground (or a flat back) for it.
const double kLevelCos = std::cos(10.0 * kPi / 180.0);

// Boundary loops: the boundary edges (used by one triangle) chained head to tail in the
// direction their triangle runs them. Returns each loop's vector area.
std::vector<Eigen::Vector3d> openingVectorAreas(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> uses;  // undirected edge -> uses
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a != b) ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  std::multimap<int, int> next;  // boundary edge a -> b, as its triangle runs it
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a != b && uses[{std::min(a, b), std::max(a, b)}] == 1) next.emplace(a, b);
    }
  }
  std::vector<Eigen::Vector3d> loops;
  while (!next.empty()) {
    auto it = next.begin();
    const int start = it->first;
    int at = start;
    const Eigen::Vector3d origin = mesh.vertices[start].cast<double>();
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    while (it != next.end()) {
      const int b = it->second;
      next.erase(it);
      const Eigen::Vector3d p = mesh.vertices[at].cast<double>() - origin;
      const Eigen::Vector3d q = mesh.vertices[b].cast<double>() - origin;
      s += 0.5 * p.cross(q);
      at = b;
      if (at == start) break;
      it = next.find(at);
    }
    loops.push_back(s);
  }
  return loops;
}

// Each triangle's unit normal, centroid and area, and their total area.
struct Faces {
  std::vector<Eigen::Vector3d> normal, centre;
  std::vector<double> area;
  double total = 0.0;
};

Faces facesOf(const TriangleMesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  Faces f;
  f.normal.resize(n);
  f.centre.resize(n);
  f.area.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[i];
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    const Eigen::Vector3d x = (b - a).cross(c - a);
    const double norm = x.norm();
    f.area[i] = 0.5 * norm;
    f.normal[i] = norm > 0.0 ? Eigen::Vector3d(x / norm) : Eigen::Vector3d::Zero();
    f.centre[i] = (a + b + c) / 3.0;
    f.total += f.area[i];
  }
  return f;
}

using EdgeList = std::vector<std::pair<std::uint64_t, int>>;

// (undirected edge, triangle) pairs sorted by edge: neighbouring triangles stand next to each
// other, for the patches.
EdgeList sortedEdges(const TriangleMesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  EdgeList edges;
  edges.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(t[k]);
      const auto b = static_cast<std::uint32_t>(t[(k + 1) % 3]);
      if (a == b) continue;
      edges.emplace_back((static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b),
                         static_cast<int>(i));
    }
  }
  std::sort(edges.begin(), edges.end());
  return edges;
}

// The mesh's bounds, for heights along an axis: 0 at the bounds' lowest point, 1 at the highest.
struct Span {
  Eigen::Vector3d lo, ext;
  double height(UpAxis a, const Eigen::Vector3d& p) const {
    const int i = pairOf(a);
    const double t = (p[i] - lo[i]) / ext[i];
    return isMinus(a) ? 1.0 - t : t;
  }
};

// One axis's evidence: its up-facing and level area, their mean height, and its largest
// edge-connected up-facing patch.
void gatherEvidence(UpAxisEvidence& e, const Faces& f, const EdgeList& edges, const Span& span) {
  const std::size_t n = f.area.size();
  const Eigen::Vector3d u = unit(e.axis);
  std::vector<char> in(n, 0);
  double weighted = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (f.normal[i].dot(u) >= kLevelCos) e.level_m2 += f.area[i];
    if (f.normal[i].dot(u) < kHorizontalCos) continue;
    in[i] = 1;
    e.up_facing_m2 += f.area[i];
    weighted += f.area[i] * span.height(e.axis, f.centre[i]);
  }
  if (e.up_facing_m2 > 0.0) e.up_facing_height = weighted / e.up_facing_m2;
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t j = 1; j < edges.size(); ++j) {
    if (edges[j].first != edges[j - 1].first) continue;
    const int p = edges[j].second, q = edges[j - 1].second;
    if (!in[p] || !in[q]) continue;
    const int rp = findRoot(parent, p), rq = findRoot(parent, q);
    if (rp != rq) parent[std::max(rp, rq)] = std::min(rp, rq);
  }
  std::vector<double> patch(n, 0.0), patch_h(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!in[i]) continue;
    const int r = findRoot(parent, static_cast<int>(i));
    patch[r] += f.area[i];
    patch_h[r] += f.area[i] * span.height(e.axis, f.centre[i]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (patch[i] > e.largest_patch_m2) {
      e.largest_patch_m2 = patch[i];
      e.largest_patch_height = patch_h[i] / patch[i];
    }
  }
}

// The vertical pair: each pair's horizontal and level share, normal moment, flatness and
// openings across it, and the score made of them.
void scorePairs(UpAxisHint& h, const TriangleMesh& mesh, const Faces& f,
                const Eigen::Vector3d& ext) {
  const std::size_t n = f.area.size();
  const double total = f.total;
  const std::vector<Eigen::Vector3d> loops = openingVectorAreas(mesh);
  h.opening_loops = loops.size();
  double opening_area = 0.0;
  for (const auto& s : loops) opening_area += s.norm();
  std::array<int, 3> order = {0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int a, int b) { return ext[a] < ext[b]; });
  const bool flat = ext[order[0]] < 0.5 * ext[order[1]];
  double best_share = 0.0;
  for (int i = 0; i < 3; ++i) {
    h.horizontal_share[i] = (h.axes[i].up_facing_m2 + h.axes[i + 3].up_facing_m2) / total;
    for (std::size_t k = 0; k < n; ++k) {
      h.normal_moment[i] += f.area[k] * f.normal[k][i] * f.normal[k][i];
    }
    h.normal_moment[i] /= total;
    best_share = std::max(best_share, h.horizontal_share[i]);
    h.thinnest[i] = flat && order[0] == i;
    if (opening_area > 0.0) {
      double across = 0.0;
      for (const auto& s : loops) {
        const double norm = s.norm();
        if (norm > 0.0) across += s[i] * s[i] / norm;
      }
      h.openings_across[i] = across / opening_area;
    }
  }
  // How much of the mesh the openings are: a tile's ends weigh, a few small holes do not.
  const double opening_weight = std::min(1.0, 4.0 * opening_area / total);
  std::array<double, 3> distinct{};
  double best_level = 0.0, best_distinct = 0.0;
  for (int i = 0; i < 3; ++i) {
    h.level_share[i] = (h.axes[i].level_m2 + h.axes[i + 3].level_m2) / total;
    best_level = std::max(best_level, h.level_share[i]);
    const double others = 0.5 * (h.normal_moment[(i + 1) % 3] + h.normal_moment[(i + 2) % 3]);
    distinct[i] = std::abs(h.normal_moment[i] - others);
    best_distinct = std::max(best_distinct, distinct[i]);
  }
  for (int i = 0; i < 3; ++i) {
    // Floors without roofs along the axis (a roofless mine, a tile whose backs are arched): the
    // axis is vertical, and an opening across it is the open top, not a tile end.
    const double up = h.axes[i].up_facing_m2, down = h.axes[i + 3].up_facing_m2;
    const double lopsided = up + down > 0.0 ? std::abs(up - down) / (up + down) : 0.0;
    h.pair_score[i] = (best_share > 0.0 ? h.horizontal_share[i] / best_share : 0.0) +
                      (best_level > 0.0 ? h.level_share[i] / best_level : 0.0) +
                      (best_distinct > 0.0 ? distinct[i] / best_distinct : 0.0) + lopsided +
                      (h.thinnest[i] ? 0.5 : 0.0) -
                      opening_weight * h.openings_across[i] * (1.0 - lopsided);
  }
}

double ratio(double a, double b) { return a + b > 0.0 ? (a - b) / (a + b) : 0.0; }

// The sign, with the orientation (inside out or not): the floors are the faces that face up.
void fillSigns(UpAxisHint& h, bool io) {
  for (int k = 0; k < 6; ++k) {
    UpAxisEvidence& e = h.axes[static_cast<std::size_t>(k)];
    const UpAxisEvidence& f = h.axes[static_cast<std::size_t>(io ? opposite(e.axis) : e.axis)];
    const UpAxisEvidence& r = h.axes[static_cast<std::size_t>(io ? e.axis : opposite(e.axis))];
    e.floor_over_roof = ratio(f.up_facing_m2, r.up_facing_m2);
    e.patch_floor_over_roof = ratio(f.largest_patch_m2, r.largest_patch_m2);
    e.level_floor_over_roof = ratio(f.level_m2, r.level_m2);
    const double floor_h = io ? 1.0 - f.largest_patch_height : f.largest_patch_height;
    e.floor_low = f.largest_patch_m2 > 0.0 ? 1.0 - 2.0 * floor_h : 0.0;
  }
  for (int k = 0; k < 6; ++k) {
    UpAxisEvidence& e = h.axes[static_cast<std::size_t>(k)];
    const UpAxisEvidence& o = h.axes[static_cast<std::size_t>(opposite(e.axis))];
    e.sign = 0.25 * (e.floor_over_roof + e.patch_floor_over_roof + e.level_floor_over_roof) +
             0.125 * (e.floor_low - o.floor_low);
    e.score = h.pair_score[pairOf(e.axis)] + e.sign;
  }
}

// Picks the vertical pair and the sign within it, and says why (or why not).
void chooseAxis(UpAxisHint& h, MeshOrientation orientation) {
  bool inside_out = orientation == MeshOrientation::kFacesRock;
  fillSigns(h, inside_out);
  std::array<int, 3> pairs = {0, 1, 2};
  std::sort(pairs.begin(), pairs.end(),
            [&](int a, int b) { return h.pair_score[a] > h.pair_score[b]; });
  const int v = pairs[0];
  const double pair_margin = h.pair_score[v] - h.pair_score[pairs[1]];
  // The sign within the vertical pair.
  const auto signOf = [&](int pair) { return h.axes[static_cast<std::size_t>(pair)].sign; };
  if (orientation == MeshOrientation::kUndetermined) {
    // The dominant near-horizontal surface is the floor: if, taken as it faces, it lies at the
    // top (the walls hanging from it), the mesh is inside out.
    const bool plus = signOf(v) >= 0.0;
    const UpAxisEvidence& facing = h.axes[static_cast<std::size_t>(axisOf(v, !plus))];
    if (facing.largest_patch_m2 > 0.0 && facing.largest_patch_height > 0.5) {
      inside_out = true;
      h.inside_out_inferred = true;
      fillSigns(h, true);
    }
  }
  h.inside_out = inside_out;
  const double sign = signOf(v);
  const UpAxis best = axisOf(v, sign < 0.0);
  const double pair_conf = std::clamp(pair_margin / 0.3, 0.0, 1.0);
  const double sign_conf = std::clamp(std::abs(sign) / 0.1, 0.0, 1.0);
  h.confidence = std::min(pair_conf, sign_conf);
  const std::string name = std::string(1, static_cast<char>('x' + v));
  if (pair_conf >= 0.5) h.vertical = v;
  if (pair_conf < 0.5) {
    h.reason = "the vertical axis is not clear: " + std::string(1, static_cast<char>('x' + v)) +
               " scores " + fmt(h.pair_score[v]) + ", " +
               std::string(1, static_cast<char>('x' + pairs[1])) + " " +
               fmt(h.pair_score[pairs[1]]) +
               " (near-horizontal and level area, normal moment, flatness, openings)";
  } else if (sign_conf < 0.5) {
    h.reason = name + " is vertical, but which way is up cannot be told: floors and roofs along " +
               name + " are alike (floor against roof " + fmt(sign) + ")";
  } else {
    h.axis = best;
    h.reason = "floors face " + toString(best) + " (" + name + " vertical: near-horizontal area " +
               fmt(100.0 * h.horizontal_share[v], 0) + "% of the mesh, level " +
               fmt(100.0 * h.level_share[v], 0) + "%, pair score " + fmt(h.pair_score[v]) +
               " against " + fmt(h.pair_score[pairs[1]]) + "; floor against roof " +
               fmt(std::abs(sign)) + ")" + (inside_out ? ", the mesh taken inside out" : "");
  }
}

}  // namespace

UpAxisHint hintUpAxis(const TriangleMesh& mesh, MeshOrientation orientation) {
  UpAxisHint h;
  const std::size_t n = mesh.triangles.size();
  const Eigen::AlignedBox3d box = mesh.bounds();
  if (n == 0 || box.isEmpty()) {
    h.reason = "the mesh is empty";
    return h;
  }
  const Span span{box.min(), box.sizes().cwiseMax(1e-9)};
  const Faces faces = facesOf(mesh);
  if (!(faces.total > 0.0)) {
    h.reason = "the mesh has no area";
    return h;
  }
  const EdgeList edges = sortedEdges(mesh);
  for (int k = 0; k < 6; ++k) {
    UpAxisEvidence& e = h.axes[static_cast<std::size_t>(k)];
    e.axis = static_cast<UpAxis>(k);
    gatherEvidence(e, faces, edges, span);
  }
  scorePairs(h, mesh, faces, span.ext);
  chooseAxis(h, orientation);
  return h;
}

}  // namespace rope::sim
