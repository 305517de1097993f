// What the mesh defect zoo's files share: the seeded choices, the geometry of one mesh's
// triangles, number formatting, and the makers and writers of each kind.
#pragma once

#include "rope/sim/scenario/mesh_defects.h"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

namespace rope::sim::defects {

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

V3 vertex(const TriangleMesh& m, int i);
V3 centroid(const TriangleMesh& m, const Eigen::Vector3i& t);
// (b-a)x(c-a): faces the free space; its norm is twice the area.
V3 areaNormal(const TriangleMesh& m, const Eigen::Vector3i& t);
V3 unitNormal(const TriangleMesh& m, const Eigen::Vector3i& t);
double minZ(const TriangleMesh& m, const Eigen::Vector3i& t);
std::uint64_t edgeKey(int a, int b);
// Triangles that share an undirected edge with each triangle (a sorted edge list, no hashing,
// so the order is fixed).
std::vector<std::vector<std::size_t>> edgeNeighbours(const TriangleMesh& m);
// The vertices on edges used by one triangle only.
std::vector<int> boundaryVertices(const TriangleMesh& m);
// The mesh without the triangles marked in `remove`, and without the vertices no triangle uses
// (vertex order kept), so that bounds() describes what is left.
TriangleMesh withoutTriangles(const TriangleMesh& m, const std::vector<char>& remove);
// Marks, in addition, every triangle outside the largest edge-connected piece of what is left:
// the fragments a cut leaves (a generated world is one piece, so they are the cut's doing).
void markFragments(const TriangleMesh& m, std::vector<char>& remove);
std::size_t countMarked(const std::vector<char>& marks);
// Rounded to 0.1 m: down (towards -inf) or up.
double roundDown(double v);
double roundUp(double v);
// A region box: the mesh's bounds padded by 1 m (rounded outwards), for the sides that are not
// openings.
DefectRegion paddedBox(const TriangleMesh& m);

// ---- text ------------------------------------------------------------------------------------

// Shortest round trip (std::to_chars), no locale.
std::string fmt(double v);
std::string fmt(float v);
// 1234567 -> "1,234,567".
std::string withCommas(std::size_t n);
// Throws the InputError that says `kind` cannot be made from this mesh.
[[noreturn]] void cannot(DefectKind kind, const std::string& why);

// ---- the kinds: cuts (defect_cuts.cc) --------------------------------------------------------

MeshDefect roofless(const TriangleMesh& src, MeshDefect d);
MeshDefect openEnds(const TriangleMesh& src, MeshDefect d);
MeshDefect floorHole(const TriangleMesh& src, MeshDefect d);
MeshDefect insideOut(const TriangleMesh& src, MeshDefect d);
MeshDefect yUp(const TriangleMesh& src, MeshDefect d);
MeshDefect centimetres(const TriangleMesh& src, MeshDefect d, bool tagged);

// ---- the kinds: additions and regroupings (defect_additions.cc) ------------------------------

MeshDefect strayParts(const TriangleMesh& src, MeshDefect d);
MeshDefect dupNames(const TriangleMesh& src, MeshDefect d);
MeshDefect quads(const TriangleMesh& src, MeshDefect d);

}  // namespace rope::sim::defects
