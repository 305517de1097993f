#include "defect_tools.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

// The defects that add to the mesh (stray parts) or regroup its triangles (two named parts,
// quads and pentagons).

namespace rope::sim::defects {
namespace {

// A closed body of rock standing in free space: its triangles face outwards.
void appendBody(TriangleMesh& m, const std::vector<V3>& verts,
                const std::vector<Eigen::Vector3i>& tris) {
  const int base = static_cast<int>(m.vertices.size());
  V3 centre = V3::Zero();
  for (const V3& v : verts) centre += v;
  centre /= static_cast<double>(verts.size());
  for (const V3& v : verts) m.vertices.push_back(v.cast<float>());
  for (const auto& t : tris) {
    const V3 a = verts[static_cast<std::size_t>(t[0])];
    const V3 nrm = (verts[static_cast<std::size_t>(t[1])] - a)
                       .cross(verts[static_cast<std::size_t>(t[2])] - a);
    const V3 mid =
        (a + verts[static_cast<std::size_t>(t[1])] + verts[static_cast<std::size_t>(t[2])]) / 3.0;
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
  const std::vector<Eigen::Vector3i> t = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},
                                          {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                                          {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  appendBody(m, v, t);
}

// An icosahedron split once (80 triangles), each corner's radius jittered by up to 25%.
void appendChunk(TriangleMesh& m, const V3& centre, double radius, Rng& rng) {
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<V3> v = {{-1, p, 0},  {1, p, 0},  {-1, -p, 0}, {1, -p, 0}, {0, -1, p},  {0, 1, p},
                       {0, -1, -p}, {0, 1, -p}, {p, 0, -1},  {p, 0, 1},  {-p, 0, -1}, {-p, 0, 1}};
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

// The mesh's directed edges, sorted, to find the triangle across an edge.
class EdgeIndex {
 public:
  explicit EdgeIndex(const TriangleMesh& m) : m_(m) {
    const std::size_t n = m.triangles.size();
    directed_.reserve(n * 3);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& t = m.triangles[i];
      for (int k = 0; k < 3; ++k) {
        directed_.emplace_back(
            (static_cast<std::uint64_t>(static_cast<std::uint32_t>(t[k])) << 32) |
                static_cast<std::uint32_t>(t[(k + 1) % 3]),
            i);
      }
    }
    std::sort(directed_.begin(), directed_.end());
  }

  // The triangle with edge b->a, if there is exactly one.
  std::optional<std::size_t> across(int a, int b) const {
    const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(b)) << 32) |
                              static_cast<std::uint32_t>(a);
    auto it =
        std::lower_bound(directed_.begin(), directed_.end(), std::make_pair(key, std::size_t{0}));
    if (it == directed_.end() || it->first != key) return std::nullopt;
    auto next = it + 1;
    if (next != directed_.end() && next->first == key) return std::nullopt;  // non-manifold
    return it->second;
  }

  // Triangle t's corner that is neither a nor b (-1 for none).
  int apexOf(std::size_t t, int a, int b) const {
    for (int k = 0; k < 3; ++k) {
      const int v = m_.triangles[t][k];
      if (v != a && v != b) return v;
    }
    return -1;
  }

  std::vector<V3> points(const Polygon& p) const {
    std::vector<V3> out;
    for (const int v : p) out.push_back(vertex(m_, v));
    return out;
  }

 private:
  const TriangleMesh& m_;
  std::vector<std::pair<std::uint64_t, std::size_t>> directed_;
};

// The polygons made so far, each one's normal, and the triangles they use.
struct Merged {
  std::vector<char> used;
  std::vector<Polygon> polys;
  std::vector<V3> poly_normal;
};

// Quads: each triangle, in order, with its most coplanar free neighbour that makes a convex quad.
void pairIntoQuads(const TriangleMesh& src, const std::vector<V3>& nrm, const EdgeIndex& edges,
                   Merged& g) {
  const std::size_t n = src.triangles.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (g.used[i] != 0) continue;
    const auto& t = src.triangles[i];
    double best = kCoplanarCos;
    std::optional<std::pair<std::size_t, Polygon>> pick;
    for (int k = 0; k < 3; ++k) {
      const auto u = edges.across(t[k], t[(k + 1) % 3]);
      if (!u || *u == i || g.used[*u] != 0) continue;
      const double dot = nrm[i].dot(nrm[*u]);
      if (dot < best) continue;
      const int apex = edges.apexOf(*u, t[k], t[(k + 1) % 3]);
      if (apex < 0 || apex == t[(k + 2) % 3]) continue;
      const Polygon q = mergeAt(Polygon{t[0], t[1], t[2]}, static_cast<std::size_t>(k), apex);
      if (!convex(edges.points(q), (nrm[i] + nrm[*u]).normalized())) continue;
      best = dot;
      pick = std::make_pair(*u, q);
    }
    if (!pick) continue;
    g.used[i] = 1;
    g.used[pick->first] = 1;
    g.polys.push_back(pick->second);
    g.poly_normal.push_back((nrm[i] + nrm[pick->first]).normalized());
  }
}

// A few pentagons: quads, in the seed's order, grown by a free coplanar neighbouring triangle.
// Returns how many.
std::size_t growPentagons(const std::vector<V3>& nrm, const EdgeIndex& edges, Rng& rng, Merged& g) {
  std::size_t pentagons = 0;
  for (const std::size_t q : rng.permutation(g.polys.size())) {
    if (pentagons == 12) break;
    const Polygon p = g.polys[q];
    for (std::size_t k = 0; k < p.size(); ++k) {
      const int a = p[k];
      const int b = p[(k + 1) % p.size()];
      const auto u = edges.across(a, b);
      if (!u || g.used[*u] != 0 || nrm[*u].dot(g.poly_normal[q]) < kCoplanarCos) continue;
      const int apex = edges.apexOf(*u, a, b);
      if (apex < 0 || std::find(p.begin(), p.end(), apex) != p.end()) continue;
      const Polygon grown = mergeAt(p, k, apex);
      if (!convex(edges.points(grown), g.poly_normal[q])) continue;
      g.used[*u] = 1;
      g.polys[q] = grown;
      ++pentagons;
      break;
    }
  }
  return pentagons;
}

}  // namespace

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
    // z, y, x in statements of their own: a constructor's argument order is unspecified.
    const double hz = rng.uniform(0.3, 0.8);
    const double hy = rng.uniform(0.3, 0.8);
    const V3 half(rng.uniform(0.3, 0.8), hy, hz);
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
  d.summary = "added " + std::to_string(d.added_components) +
              " stray parts: " + std::to_string(chunks) + " rock chunks on the floor, " +
              std::to_string(boxes) + " boxes in the rock under it, " + std::to_string(beams) +
              " beams sticking out past " + "both ends along " + static_cast<char>('x' + axis);
  return d;
}

MeshDefect dupNames(const TriangleMesh& src, MeshDefect d) {
  // Two meshes, one per material: the triangles below the median centroid height, then the rest.
  const std::size_t n = src.triangles.size();
  std::vector<double> z(n);
  for (std::size_t i = 0; i < n; ++i) z[i] = centroid(src, src.triangles[i]).z();
  std::vector<double> sorted = z;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n / 2),
                   sorted.end());
  const double median = sorted[n / 2];
  d.mesh.vertices = src.vertices;
  for (std::size_t i = 0; i < n; ++i) {
    if (z[i] < median) d.mesh.triangles.push_back(src.triangles[i]);
  }
  d.first_part_triangles = d.mesh.triangles.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!(z[i] < median)) d.mesh.triangles.push_back(src.triangles[i]);
  }
  d.summary =
      "COLLADA with two cameras named Camera, two lights named Light and two materials "
      "named Rock (distinct ids, as Blender and Gazebo write them)";
  return d;
}

MeshDefect quads(const TriangleMesh& src, MeshDefect d) {
  d.mesh = src;
  const std::size_t n = src.triangles.size();
  std::vector<V3> nrm(n);
  for (std::size_t i = 0; i < n; ++i) nrm[i] = unitNormal(src, src.triangles[i]);
  const EdgeIndex edges(src);
  Merged g;
  g.used.assign(n, 0);
  pairIntoQuads(src, nrm, edges, g);
  Rng rng(d.seed);
  const std::size_t pentagons = growPentagons(nrm, edges, rng, g);
  std::vector<Polygon>& polys = g.polys;
  std::size_t quad_count = 0;
  for (const Polygon& p : polys) quad_count += p.size() == 4 ? 1 : 0;
  std::size_t tris = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (g.used[i] == 0) {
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

}  // namespace rope::sim::defects
