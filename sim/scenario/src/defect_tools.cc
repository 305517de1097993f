#include "defect_tools.h"

#include "rope/sim/core/errors.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace rope::sim::defects {

V3 vertex(const TriangleMesh& m, int i) {
  return m.vertices[static_cast<std::size_t>(i)].cast<double>();
}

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
    out.triangles.emplace_back(map[static_cast<std::size_t>(t[0])],
                               map[static_cast<std::size_t>(t[1])],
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
  const auto largest =
      static_cast<int>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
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
  r.min =
      V3(roundDown(b.min().x() - 1.0), roundDown(b.min().y() - 1.0), roundDown(b.min().z() - 1.0));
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

}  // namespace rope::sim::defects
