#include "defect_tools.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

// The defects that cut the mesh open (the roof, the drift ends, a hole in the floor) or change
// its frame (inside out, y up, centimetres).

namespace rope::sim::defects {
namespace {

// A triangle faces down when its unit normal's z is below this (within 60 deg of straight down).
constexpr double kDownNz = -0.5;
// An edge-connected patch of down-facing triangles is a roof when its area is at least this.
constexpr double kRoofPatchArea_m2 = 4.0;

// A drift end is a horizontal extreme of the mesh whose last 1.2 m is narrower than this.
constexpr double kEndMaxWidth_m = 10.0;
constexpr double kEndCut_m = 1.2;

constexpr double kHoleRadius_m = 1.2;

}  // namespace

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

}  // namespace rope::sim::defects
