#include "rope/sim/mesh_defects.h"

#include "rope/sim/atomic_file.h"
#include "rope/sim/errors.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace rope::sim {
namespace {

using V3 = Eigen::Vector3d;

// ---- seeded choices (our own hash, so the bytes do not depend on a library's distributions) ---

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed ^ 0x5d1f0e7a3c9b2481ULL) {}
  std::uint64_t next() {  // splitmix64
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // In [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // In [0, n), n > 0.
  std::size_t index(std::size_t n) { return static_cast<std::size_t>(next() % n); }
  // A permutation of 0..n-1 (Fisher-Yates on our own draws).
  std::vector<std::size_t> permutation(std::size_t n) {
    std::vector<std::size_t> p(n);
    std::iota(p.begin(), p.end(), std::size_t{0});
    for (std::size_t i = n; i > 1; --i) std::swap(p[i - 1], p[index(i)]);
    return p;
  }

 private:
  std::uint64_t state_;
};

// ---- geometry helpers ------------------------------------------------------------------------

V3 vertex(const TriangleMesh& m, int i) { return m.vertices[static_cast<std::size_t>(i)].cast<double>(); }

V3 centroid(const TriangleMesh& m, const Eigen::Vector3i& t) {
  return (vertex(m, t[0]) + vertex(m, t[1]) + vertex(m, t[2])) / 3.0;
}

// (b-a)x(c-a): faces the free space; its norm is twice the area.
V3 areaNormal(const TriangleMesh& m, const Eigen::Vector3i& t) {
  const V3 a = vertex(m, t[0]);
  return (vertex(m, t[1]) - a).cross(vertex(m, t[2]) - a);
}

V3 unitNormal(const TriangleMesh& m, const Eigen::Vector3i& t) {
  const V3 n = areaNormal(m, t);
  const double len = n.norm();
  return len > 0.0 ? V3(n / len) : V3::Zero();
}

double minZ(const TriangleMesh& m, const Eigen::Vector3i& t) {
  return std::min({vertex(m, t[0]).z(), vertex(m, t[1]).z(), vertex(m, t[2]).z()});
}

std::uint64_t edgeKey(int a, int b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b));
  const auto hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

// Triangles that share an undirected edge with each triangle (a sorted edge list, no hashing,
// so the order is fixed).
std::vector<std::vector<std::size_t>> edgeNeighbours(const TriangleMesh& m) {
  std::vector<std::pair<std::uint64_t, std::size_t>> edges;
  edges.reserve(m.triangles.size() * 3);
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& t = m.triangles[i];
    for (int k = 0; k < 3; ++k) edges.emplace_back(edgeKey(t[k], t[(k + 1) % 3]), i);
  }
  std::sort(edges.begin(), edges.end());
  std::vector<std::vector<std::size_t>> nb(m.triangles.size());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    for (std::size_t a = i; a < j; ++a) {
      for (std::size_t b = i; b < j; ++b) {
        if (a != b) nb[edges[a].second].push_back(edges[b].second);
      }
    }
    i = j;
  }
  return nb;
}

// The vertices on edges used by one triangle only.
std::vector<int> boundaryVertices(const TriangleMesh& m) {
  std::vector<std::uint64_t> keys;
  keys.reserve(m.triangles.size() * 3);
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) keys.push_back(edgeKey(t[k], t[(k + 1) % 3]));
  }
  std::sort(keys.begin(), keys.end());
  std::vector<int> out;
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    if (j - i == 1) {
      out.push_back(static_cast<int>(keys[i] >> 32));
      out.push_back(static_cast<int>(keys[i] & 0xffffffffU));
    }
    i = j;
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The mesh without the triangles marked in `remove`, and without the vertices no triangle uses
// (vertex order kept), so that bounds() describes what is left.
TriangleMesh withoutTriangles(const TriangleMesh& m, const std::vector<char>& remove) {
  std::vector<int> map(m.vertices.size(), -1);
  TriangleMesh out;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    if (remove[i] == 0) {
      for (int k = 0; k < 3; ++k) map[static_cast<std::size_t>(m.triangles[i][k])] = 0;
    }
  }
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    if (map[v] == 0) {
      map[v] = static_cast<int>(out.vertices.size());
      out.vertices.push_back(m.vertices[v]);
    }
  }
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    if (remove[i] != 0) continue;
    const auto& t = m.triangles[i];
    out.triangles.emplace_back(map[static_cast<std::size_t>(t[0])], map[static_cast<std::size_t>(t[1])],
                               map[static_cast<std::size_t>(t[2])]);
  }
  return out;
}

// Marks, in addition, every triangle outside the largest edge-connected piece of what is left:
// the fragments a cut leaves (a generated world is one piece, so they are the cut's doing).
void markFragments(const TriangleMesh& m, std::vector<char>& remove) {
  const auto nb = edgeNeighbours(m);
  std::vector<int> piece(m.triangles.size(), -1);
  std::vector<std::size_t> sizes;
  for (std::size_t s = 0; s < m.triangles.size(); ++s) {
    if (remove[s] != 0 || piece[s] >= 0) continue;
    const int id = static_cast<int>(sizes.size());
    std::vector<std::size_t> stack{s};
    piece[s] = id;
    std::size_t size = 0;
    while (!stack.empty()) {
      const std::size_t t = stack.back();
      stack.pop_back();
      ++size;
      for (const std::size_t u : nb[t]) {
        if (remove[u] == 0 && piece[u] < 0) {
          piece[u] = id;
          stack.push_back(u);
        }
      }
    }
    sizes.push_back(size);
  }
  if (sizes.empty()) return;
  const auto largest = static_cast<int>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    if (remove[t] == 0 && piece[t] != largest) remove[t] = 1;
  }
}

std::size_t countMarked(const std::vector<char>& marks) {
  return static_cast<std::size_t>(std::count(marks.begin(), marks.end(), char{1}));
}

// Rounded to 0.1 m: down (towards -inf) or up.
double roundDown(double v) { return std::floor(v * 10.0) / 10.0; }
double roundUp(double v) { return std::ceil(v * 10.0) / 10.0; }

// A region box: the mesh's bounds padded by 1 m (rounded outwards), for the sides that are not
// openings.
DefectRegion paddedBox(const TriangleMesh& m) {
  const Eigen::AlignedBox3d b = m.bounds();
  DefectRegion r;
  r.min = V3(roundDown(b.min().x() - 1.0), roundDown(b.min().y() - 1.0), roundDown(b.min().z() - 1.0));
  r.max = V3(roundUp(b.max().x() + 1.0), roundUp(b.max().y() + 1.0), roundUp(b.max().z() + 1.0));
  return r;
}

std::string fmt(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return {buf, res.ptr};
}

std::string fmt(float v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return {buf, res.ptr};
}

std::string withCommas(std::size_t n) {
  const std::string digits = std::to_string(n);
  std::string s;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) s.push_back(',');
    s.push_back(digits[i]);
  }
  return s;
}

[[noreturn]] void cannot(DefectKind kind, const std::string& why) {
  throw InputError("", "--kind", toString(kind), why);
}

// ---- the kinds -------------------------------------------------------------------------------

// A triangle faces down when its unit normal's z is below this (within 60 deg of straight down).
constexpr double kDownNz = -0.5;
// An edge-connected patch of down-facing triangles is a roof when its area is at least this.
constexpr double kRoofPatchArea_m2 = 4.0;

MeshDefect roofless(const TriangleMesh& src, MeshDefect d) {
  const std::size_t n = src.triangles.size();
  const double floor_guard = static_cast<double>(src.bounds().min().z()) + 1.0;
  std::vector<char> down(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = src.triangles[i];
    down[i] = unitNormal(src, t).z() < kDownNz && centroid(src, t).z() > floor_guard ? 1 : 0;
  }
  const auto nb = edgeNeighbours(src);
  std::vector<char> remove(n, 0);
  std::vector<char> seen(n, 0);
  std::size_t patches = 0;
  double ceiling = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < n; ++s) {
    if (down[s] == 0 || seen[s] != 0) continue;
    std::vector<std::size_t> patch{s};
    seen[s] = 1;
    for (std::size_t k = 0; k < patch.size(); ++k) {
      for (const std::size_t j : nb[patch[k]]) {
        if (down[j] != 0 && seen[j] == 0) {
          seen[j] = 1;
          patch.push_back(j);
        }
      }
    }
    double area = 0.0;
    for (const std::size_t i : patch) area += 0.5 * areaNormal(src, src.triangles[i]).norm();
    if (area < kRoofPatchArea_m2) continue;
    ++patches;
    for (const std::size_t i : patch) {
      remove[i] = 1;
      ceiling = std::min(ceiling, minZ(src, src.triangles[i]));
    }
  }
  if (patches == 0) cannot(d.kind, "the mesh has no roof (no down-facing patch of 4 m^2)");
  // Down-facing triangles wholly above the lowest roof rim go too (overhangs of the walls up
  // there), so that nothing above the region's ceiling faces down.
  for (std::size_t i = 0; i < n; ++i) {
    if (down[i] != 0 && minZ(src, src.triangles[i]) >= ceiling) remove[i] = 1;
  }
  markFragments(src, remove);
  d.removed_triangles = countMarked(remove);
  d.mesh = withoutTriangles(src, remove);
  DefectRegion r;
  r.ceiling_z = roundDown(ceiling - 0.1);
  d.region = r;
  d.summary = "removed " + std::to_string(patches) + " roof patches and the overhangs above z " +
              fmt(roundDown(ceiling)) + " m (" + withCommas(d.removed_triangles) +
              " triangles, with the wall fragments they cut off): floor and walls, open at the top";
  return d;
}

// A drift end is a horizontal extreme of the mesh whose last 1.2 m is narrower than this.
constexpr double kEndMaxWidth_m = 10.0;
constexpr double kEndCut_m = 1.2;

MeshDefect openEnds(const TriangleMesh& src, MeshDefect d) {
  const std::size_t n = src.triangles.size();
  const Eigen::AlignedBox3d b = src.bounds();
  std::vector<char> remove(n, 0);
  DefectRegion r = paddedBox(src);
  struct End {
    int axis;
    int sign;
    std::vector<std::size_t> triangles;
  };
  std::vector<End> ends;
  for (const int axis : {0, 1}) {
    for (const int sign : {1, -1}) {
      const double extreme = sign > 0 ? b.max()[axis] : b.min()[axis];
      const double cut = extreme - sign * kEndCut_m;
      End e{axis, sign, {}};
      Eigen::AlignedBox3d cross;
      for (std::size_t i = 0; i < n; ++i) {
        const auto& t = src.triangles[i];
        if (sign * (centroid(src, t)[axis] - cut) <= 0.0) continue;
        e.triangles.push_back(i);
        for (int k = 0; k < 3; ++k) cross.extend(vertex(src, t[k]));
      }
      if (e.triangles.empty()) continue;
      const int other = 1 - axis;
      const double width = std::max(cross.sizes()[other], cross.sizes().z());
      if (width <= kEndMaxWidth_m) ends.push_back(std::move(e));
    }
  }
  if (ends.empty()) {
    cannot(d.kind, "the mesh has no drift end (a horizontal extreme narrower than 10 m)");
  }
  std::string names;
  for (const End& e : ends) {
    for (const std::size_t i : e.triangles) remove[i] = 1;
    names += std::string(names.empty() ? "" : ", ") + (e.sign > 0 ? "+" : "-") +
             static_cast<char>('x' + e.axis);
  }
  markFragments(src, remove);
  d.removed_triangles = countMarked(remove);
  d.mesh = withoutTriangles(src, remove);
  // Each end's rim: the region's side goes 0.1 m inside its innermost vertex.
  const std::vector<int> rim = boundaryVertices(d.mesh);
  for (const End& e : ends) {
    const double extreme = e.sign > 0 ? b.max()[e.axis] : b.min()[e.axis];
    double inner = std::numeric_limits<double>::infinity();  // along -sign
    for (const int v : rim) {
      const double c = vertex(d.mesh, v)[e.axis];
      if (std::abs(c - (extreme - e.sign * kEndCut_m)) > 2.0) continue;  // another opening's
      inner = std::min(inner, e.sign * c);
    }
    if (!std::isfinite(inner)) continue;
    if (e.sign > 0) {
      (*r.max)[e.axis] = roundDown(inner - 0.1);
    } else {
      (*r.min)[e.axis] = roundUp(-inner + 0.1);
    }
  }
  d.region = r;
  d.summary = "cut " + std::to_string(ends.size()) + " drift ends open (" + names + ", the last " +
              fmt(kEndCut_m) + " m, " + withCommas(d.removed_triangles) + " triangles)";
  return d;
}

constexpr double kHoleRadius_m = 1.2;

MeshDefect floorHole(const TriangleMesh& src, MeshDefect d) {
  const std::size_t n = src.triangles.size();
  std::vector<V3> c(n);
  std::vector<double> nz(n);
  double floor_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    c[i] = centroid(src, src.triangles[i]);
    nz[i] = unitNormal(src, src.triangles[i]).z();
    if (nz[i] > 0.9) floor_min = std::min(floor_min, c[i].z());
  }
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < n; ++i) {
    if (nz[i] > 0.9 && c[i].z() < floor_min + 0.75) candidates.push_back(i);
  }
  Rng rng(d.seed);
  const auto order = rng.permutation(candidates.size());
  // The first candidate (in the seed's order) whose disc, and a 0.8 m ring round it, is floor.
  for (const std::size_t k : order) {
    const V3 centre = c[candidates[k]];
    std::vector<char> remove(n, 0);
    bool ok = true;
    std::size_t count = 0;
    for (std::size_t i = 0; i < n && ok; ++i) {
      const double dxy = (c[i] - centre).head<2>().norm();
      if (std::abs(c[i].z() - centre.z()) > 1.5 || dxy > kHoleRadius_m + 0.8) continue;
      if (nz[i] < 0.5) ok = false;
      if (dxy <= kHoleRadius_m) {
        remove[i] = 1;
        ++count;
      }
    }
    if (!ok || count < 8) continue;
    d.removed_triangles = count;
    d.mesh = withoutTriangles(src, remove);
    double rim_top = -std::numeric_limits<double>::infinity();
    for (const int v : boundaryVertices(d.mesh)) rim_top = std::max(rim_top, vertex(d.mesh, v).z());
    DefectRegion r;
    r.floor_z = roundUp(rim_top + 0.1);
    d.region = r;
    d.summary = "cut a hole of radius " + fmt(kHoleRadius_m) + " m in the floor at (" +
                fmt(roundDown(centre.x())) + ", " + fmt(roundDown(centre.y())) + ", " +
                fmt(roundDown(centre.z())) + ") (" + withCommas(count) + " triangles)";
    return d;
  }
  cannot(d.kind, "the mesh has no floor 2 m across away from the walls");
}

MeshDefect insideOut(const TriangleMesh& src, MeshDefect d) {
  d.mesh = src;
  for (auto& t : d.mesh.triangles) std::swap(t[1], t[2]);
  d.options.flip_winding = FlipWinding::kTrue;
  d.summary = "reversed all " + withCommas(d.mesh.triangles.size()) + " triangles: faces the rock";
  return d;
}

MeshDefect yUp(const TriangleMesh& src, MeshDefect d) {
  // The inverse of upAxisRotation(kY), (x, y, z) -> (x, -z, y): (x, y, z) -> (x, z, -y).
  d.mesh = src;
  for (auto& v : d.mesh.vertices) v = Eigen::Vector3f(v.x(), v.z(), -v.y());
  d.options.up_axis = UpAxis::kY;
  d.summary = "turned so that +y is up: (x, y, z) -> (x, z, -y), nothing in the file says so";
  return d;
}

MeshDefect centimetres(const TriangleMesh& src, MeshDefect d, bool tagged) {
  d.mesh = src;
  for (auto& v : d.mesh.vertices) v *= 100.0F;
  if (!tagged) d.options.scale = 0.01;
  d.summary = tagged ? "scaled x100 in a COLLADA file with <unit meter=\"0.01\">"
                     : "scaled x100 (centimetres), nothing in the file says so";
  return d;
}

// A closed body of rock standing in free space: its triangles face outwards.
void appendBody(TriangleMesh& m, const std::vector<V3>& verts, const std::vector<Eigen::Vector3i>& tris) {
  const int base = static_cast<int>(m.vertices.size());
  V3 centre = V3::Zero();
  for (const V3& v : verts) centre += v;
  centre /= static_cast<double>(verts.size());
  for (const V3& v : verts) m.vertices.push_back(v.cast<float>());
  for (const auto& t : tris) {
    const V3 a = verts[static_cast<std::size_t>(t[0])];
    const V3 nrm = (verts[static_cast<std::size_t>(t[1])] - a).cross(verts[static_cast<std::size_t>(t[2])] - a);
    const V3 mid = (a + verts[static_cast<std::size_t>(t[1])] + verts[static_cast<std::size_t>(t[2])]) / 3.0;
    if (nrm.dot(mid - centre) >= 0.0) {
      m.triangles.emplace_back(base + t[0], base + t[1], base + t[2]);
    } else {
      m.triangles.emplace_back(base + t[0], base + t[2], base + t[1]);
    }
  }
}

void appendBox(TriangleMesh& m, const V3& centre, const V3& half) {
  std::vector<V3> v;
  for (int i = 0; i < 8; ++i) {
    v.push_back(centre + V3((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(),
                            (i & 4) ? half.z() : -half.z()));
  }
  const std::vector<Eigen::Vector3i> t = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                          {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  appendBody(m, v, t);
}

// An icosahedron split once (80 triangles), each corner's radius jittered by up to 25%.
void appendChunk(TriangleMesh& m, const V3& centre, double radius, Rng& rng) {
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<V3> v = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
                       {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (V3& x : v) x.normalize();
  std::vector<Eigen::Vector3i> g;
  std::vector<std::pair<std::uint64_t, int>> mids;
  auto mid = [&](int a, int b) {
    const std::uint64_t key = edgeKey(a, b);
    for (const auto& [k, i] : mids) {
      if (k == key) return i;
    }
    v.push_back((v[static_cast<std::size_t>(a)] + v[static_cast<std::size_t>(b)]).normalized());
    mids.emplace_back(key, static_cast<int>(v.size()) - 1);
    return static_cast<int>(v.size()) - 1;
  };
  for (const auto& t : f) {
    const int ab = mid(t[0], t[1]);
    const int bc = mid(t[1], t[2]);
    const int ca = mid(t[2], t[0]);
    g.emplace_back(t[0], ab, ca);
    g.emplace_back(t[1], bc, ab);
    g.emplace_back(t[2], ca, bc);
    g.emplace_back(ab, bc, ca);
  }
  for (V3& x : v) x = centre + radius * (1.0 + 0.25 * rng.uniform(-1.0, 1.0)) * x;
  appendBody(m, v, g);
}

MeshDefect strayParts(const TriangleMesh& src, MeshDefect d) {
  d.mesh = src;
  Rng rng(d.seed);
  const std::size_t n = src.triangles.size();
  std::vector<std::size_t> floor;
  for (std::size_t i = 0; i < n; ++i) {
    if (unitNormal(src, src.triangles[i]).z() > 0.9) floor.push_back(i);
  }
  if (floor.empty()) cannot(d.kind, "the mesh has no floor to put rock chunks on");
  std::size_t chunks = 0;
  std::size_t boxes = 0;
  std::size_t beams = 0;
  // Rock chunks lying on the floor, inside the cavity.
  for (int k = 0; k < 4; ++k) {
    const std::size_t t = floor[rng.index(floor.size())];
    const double radius = rng.uniform(0.25, 0.6);
    appendChunk(d.mesh, centroid(src, src.triangles[t]) + V3(0, 0, radius + 0.2), radius, rng);
    ++chunks;
  }
  // Boxes buried in the rock under the floor.
  for (int k = 0; k < 3; ++k) {
    const std::size_t t = floor[rng.index(floor.size())];
    const V3 half(rng.uniform(0.3, 0.8), rng.uniform(0.3, 0.8), rng.uniform(0.3, 0.8));
    appendBox(d.mesh, centroid(src, src.triangles[t]) - V3(0, 0, 2.0 + half.z()), half);
    ++boxes;
  }
  // Beams across both ends of the longest horizontal extent, sticking 1-2 m out past them.
  const Eigen::AlignedBox3d b = src.bounds();
  const int axis = b.sizes().x() >= b.sizes().y() ? 0 : 1;
  for (const int sign : {1, -1}) {
    const double extreme = sign > 0 ? b.max()[axis] : b.min()[axis];
    V3 at = V3::Zero();
    double count = 0.0;
    for (const auto& v : src.vertices) {
      if (std::abs(static_cast<double>(v[axis]) - extreme) < 1.0) {
        at += v.cast<double>();
        count += 1.0;
      }
    }
    at /= count;
    const double out = rng.uniform(1.0, 2.0);
    V3 half(0.15, 0.15, 0.15);
    half[axis] = 2.0;
    at[axis] = extreme + sign * (out - half[axis]);
    appendBox(d.mesh, at, half);
    ++beams;
  }
  d.added_components = chunks + boxes + beams;
  // 80 triangles a chunk, 12 a box: the smallest count that drops every stray part.
  d.options.min_component_triangles = 81;
  d.summary = "added " + std::to_string(d.added_components) + " stray parts: " +
              std::to_string(chunks) + " rock chunks on the floor, " + std::to_string(boxes) +
              " boxes in the rock under it, " + std::to_string(beams) + " beams sticking out past " +
              "both ends along " + static_cast<char>('x' + axis);
  return d;
}

MeshDefect dupNames(const TriangleMesh& src, MeshDefect d) {
  // Two meshes, one per material: the triangles below the median centroid height, then the rest.
  const std::size_t n = src.triangles.size();
  std::vector<double> z(n);
  for (std::size_t i = 0; i < n; ++i) z[i] = centroid(src, src.triangles[i]).z();
  std::vector<double> sorted = z;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n / 2), sorted.end());
  const double median = sorted[n / 2];
  d.mesh.vertices = src.vertices;
  for (std::size_t i = 0; i < n; ++i) {
    if (z[i] < median) d.mesh.triangles.push_back(src.triangles[i]);
  }
  d.first_part_triangles = d.mesh.triangles.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!(z[i] < median)) d.mesh.triangles.push_back(src.triangles[i]);
  }
  d.summary = "COLLADA with two cameras named Camera, two lights named Light and two materials "
              "named Rock (distinct ids, as Blender and Gazebo write them)";
  return d;
}

// Convex, non-degenerate polygon seen along `normal`.
bool convex(const std::vector<V3>& p, const V3& normal) {
  const std::size_t k = p.size();
  for (std::size_t i = 0; i < k; ++i) {
    const V3 e1 = p[(i + 1) % k] - p[i];
    const V3 e2 = p[(i + 2) % k] - p[(i + 1) % k];
    if (e1.cross(e2).dot(normal) <= 1e-9 * e1.norm() * e2.norm() + 1e-12) return false;
  }
  return true;
}

// Polygons sharing edge a->b (in `poly`) and b->a (in `tri`, a triangle): the merged polygon.
Polygon mergeAt(const Polygon& poly, std::size_t at, int apex) {
  Polygon out(poly.begin(), poly.begin() + static_cast<std::ptrdiff_t>(at) + 1);
  out.push_back(apex);
  out.insert(out.end(), poly.begin() + static_cast<std::ptrdiff_t>(at) + 1, poly.end());
  return out;
}

// Near coplanar: normals within this angle's cosine.
constexpr double kCoplanarCos = 0.985;  // about 10 deg

MeshDefect quads(const TriangleMesh& src, MeshDefect d) {
  d.mesh = src;
  const std::size_t n = src.triangles.size();
  std::vector<V3> nrm(n);
  for (std::size_t i = 0; i < n; ++i) nrm[i] = unitNormal(src, src.triangles[i]);
  // Directed edge -> triangle.
  std::vector<std::pair<std::uint64_t, std::size_t>> directed;
  directed.reserve(n * 3);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = src.triangles[i];
    for (int k = 0; k < 3; ++k) {
      directed.emplace_back((static_cast<std::uint64_t>(static_cast<std::uint32_t>(t[k])) << 32) |
                                static_cast<std::uint32_t>(t[(k + 1) % 3]),
                            i);
    }
  }
  std::sort(directed.begin(), directed.end());
  auto across = [&](int a, int b) -> std::optional<std::size_t> {  // triangle with edge b->a
    const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(b)) << 32) |
                              static_cast<std::uint32_t>(a);
    auto it = std::lower_bound(directed.begin(), directed.end(), std::make_pair(key, std::size_t{0}));
    if (it == directed.end() || it->first != key) return std::nullopt;
    auto next = it + 1;
    if (next != directed.end() && next->first == key) return std::nullopt;  // non-manifold
    return it->second;
  };
  auto apexOf = [&](std::size_t t, int a, int b) {
    for (int k = 0; k < 3; ++k) {
      const int v = src.triangles[t][k];
      if (v != a && v != b) return v;
    }
    return -1;
  };
  auto points = [&](const Polygon& p) {
    std::vector<V3> out;
    for (const int v : p) out.push_back(vertex(src, v));
    return out;
  };
  std::vector<char> used(n, 0);
  std::vector<Polygon> polys;
  std::vector<V3> poly_normal;
  // Quads: each triangle, in order, with its most coplanar free neighbour that makes a convex quad.
  for (std::size_t i = 0; i < n; ++i) {
    if (used[i] != 0) continue;
    const auto& t = src.triangles[i];
    double best = kCoplanarCos;
    std::optional<std::pair<std::size_t, Polygon>> pick;
    for (int k = 0; k < 3; ++k) {
      const auto u = across(t[k], t[(k + 1) % 3]);
      if (!u || *u == i || used[*u] != 0) continue;
      const double dot = nrm[i].dot(nrm[*u]);
      if (dot < best) continue;
      const int apex = apexOf(*u, t[k], t[(k + 1) % 3]);
      if (apex < 0 || apex == t[(k + 2) % 3]) continue;
      const Polygon q = mergeAt(Polygon{t[0], t[1], t[2]}, static_cast<std::size_t>(k), apex);
      if (!convex(points(q), (nrm[i] + nrm[*u]).normalized())) continue;
      best = dot;
      pick = std::make_pair(*u, q);
    }
    if (!pick) continue;
    used[i] = 1;
    used[pick->first] = 1;
    polys.push_back(pick->second);
    poly_normal.push_back((nrm[i] + nrm[pick->first]).normalized());
  }
  // A few pentagons: quads, in the seed's order, grown by a free coplanar neighbouring triangle.
  Rng rng(d.seed);
  std::size_t pentagons = 0;
  for (const std::size_t q : rng.permutation(polys.size())) {
    if (pentagons == 12) break;
    const Polygon p = polys[q];
    for (std::size_t k = 0; k < p.size(); ++k) {
      const int a = p[k];
      const int b = p[(k + 1) % p.size()];
      const auto u = across(a, b);
      if (!u || used[*u] != 0 || nrm[*u].dot(poly_normal[q]) < kCoplanarCos) continue;
      const int apex = apexOf(*u, a, b);
      if (apex < 0 || std::find(p.begin(), p.end(), apex) != p.end()) continue;
      const Polygon g = mergeAt(p, k, apex);
      if (!convex(points(g), poly_normal[q])) continue;
      used[*u] = 1;
      polys[q] = g;
      ++pentagons;
      break;
    }
  }
  std::size_t quad_count = 0;
  for (const Polygon& p : polys) quad_count += p.size() == 4 ? 1 : 0;
  std::size_t tris = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (used[i] == 0) {
      polys.push_back(Polygon{src.triangles[i][0], src.triangles[i][1], src.triangles[i][2]});
      ++tris;
    }
  }
  if (quad_count == 0 || pentagons == 0) cannot(d.kind, "the mesh has no coplanar triangle pairs");
  d.polygons = std::move(polys);
  d.summary = "OBJ of " + withCommas(quad_count) + " quads, " + std::to_string(pentagons) +
              " pentagons and " + withCommas(tris) + " triangles, naming a missing .mtl";
  return d;
}

// ---- writers ---------------------------------------------------------------------------------

std::string plyBytes(const TriangleMesh& m) {
  static_assert(std::endian::native == std::endian::little, "the PLY writer assumes little endian");
  std::ostringstream out;
  out << "ply\nformat binary_little_endian 1.0\ncomment rope mesh defect zoo\n"
      << "element vertex " << m.vertices.size()
      << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << m.triangles.size() << "\nproperty list uchar int vertex_indices\n"
      << "end_header\n";
  std::string s = out.str();
  const std::size_t head = s.size();
  s.resize(head + m.vertices.size() * 12 + m.triangles.size() * 13);
  char* p = s.data() + head;
  for (const auto& v : m.vertices) {
    std::memcpy(p, v.data(), 12);
    p += 12;
  }
  for (const auto& t : m.triangles) {
    *p++ = 3;
    std::memcpy(p, t.data(), 12);
    p += 12;
  }
  return s;
}

std::string objBytes(const TriangleMesh& m, const std::vector<Polygon>& polys, const std::string& name,
                     bool with_mtl) {
  std::string s = "# rope mesh defect zoo\n";
  if (with_mtl) s += "mtllib " + name + ".mtl\n";
  s += "o " + name + "\n";
  for (const auto& v : m.vertices) {
    s.append("v ").append(fmt(v.x())).append(" ").append(fmt(v.y())).append(" ").append(fmt(v.z()));
    s.push_back('\n');
  }
  if (with_mtl) s += "usemtl Rock\n";
  auto face = [&](const auto& idx, std::size_t count) {
    s += "f";
    for (std::size_t k = 0; k < count; ++k) {
      s.push_back(' ');
      s.append(std::to_string(idx[k] + 1));
    }
    s += "\n";
  };
  if (polys.empty()) {
    for (const auto& t : m.triangles) face(t, 3);
  } else {
    for (const auto& p : polys) face(p, p.size());
  }
  return s;
}

std::string daeBytes(const MeshDefect& d, const std::string& name) {
  const bool dup = d.kind == DefectKind::kDupNames;
  const double unit = d.kind == DefectKind::kCentimetresDae ? 0.01 : 1.0;
  std::string s =
      "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
      "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
      "  <asset>\n    <contributor><authoring_tool>rope mesh defect zoo</authoring_tool></contributor>\n";
  s += unit == 1.0 ? "    <unit name=\"meter\" meter=\"1\"/>\n"
                   : "    <unit name=\"centimeter\" meter=\"0.01\"/>\n";
  s += "    <up_axis>Z_UP</up_axis>\n  </asset>\n";
  const std::vector<std::string> suffixes = dup ? std::vector<std::string>{"", "_001"}
                                                : std::vector<std::string>{""};
  if (dup) {
    s += "  <library_cameras>\n";
    for (const auto& x : suffixes) {
      s += "    <camera id=\"Camera" + x + "-camera\" name=\"Camera\">\n"
           "      <optics><technique_common><perspective><xfov sid=\"xfov\">39.6</xfov>"
           "<aspect_ratio>1.778</aspect_ratio><znear sid=\"znear\">0.1</znear>"
           "<zfar sid=\"zfar\">100</zfar></perspective></technique_common></optics>\n"
           "    </camera>\n";
    }
    s += "  </library_cameras>\n  <library_lights>\n";
    for (const auto& x : suffixes) {
      s += "    <light id=\"Light" + x + "-light\" name=\"Light\">\n"
           "      <technique_common><point><color sid=\"color\">1 1 1</color>"
           "<constant_attenuation>1</constant_attenuation><linear_attenuation>0</linear_attenuation>"
           "<quadratic_attenuation>0</quadratic_attenuation></point></technique_common>\n"
           "    </light>\n";
    }
    s += "  </library_lights>\n";
  }
  s += "  <library_effects>\n";
  for (const auto& x : suffixes) {
    s += "    <effect id=\"Rock" + x + "-effect\"><profile_COMMON><technique sid=\"common\"><lambert>"
         "<diffuse><color sid=\"diffuse\">0.5 0.45 0.4 1</color></diffuse></lambert></technique>"
         "</profile_COMMON></effect>\n";
  }
  s += "  </library_effects>\n  <library_materials>\n";
  for (const auto& x : suffixes) {
    s += "    <material id=\"Rock" + x + "-material\" name=\"Rock\"><instance_effect url=\"#Rock" + x +
         "-effect\"/></material>\n";
  }
  s += "  </library_materials>\n  <library_geometries>\n";
  const std::string g = name + "-mesh";
  s += "    <geometry id=\"" + g + "\" name=\"" + name + "\">\n      <mesh>\n";
  s += "        <source id=\"" + g + "-positions\">\n          <float_array id=\"" + g +
       "-positions-array\" count=\"" + std::to_string(d.mesh.vertices.size() * 3) + "\">";
  for (std::size_t i = 0; i < d.mesh.vertices.size(); ++i) {
    const auto& v = d.mesh.vertices[i];
    if (i > 0) s.push_back(' ');
    s.append(fmt(v.x())).append(" ").append(fmt(v.y())).append(" ").append(fmt(v.z()));
  }
  s += "</float_array>\n          <technique_common><accessor source=\"#" + g +
       "-positions-array\" count=\"" + std::to_string(d.mesh.vertices.size()) +
       "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
       "<param name=\"Z\" type=\"float\"/></accessor></technique_common>\n        </source>\n";
  s += "        <vertices id=\"" + g + "-vertices\"><input semantic=\"POSITION\" source=\"#" + g +
       "-positions\"/></vertices>\n";
  const std::size_t split = dup ? d.first_part_triangles : d.mesh.triangles.size();
  for (std::size_t part = 0; part < suffixes.size(); ++part) {
    const std::size_t from = part == 0 ? 0 : split;
    const std::size_t to = part == 0 ? split : d.mesh.triangles.size();
    s += "        <triangles material=\"Rock" + suffixes[part] + "-material\" count=\"" +
         std::to_string(to - from) + "\"><input semantic=\"VERTEX\" source=\"#" + g +
         "-vertices\" offset=\"0\"/><p>";
    for (std::size_t i = from; i < to; ++i) {
      const auto& t = d.mesh.triangles[i];
      if (i > from) s.push_back(' ');
      s.append(std::to_string(t[0])).append(" ").append(std::to_string(t[1])).append(" ");
      s.append(std::to_string(t[2]));
    }
    s += "</p></triangles>\n";
  }
  s += "      </mesh>\n    </geometry>\n  </library_geometries>\n";
  s += "  <library_visual_scenes>\n    <visual_scene id=\"Scene\" name=\"Scene\">\n";
  s += "      <node id=\"" + name + "\" name=\"" + name + "\" type=\"NODE\">\n"
       "        <matrix sid=\"transform\">1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</matrix>\n"
       "        <instance_geometry url=\"#" + g + "\" name=\"" + name +
       "\"><bind_material><technique_common>";
  for (const auto& x : suffixes) {
    s += "<instance_material symbol=\"Rock" + x + "-material\" target=\"#Rock" + x + "-material\"/>";
  }
  s += "</technique_common></bind_material></instance_geometry>\n      </node>\n";
  if (dup) {
    const Eigen::AlignedBox3d b = d.mesh.bounds();
    const V3 c = b.center();
    for (std::size_t k = 0; k < suffixes.size(); ++k) {
      const double x = k == 0 ? b.min().x() : b.max().x();
      const std::string m = "1 0 0 " + fmt(x) + " 0 1 0 " + fmt(c.y()) + " 0 0 1 " + fmt(c.z()) +
                            " 0 0 0 1";
      s += "      <node id=\"Camera" + suffixes[k] + "\" name=\"Camera\" type=\"NODE\">"
           "<matrix sid=\"transform\">" + m + "</matrix><instance_camera url=\"#Camera" +
           suffixes[k] + "-camera\"/></node>\n";
      s += "      <node id=\"Light" + suffixes[k] + "\" name=\"Light\" type=\"NODE\">"
           "<matrix sid=\"transform\">" + m + "</matrix><instance_light url=\"#Light" +
           suffixes[k] + "-light\"/></node>\n";
    }
  }
  s += "    </visual_scene>\n  </library_visual_scenes>\n"
       "  <scene><instance_visual_scene url=\"#Scene\"/></scene>\n</COLLADA>\n";
  return s;
}

std::string jsonString(const std::string& text) {
  std::string s = "\"";
  for (const char ch : text) {
    if (ch == '"' || ch == '\\') {
      s += '\\';
      s += ch;
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(ch));
      s += buf;
    } else {
      s += ch;
    }
  }
  return s + "\"";
}

std::string jsonVec(const V3& v) { return "[" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + "]"; }
std::string csv(const V3& v) { return fmt(v.x()) + "," + fmt(v.y()) + "," + fmt(v.z()); }

}  // namespace

const std::vector<DefectKind>& allDefectKinds() {
  static const std::vector<DefectKind> kinds = {
      DefectKind::kRoofless,    DefectKind::kOpenEnds,       DefectKind::kFloorHole,
      DefectKind::kInsideOut,   DefectKind::kYUp,            DefectKind::kCentimetres,
      DefectKind::kCentimetresDae, DefectKind::kStrayParts,  DefectKind::kDupNames,
      DefectKind::kQuads};
  return kinds;
}

std::string toString(DefectKind kind) {
  switch (kind) {
    case DefectKind::kRoofless: return "roofless";
    case DefectKind::kOpenEnds: return "open-ends";
    case DefectKind::kFloorHole: return "floor-hole";
    case DefectKind::kInsideOut: return "inside-out";
    case DefectKind::kYUp: return "y-up";
    case DefectKind::kCentimetres: return "centimetres";
    case DefectKind::kCentimetresDae: return "centimetres-dae";
    case DefectKind::kStrayParts: return "stray-parts";
    case DefectKind::kDupNames: return "dup-names";
    case DefectKind::kQuads: return "quads";
  }
  return "unknown";
}

std::string describe(DefectKind kind) {
  switch (kind) {
    case DefectKind::kRoofless: return "the roof removed: floor and walls, open at the top (PLY)";
    case DefectKind::kOpenEnds: return "the drift ends cut open (PLY)";
    case DefectKind::kFloorHole: return "a hole in the floor, the only opening (PLY)";
    case DefectKind::kInsideOut: return "every triangle reversed (PLY)";
    case DefectKind::kYUp: return "+y up, untagged (OBJ)";
    case DefectKind::kCentimetres: return "centimetres, untagged (PLY)";
    case DefectKind::kCentimetresDae: return "centimetres, tagged <unit meter=\"0.01\"> (COLLADA)";
    case DefectKind::kStrayParts: return "small disconnected parts in, under and past the stope (PLY)";
    case DefectKind::kDupNames: return "cameras, lights and materials sharing names (COLLADA)";
    case DefectKind::kQuads: return "quads and pentagons, a missing .mtl (OBJ)";
  }
  return "unknown";
}

DefectKind parseDefectKind(const std::string& text, const std::string& field) {
  std::string names;
  for (const DefectKind k : allDefectKinds()) {
    if (toString(k) == text) return k;
    names += (names.empty() ? "" : ", ") + toString(k);
  }
  throw InputError("", field, text, "unknown defect (known: " + names + ")");
}

std::string defectExtension(DefectKind kind) {
  switch (kind) {
    case DefectKind::kYUp:
    case DefectKind::kQuads: return ".obj";
    case DefectKind::kCentimetresDae:
    case DefectKind::kDupNames: return ".dae";
    default: return ".ply";
  }
}

MeshDefect makeDefect(const TriangleMesh& source, DefectKind kind, std::uint64_t seed) {
  if (source.triangles.empty()) throw InputError("", "--env", "", "the source mesh has no triangles");
  MeshDefect d;
  d.kind = kind;
  d.seed = seed;
  switch (kind) {
    case DefectKind::kRoofless: return roofless(source, std::move(d));
    case DefectKind::kOpenEnds: return openEnds(source, std::move(d));
    case DefectKind::kFloorHole: return floorHole(source, std::move(d));
    case DefectKind::kInsideOut: return insideOut(source, std::move(d));
    case DefectKind::kYUp: return yUp(source, std::move(d));
    case DefectKind::kCentimetres: return centimetres(source, std::move(d), false);
    case DefectKind::kCentimetresDae: return centimetres(source, std::move(d), true);
    case DefectKind::kStrayParts: return strayParts(source, std::move(d));
    case DefectKind::kDupNames: return dupNames(source, std::move(d));
    case DefectKind::kQuads: return quads(source, std::move(d));
  }
  cannot(kind, "unknown defect");
}

std::string defectSidecarJson(const MeshDefect& d, const DefectSource& source,
                              const std::string& mesh_file_name) {
  std::vector<std::pair<std::string, std::string>> opts;  // key, JSON value
  std::vector<std::string> flags;
  const MeshOptions& o = d.options;
  if (o.up_axis != UpAxis::kZ) {
    opts.emplace_back("up_axis", jsonString(toString(o.up_axis)));
    flags.insert(flags.end(), {"--up-axis", toString(o.up_axis)});
  }
  if (o.flip_winding != FlipWinding::kFalse) {
    opts.emplace_back("flip_winding", jsonString(toString(o.flip_winding)));
    flags.insert(flags.end(), {"--flip-winding", toString(o.flip_winding)});
  }
  if (o.scale != 1.0) {
    opts.emplace_back("scale", fmt(o.scale));
    flags.insert(flags.end(), {"--mesh-scale", fmt(o.scale)});
  }
  if (o.min_component_triangles > 0) {
    opts.emplace_back("min_component_triangles", std::to_string(o.min_component_triangles));
    flags.insert(flags.end(), {"--min-component-triangles", std::to_string(o.min_component_triangles)});
  }
  std::string s = "{\n";
  s += "  \"kind\": " + jsonString(toString(d.kind)) + ",\n";
  s += "  \"seed\": " + std::to_string(d.seed) + ",\n";
  s += "  \"source\": {\"world\": " + jsonString(source.world) +
       ", \"world_seed\": " + std::to_string(source.world_seed) +
       ", \"resolution_m\": " + fmt(source.resolution_m) + "},\n";
  s += "  \"mesh\": " + jsonString(mesh_file_name) + ",\n";
  s += "  \"format\": " + jsonString(defectExtension(d.kind).substr(1)) + ",\n";
  s += "  \"description\": " + jsonString(describe(d.kind)) + ",\n";
  s += "  \"summary\": " + jsonString(d.summary) + ",\n";
  s += "  \"triangles\": " + std::to_string(d.mesh.triangles.size()) + ",\n";
  s += "  \"removed_triangles\": " + std::to_string(d.removed_triangles) + ",\n";
  s += "  \"added_components\": " + std::to_string(d.added_components) + ",\n";
  s += "  \"mesh_options\": {";
  for (std::size_t i = 0; i < opts.size(); ++i) {
    s += (i == 0 ? "" : ", ") + jsonString(opts[i].first) + ": " + opts[i].second;
  }
  s += "},\n  \"region\": ";
  if (d.region) {
    std::vector<std::string> parts;
    if (d.region->min) {
      parts.push_back("\"min\": " + jsonVec(*d.region->min));
      flags.insert(flags.end(), {"--region-min", csv(*d.region->min)});
    }
    if (d.region->max) {
      parts.push_back("\"max\": " + jsonVec(*d.region->max));
      flags.insert(flags.end(), {"--region-max", csv(*d.region->max)});
    }
    if (d.region->floor_z) {
      parts.push_back("\"floor_z\": " + fmt(*d.region->floor_z));
      flags.insert(flags.end(), {"--floor-z", fmt(*d.region->floor_z)});
    }
    if (d.region->ceiling_z) {
      parts.push_back("\"ceiling_z\": " + fmt(*d.region->ceiling_z));
      flags.insert(flags.end(), {"--ceiling-z", fmt(*d.region->ceiling_z)});
    }
    s += "{";
    for (std::size_t i = 0; i < parts.size(); ++i) s += (i == 0 ? "" : ", ") + parts[i];
    s += "}";
  } else {
    s += "null";
  }
  s += ",\n  \"propose_flags\": [";
  for (std::size_t i = 0; i < flags.size(); ++i) s += (i == 0 ? "" : ", ") + jsonString(flags[i]);
  s += "]\n}\n";
  return s;
}

std::string defectMeshBytes(const MeshDefect& d, const std::string& name) {
  switch (d.kind) {
    case DefectKind::kYUp: return objBytes(d.mesh, {}, name, false);
    case DefectKind::kQuads: return objBytes(d.mesh, d.polygons, name, true);
    case DefectKind::kCentimetresDae:
    case DefectKind::kDupNames: return daeBytes(d, name);
    default: return plyBytes(d.mesh);
  }
}

DefectFiles writeDefect(const MeshDefect& d, const DefectSource& source, const std::string& dir,
                        const std::string& name) {
  const std::filesystem::path folder(dir);
  const std::string mesh_name = name + defectExtension(d.kind);
  const std::string sidecar_name = name + ".defect.json";
  removeStaleOutputs(folder, {mesh_name.c_str(), sidecar_name.c_str()});
  DefectFiles files{(folder / mesh_name).string(), (folder / sidecar_name).string()};
  const std::string bytes = defectMeshBytes(d, name);
  writeFileAtomically(files.mesh, [&](std::ostream& out) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
  const std::string json = defectSidecarJson(d, source, mesh_name);
  writeFileAtomically(files.sidecar, [&](std::ostream& out) {
    out.write(json.data(), static_cast<std::streamsize>(json.size()));
  });
  return files;
}

}  // namespace rope::sim
