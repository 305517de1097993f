#include "rope/sim/mesh_inspection.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <numeric>
#include <sstream>
#include <utility>

namespace rope::sim {
namespace {

int findRoot(std::vector<int>& parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

std::string fmt(double v, int precision = 2) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(precision);
  s << v;
  return s.str();
}

std::string vec(const Eigen::Vector3d& v, int precision = 2) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(precision);
  s << '[' << v.x() << ", " << v.y() << ", " << v.z() << ']';
  return s.str();
}

bool isCollada(const std::string& file) {
  std::string ext = std::filesystem::path(file).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".dae";
}

}  // namespace

std::size_t weldVertices(TriangleMesh& mesh) {
  const std::size_t n = mesh.vertices.size();
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  const auto less = [&](int a, int b) {
    const auto& p = mesh.vertices[a];
    const auto& q = mesh.vertices[b];
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    if (p.z() != q.z()) return p.z() < q.z();
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  // Each vertex's representative: the lowest index with the same coordinates.
  std::vector<int> rep(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool same = i > 0 && mesh.vertices[order[i]] == mesh.vertices[order[i - 1]];
    rep[order[i]] = same ? rep[order[i - 1]] : order[i];
  }
  std::vector<int> index(n, -1);
  std::vector<Eigen::Vector3f> kept;
  kept.reserve(n);
  for (std::size_t v = 0; v < n; ++v) {
    if (rep[v] == static_cast<int>(v)) {
      index[v] = static_cast<int>(kept.size());
      kept.push_back(mesh.vertices[v]);
    }
  }
  for (auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) t[k] = index[rep[t[k]]];
  }
  const std::size_t merged = n - kept.size();
  mesh.vertices = std::move(kept);
  return merged;
}

std::vector<int> triangleComponents(const TriangleMesh& mesh, int& count) {
  const int n = static_cast<int>(mesh.triangles.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  // Every (undirected edge, triangle) pair, sorted by edge: triangles sharing an edge are joined.
  std::vector<std::pair<std::uint64_t, int>> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (int i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(t[k]);
      const auto b = static_cast<std::uint32_t>(t[(k + 1) % 3]);
      if (a == b) continue;
      edges.emplace_back((static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b), i);
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t j = 1; j < edges.size(); ++j) {
    if (edges[j].first != edges[j - 1].first) continue;
    const int ra = findRoot(parent, edges[j].second);
    const int rb = findRoot(parent, edges[j - 1].second);
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
  }
  // Number the roots by size (descending), ties by the lowest triangle.
  std::vector<int> root(n);
  std::vector<int> size(n, 0);
  for (int i = 0; i < n; ++i) {
    root[i] = findRoot(parent, i);
    ++size[root[i]];
  }
  std::vector<int> roots;
  for (int i = 0; i < n; ++i) {
    if (root[i] == i) roots.push_back(i);
  }
  std::stable_sort(roots.begin(), roots.end(), [&](int a, int b) { return size[a] > size[b]; });
  std::vector<int> label(n, -1);
  for (std::size_t k = 0; k < roots.size(); ++k) label[roots[k]] = static_cast<int>(k);
  std::vector<int> out(n);
  for (int i = 0; i < n; ++i) out[i] = label[root[i]];
  count = static_cast<int>(roots.size());
  return out;
}

double signedVolume_m3(const TriangleMesh& mesh, const Eigen::Vector3d& reference) {
  double six_v = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>() - reference;
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>() - reference;
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>() - reference;
    six_v += a.dot(b.cross(c));
  }
  return -six_v / 6.0;
}

const char* toString(MeshOrientation orientation) {
  switch (orientation) {
    case MeshOrientation::kFacesFreeSpace: return "faces-free-space";
    case MeshOrientation::kFacesRock: return "faces-rock";
    case MeshOrientation::kUndetermined: return "undetermined";
  }
  return "undetermined";
}

namespace {

// The phases of inspectMesh.

// Components, with their own topology and volume, largest first as triangleComponents numbers them.
void inspectComponents(const TriangleMesh& mesh, MeshInspection& r) {
  int count = 0;
  const std::vector<int> comp = triangleComponents(mesh, count);
  std::vector<TriangleMesh> parts(static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    parts[comp[i]].triangles.push_back(mesh.triangles[i]);
  }
  for (auto& part : parts) {
    MeshComponent c;
    c.triangles = part.triangles.size();
    for (const auto& t : part.triangles) {
      const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
      const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
      const Eigen::Vector3d cc = mesh.vertices[t[2]].cast<double>();
      c.bounds.extend(a);
      c.bounds.extend(b);
      c.bounds.extend(cc);
      c.area_m2 += 0.5 * (b - a).cross(cc - a).norm();
    }
    const Eigen::Vector3d centre = c.bounds.center();
    double six_v = 0.0;
    for (const auto& t : part.triangles) {
      const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>() - centre;
      const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>() - centre;
      const Eigen::Vector3d cc = mesh.vertices[t[2]].cast<double>() - centre;
      six_v += a.dot(b.cross(cc));
    }
    c.signed_volume_m3 = -six_v / 6.0;
    const MeshTopology topo = analyseTopology(part);  // reads the triangles only
    c.boundary_edges = topo.boundary_edges;
    c.closed = topo.closed();
    r.area_m2 += c.area_m2;
    r.components.push_back(c);
    part = TriangleMesh{};
  }
}

// Orientation: the signed volume about two references; for a closed mesh they agree exactly,
// for an open one they differ by the flux through the holes.
void judgeOrientation(const TriangleMesh& mesh, MeshInspection& r) {
  if (!r.bounds.isEmpty()) {
    r.signed_volume_m3 = signedVolume_m3(mesh, r.bounds.center());
    r.signed_volume_corner_m3 = signedVolume_m3(mesh, r.bounds.min());
  }
  const double v0 = r.signed_volume_m3, v1 = r.signed_volume_corner_m3;
  const double spread = std::abs(v0 - v1);
  const bool same_sign = (v0 > 0.0) == (v1 > 0.0) && v0 != 0.0 && v1 != 0.0;
  if (same_sign && spread < 0.5 * std::min(std::abs(v0), std::abs(v1))) {
    r.orientation = v0 > 0.0 ? MeshOrientation::kFacesFreeSpace : MeshOrientation::kFacesRock;
  }
}

// Up axis: a flat mine's thinnest extent is vertical.
void hintUpAxis(MeshInspection& r) {
  if (!r.bounds.isEmpty()) {
    std::array<int, 3> axes = {0, 1, 2};
    std::sort(axes.begin(), axes.end(),
              [&](int a, int b) { return r.extents_m[a] < r.extents_m[b]; });
    if (r.extents_m[axes[0]] < 0.5 * r.extents_m[axes[1]]) {
      r.thinnest_axis = static_cast<char>('x' + axes[0]);
      r.up_axis_disagrees = axes[0] != 2;
    }
  }
}

// What separates the stray components from the kept ones, for the option that drops them.
struct StraySizes {
  std::size_t smallest_kept_triangles = static_cast<std::size_t>(-1);
  double largest_stray_diagonal = 0.0;
  double smallest_kept_diagonal = std::numeric_limits<double>::infinity();
};

// Stray components: under 1% of the largest one's triangles, or under a tenth of its size.
StraySizes findStrays(MeshInspection& r) {
  StraySizes z;
  if (!r.components.empty()) {
    const double largest = static_cast<double>(r.components.front().triangles);
    const double size = r.components.front().bounds.diagonal().norm();
    for (std::size_t k = 1; k < r.components.size(); ++k) {
      const auto& c = r.components[k];
      const double diagonal = c.bounds.diagonal().norm();
      if (static_cast<double>(c.triangles) < 0.01 * largest || diagonal < 0.1 * size) {
        ++r.stray_components;
        r.stray_triangles += c.triangles;
        r.largest_stray_triangles = std::max(r.largest_stray_triangles, c.triangles);
        z.largest_stray_diagonal = std::max(z.largest_stray_diagonal, diagonal);
      } else {
        z.smallest_kept_triangles = std::min(z.smallest_kept_triangles, c.triangles);
        z.smallest_kept_diagonal = std::min(z.smallest_kept_diagonal, diagonal);
      }
    }
  }
  return z;
}

// The findings, each with the option that fixes it (into r.suggested).
void upAxisFinding(MeshInspection& r, const std::string& name, const std::string& file) {
  if (r.up_axis_disagrees) {
    const char axis = *r.thinnest_axis;
    const bool collada = isCollada(file);
    std::string up;
    if (collada && axis == 'y') {
      up = "-y";
      r.findings.push_back(
          name + ": the mine is flat along its y axis (" + fmt(r.extents_m.y()) + " m of " +
          vec(r.extents_m) + "): the file's COLLADA <up_axis> tag (Y_UP, which loadMesh turns to "
          "Z up) disagrees with its data, which is Z up; set mesh_options.up_axis: -y to undo the "
          "turn");
    } else {
      up = std::string(1, axis);
      r.findings.push_back(
          name + ": the mine is flat along its " + std::string(1, axis) + " axis (" +
          fmt(r.extents_m[axis - 'x']) + " m of " + vec(r.extents_m) +
          "), so that axis is vertical, not z; set mesh_options.up_axis: " + up +
          " (or -" + up + " if the mine then comes out upside down)");
    }
    r.suggested.up_axis = parseUpAxis(up);
  }
}

void orientationFindings(MeshInspection& r, const std::string& name) {
  const double v0 = r.signed_volume_m3, v1 = r.signed_volume_corner_m3;
  const bool inconsistent = r.topology.inconsistent_edges > 0;
  if (r.orientation == MeshOrientation::kFacesRock) {
    r.findings.push_back(name + ": the triangles face the rock (inside-out: signed volume " +
                         fmt(v0, 1) + " m^3, rope wants them to face the free space); set "
                         "mesh_options.flip_winding: " + (r.closed ? "true" : "auto"));
    r.suggested.flip_winding = r.closed ? FlipWinding::kTrue : FlipWinding::kAuto;
  } else if (r.orientation == MeshOrientation::kUndetermined) {
    r.findings.push_back(name + ": the orientation cannot be told from the signed volume (" +
                         fmt(v0, 1) + " m^3 about the centre, " + fmt(v1, 1) +
                         " m^3 about the lowest corner: the mesh is too open); set "
                         "mesh_options.flip_winding: auto to orient it by the winding number at "
                         "the scenario's home, route and mission_end");
    r.suggested.flip_winding = FlipWinding::kAuto;
  }
  if (inconsistent) {
    r.findings.push_back(name + ": " + std::to_string(r.topology.inconsistent_edges) +
                         " edges join triangles wound in opposite directions; set "
                         "mesh_options.flip_winding: auto to orient them consistently");
    r.suggested.flip_winding = FlipWinding::kAuto;
  }
}

void strayFinding(MeshInspection& r, const std::string& name, const StraySizes& z) {
  if (r.stray_components > 0) {
    // Drop them by triangle count when that separates them from every kept component, else by
    // size.
    std::string option;
    if (r.largest_stray_triangles < z.smallest_kept_triangles) {
      r.suggested.min_component_triangles = r.largest_stray_triangles + 1;
      option = "mesh_options.min_component_triangles: " +
               std::to_string(r.suggested.min_component_triangles);
    } else {
      const double cut = std::isfinite(z.smallest_kept_diagonal)
                             ? 0.5 * (z.largest_stray_diagonal + z.smallest_kept_diagonal)
                             : z.largest_stray_diagonal * 1.1 + 0.01;
      r.suggested.min_component_size_m = std::ceil(cut * 100.0) / 100.0;
      option = "mesh_options.min_component_size_m: " + fmt(r.suggested.min_component_size_m);
    }
    r.findings.push_back(name + ": " + std::to_string(r.stray_components) +
                         " stray components (" + std::to_string(r.stray_triangles) +
                         " triangles, each under 1% of the largest component's " +
                         std::to_string(r.components.front().triangles) +
                         " triangles or a tenth of its size); set " + option + " to drop them");
  }
}

void openFinding(MeshInspection& r, const std::string& name) {
  if (!r.closed) {
    r.findings.push_back(
        name + ": the mesh is open (" + std::to_string(r.topology.boundary_edges) +
        " boundary edges, " + std::to_string(r.topology.nonmanifold_edges) +
        " non-manifold edges): rope's free space is |winding number| > 1/2, which holds across "
        "small holes; set region: {min: [...], max: [...]} (or floor_z / ceiling_z) to close "
        "what the mesh leaves open, so that rays and flights through an opening stop at it");
    r.suggest_region = true;
    const Eigen::Vector3d lo = (r.bounds.min() / 0.1).array().floor() * 0.1;
    const Eigen::Vector3d hi = (r.bounds.max() / 0.1).array().ceil() * 0.1;
    r.suggested_region = Eigen::AlignedBox3d(lo, hi);
  }
}

}  // namespace

MeshInspection inspectMesh(const TriangleMesh& loaded, const std::string& file) {
  MeshInspection r;
  r.file = file;
  r.triangles = loaded.triangles.size();
  r.vertices = loaded.vertices.size();
  TriangleMesh mesh = loaded;
  weldVertices(mesh);
  r.welded_vertices = mesh.vertices.size();
  r.bounds = mesh.bounds();
  if (!r.bounds.isEmpty()) r.extents_m = r.bounds.sizes();
  r.topology = analyseTopology(mesh);
  r.closed = r.topology.closed();
  const std::string name = file.empty() ? "the mesh" : file;
  inspectComponents(mesh, r);
  judgeOrientation(mesh, r);
  hintUpAxis(r);
  const StraySizes strays = findStrays(r);
  upAxisFinding(r, name, file);
  orientationFindings(r, name);
  strayFinding(r, name, strays);
  openFinding(r, name);
  return r;
}

std::string suggestedYaml(const MeshInspection& r) {
  std::ostringstream y;
  const MeshOptions& o = r.suggested;
  if (!o.identity()) {
    y << "mesh_options:\n";
    if (o.up_axis != UpAxis::kZ) y << "  up_axis: " << toString(o.up_axis) << "\n";
    if (o.flip_winding != FlipWinding::kFalse) {
      y << "  flip_winding: " << toString(o.flip_winding) << "\n";
    }
    if (o.min_component_triangles > 0) {
      y << "  min_component_triangles: " << o.min_component_triangles << "\n";
    }
    if (o.min_component_size_m > 0.0) {
      y << "  min_component_size_m: " << fmt(o.min_component_size_m) << "\n";
    }
  }
  if (r.suggest_region) {
    // The region is in the frame after the options: turn the bounds with the up axis.
    Eigen::AlignedBox3d box;
    const Eigen::Matrix3d rot = upAxisRotation(o.up_axis);
    for (int c = 0; c < 8; ++c) {
      box.extend(rot * r.suggested_region.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
    }
    y << "region:\n  min: " << vec(box.min(), 1) << "\n  max: " << vec(box.max(), 1) << "\n";
  }
  return y.str();
}

}  // namespace rope::sim
