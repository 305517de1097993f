#include "rope/sim/mesh/mesh_inspection.h"

#include "mesh_inspection_util.h"
#include "passage_width.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <utility>

namespace rope::sim {

using inspection::axisAlong;
using inspection::findRoot;
using inspection::fmt;
using inspection::unit;
using inspection::vec;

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
    case MeshOrientation::kFacesFreeSpace:
      return "faces-free-space";
    case MeshOrientation::kFacesRock:
      return "faces-rock";
    case MeshOrientation::kUndetermined:
      return "undetermined";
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

// The flatness rule, kept on its own in the report: a flat mine's thinnest extent is vertical.
void flatnessRule(MeshInspection& r) {
  if (!r.bounds.isEmpty()) {
    std::array<int, 3> axes = {0, 1, 2};
    std::sort(axes.begin(), axes.end(),
              [&](int a, int b) { return r.extents_m[a] < r.extents_m[b]; });
    if (r.extents_m[axes[0]] < 0.5 * r.extents_m[axes[1]]) {
      r.thinnest_axis = static_cast<char>('x' + axes[0]);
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

// What the file's tag says, in words, and what loadMesh made of it.
std::string tagWords(const MeshFileTag& tag) {
  if (tag.format.empty()) return "the file";
  if (!tag.can_tag) {
    return "the " + tag.format +
           " file says nothing of its up axis (the format has no tag; "
           "loadMesh takes z as up)";
  }
  if (tag.format == "COLLADA") {
    const std::string said = tag.up_axis.empty() ? "no <up_axis> (COLLADA's default, Y_UP)"
                                                 : "<up_axis>" + tag.up_axis + "</up_axis>";
    return "the COLLADA file says " + said + ", which loadMesh follows to make the data Z up";
  }
  return tag.up_axis.empty()
             ? "the " + tag.format + " file says nothing of its up axis (loadMesh takes z)"
             : "the " + tag.format + " file says its up axis is " + tag.up_axis +
                   ", which loadMesh follows to make the data Z up";
}

// The findings, each with the option that fixes it (into `fix`, relative to the mesh as
// inspected; mergeSuggestion makes them options of the file).
void upAxisFinding(MeshInspection& r, const std::string& name, MeshOptions& fix) {
  const UpAxisHint& h = r.up_axis_hint;
  const bool given = r.given.options.up_axis != UpAxis::kZ;
  const std::string frame =
      given ? "after the given up_axis " + toString(r.given.options.up_axis) + ", "
            : tagWords(r.file_tag) + "; ";
  if (h.axis && *h.axis != UpAxis::kZ) {
    r.up_axis_disagrees = true;
    const std::string a = toString(*h.axis);
    r.findings.push_back(name + ": " + frame + "but its floors face " + a + ", not z (" + h.reason +
                         ", confidence " + fmt(h.confidence) +
                         "): the mesh is not Z up; set "
                         "mesh_options.up_axis: " +
                         a + (given ? " applied after it (composed below)" : ""));
    fix.up_axis = *h.axis;
  } else if (!h.axis && h.vertical && *h.vertical != 2 && h.thinnest[*h.vertical]) {
    // The vertical is clear and the flatness rule agrees, the sign is not: a finding without a
    // suggestion. (A box that is merely not flat, with the sign unclear, is left to the hint.)
    const std::string v(1, static_cast<char>('x' + *h.vertical));
    r.up_axis_disagrees = true;
    r.findings.push_back(name + ": " + frame + "but " + h.reason +
                         ": set mesh_options.up_axis: " + v + " or -" + v +
                         " (whichever puts the floor at the bottom: look at a slice)");
  }
}

void orientationFindings(MeshInspection& r, const std::string& name, MeshOptions& fix) {
  const double v0 = r.signed_volume_m3, v1 = r.signed_volume_corner_m3;
  const bool inconsistent = r.topology.inconsistent_edges > 0;
  if (r.orientation == MeshOrientation::kFacesRock) {
    r.findings.push_back(name + ": the triangles face the rock (inside-out: signed volume " +
                         fmt(v0, 1) +
                         " m^3, rope wants them to face the free space); set "
                         "mesh_options.flip_winding: " +
                         (r.closed ? "true" : "auto"));
    fix.flip_winding = r.closed ? FlipWinding::kTrue : FlipWinding::kAuto;
  } else if (r.orientation == MeshOrientation::kUndetermined &&
             r.up_axis_hint.inside_out_inferred && r.up_axis_hint.axis) {
    r.findings.push_back(name + ": the orientation cannot be told from the signed volume (" +
                         fmt(v0, 1) + " m^3 about the centre, " + fmt(v1, 1) +
                         " m^3 about the lowest corner: the mesh is open), but its floor faces "
                         "down into the rock, with the walls rising above it: inside-out; set "
                         "mesh_options.flip_winding: true");
    fix.flip_winding = FlipWinding::kTrue;
  } else if (r.orientation == MeshOrientation::kUndetermined) {
    r.findings.push_back(name + ": the orientation cannot be told from the signed volume (" +
                         fmt(v0, 1) + " m^3 about the centre, " + fmt(v1, 1) +
                         " m^3 about the lowest corner: the mesh is too open); set "
                         "mesh_options.flip_winding: auto to orient it by the winding number at "
                         "the scenario's home, route and mission_end");
    fix.flip_winding = FlipWinding::kAuto;
  }
  if (inconsistent) {
    r.findings.push_back(name + ": " + std::to_string(r.topology.inconsistent_edges) +
                         " edges join triangles wound in opposite directions; set "
                         "mesh_options.flip_winding: auto to orient them consistently");
    fix.flip_winding = FlipWinding::kAuto;
  }
}

void strayFinding(MeshInspection& r, const std::string& name, const StraySizes& z,
                  MeshOptions& fix) {
  if (r.stray_components > 0) {
    // Drop them by triangle count when that separates them from every kept component, else by
    // size.
    std::string option;
    if (r.largest_stray_triangles < z.smallest_kept_triangles) {
      fix.min_component_triangles = r.largest_stray_triangles + 1;
      option =
          "mesh_options.min_component_triangles: " + std::to_string(fix.min_component_triangles);
    } else {
      const double cut = std::isfinite(z.smallest_kept_diagonal)
                             ? 0.5 * (z.largest_stray_diagonal + z.smallest_kept_diagonal)
                             : z.largest_stray_diagonal * 1.1 + 0.01;
      fix.min_component_size_m = std::ceil(cut * 100.0) / 100.0;
      option = "mesh_options.min_component_size_m: " + fmt(fix.min_component_size_m);
    }
    r.findings.push_back(name + ": " + std::to_string(r.stray_components) + " stray components (" +
                         std::to_string(r.stray_triangles) +
                         " triangles, each under 1% of the largest component's " +
                         std::to_string(r.components.front().triangles) +
                         " triangles or a tenth of its size); set " + option + " to drop them");
  }
}

// A mine whose passages are hundreds or thousands of units wide is in centimetres or millimetres
// (drifts and stopes are 2-30 m wide); the file's own unit, when it has one, is already applied.
void unitFinding(MeshInspection& r, const std::string& name, MeshOptions& fix) {
  if (!r.passage_width || r.given.options.scale != 1.0 || r.file_tag.unit_m) return;
  const double w = *r.passage_width;
  const char* unit = nullptr;
  if (w >= 150.0 && w < 2500.0) {
    fix.scale = 0.01;
    unit = "centimetres";
  } else if (w >= 2500.0 && w < 40000.0) {
    fix.scale = 0.001;
    unit = "millimetres";
  }
  if (unit == nullptr) return;
  r.findings.push_back(name + ": the passages are about " + fmt(w) + " units wide, as a mine in " +
                       unit +
                       " would be (drifts are 2-30 m wide) and the file names no unit; "
                       "set mesh_options.scale: " +
                       fmt(fix.scale));
}

void openFinding(MeshInspection& r, const std::string& name) {
  if (!r.closed) {
    r.findings.push_back(
        name + ": the mesh is open (" + std::to_string(r.topology.boundary_edges) +
        " boundary edges, " + std::to_string(r.topology.nonmanifold_edges) +
        " non-manifold edges): rope's free space is what the mesh and the region enclose "
        "together; set region: {min: [...], max: [...]} (or floor_z / ceiling_z) with its faces "
        "across the openings, so that rays and flights through an opening stop at it");
  }
}

const double kInf = std::numeric_limits<double>::infinity();

// A box through a signed permutation matrix (the up-axis rotations are), unbounded sides kept.
Eigen::AlignedBox3d turned(const Eigen::Matrix3d& m, const Eigen::AlignedBox3d& box) {
  Eigen::AlignedBox3d out(Eigen::Vector3d::Constant(-kInf), Eigen::Vector3d::Constant(kInf));
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      if (m(j, i) > 0.5) {
        out.min()[j] = box.min()[i];
        out.max()[j] = box.max()[i];
      } else if (m(j, i) < -0.5) {
        out.min()[j] = -box.max()[i];
        out.max()[j] = -box.min()[i];
      }
    }
  }
  return out;
}

// The suggestion for the file: the given options merged with the fixes found on the mesh as
// inspected (after the given options), and the region in the frame after the merged options.
// The bounds of the components whose area is at least a quarter of the largest one's (the cave's
// shell and its like, not the rock parts standing on it); the mesh bounds without components.
Eigen::AlignedBox3d mainBounds(const MeshInspection& r) {
  double largest = 0.0;
  for (const MeshComponent& c : r.components) largest = std::max(largest, c.area_m2);
  Eigen::AlignedBox3d box;
  for (const MeshComponent& c : r.components) {
    if (c.area_m2 >= 0.25 * largest && !c.bounds.isEmpty()) box.extend(c.bounds);
  }
  return box.isEmpty() ? r.bounds : box;
}

void mergeSuggestion(MeshInspection& r, const MeshOptions& fix) {
  const MeshOptions& g = r.given.options;
  MeshOptions& o = r.suggested;
  o = g;
  // The up axis: the file's axis that the fix's axis (of the turned mesh) came from.
  const Eigen::Matrix3d given_rot = upAxisRotation(g.up_axis);
  if (fix.up_axis != UpAxis::kZ) {
    o.up_axis = axisAlong(given_rot.transpose() * unit(fix.up_axis));
  }
  // The winding: a flip fixed on top of a given flip undoes it; auto stays auto.
  if (fix.flip_winding == FlipWinding::kAuto) {
    o.flip_winding = FlipWinding::kAuto;
  } else if (fix.flip_winding == FlipWinding::kTrue) {
    o.flip_winding = g.flip_winding == FlipWinding::kTrue   ? FlipWinding::kFalse
                     : g.flip_winding == FlipWinding::kAuto ? FlipWinding::kAuto
                                                            : FlipWinding::kTrue;
  }
  o.scale = g.scale * fix.scale;
  o.min_component_triangles = std::max(g.min_component_triangles, fix.min_component_triangles);
  o.min_component_size_m = std::max(g.min_component_size_m, fix.min_component_size_m * fix.scale);
  // The region, first in the inspected frame: the flags' sides, the bounds on the others when the
  // mesh is open, rounded inwards to 0.1 m and at least 5 cm inside: an opening on a face of the
  // bounds (a tile's end) is then closed by the region's face, not left a slit round it. The
  // bounds are those of the components with a quarter of the largest one's area or more: rock
  // parts that stick out past a tile's open ends would otherwise leave the ends inside the box.
  Eigen::AlignedBox3d box(Eigen::Vector3d::Constant(-kInf), Eigen::Vector3d::Constant(kInf));
  if (!r.closed && !r.bounds.isEmpty()) {
    const Eigen::AlignedBox3d main = mainBounds(r);
    box.min() = ((main.min().array() + 0.05) / 0.1).ceil() * 0.1;
    box.max() = ((main.max().array() - 0.05) / 0.1).floor() * 0.1;
  }
  const InspectionGiven& gv = r.given;
  if (gv.region_min) box.min() = *gv.region_min;
  if (gv.region_max) box.max() = *gv.region_max;
  if (gv.floor_z) box.min().z() = *gv.floor_z;
  if (gv.ceiling_z) box.max().z() = *gv.ceiling_z;
  // A unit fix scales the mesh, and so the region round it (scale and up-axis turn commute).
  box = Eigen::AlignedBox3d(box.min() * fix.scale, box.max() * fix.scale);
  r.suggest_region = !r.closed || gv.anyRegion();
  // Then into the frame after the merged options: from the inspected frame (s R_given p) to the
  // merged one (s R_merged p).
  const Eigen::Matrix3d m = upAxisRotation(o.up_axis) * given_rot.transpose();
  r.suggested_region = turned(m, box);
  const bool z_kept = m(2, 2) > 0.5;
  r.region_floor_z = z_kept && gv.floor_z.has_value();
  r.region_ceiling_z = z_kept && gv.ceiling_z.has_value();
  if (r.suggest_region && !m.isIdentity(1e-9) && gv.anyRegion()) {
    r.findings.push_back("the given region is turned with the up axis (" + toString(g.up_axis) +
                         " -> " + toString(o.up_axis) + "): check it in the new frame");
  }
}

}  // namespace

MeshInspection inspectMesh(const TriangleMesh& loaded, const std::string& file,
                           const InspectionGiven& given) {
  MeshInspection r;
  r.file = file;
  r.given = given;
  if (!file.empty()) r.file_tag = readMeshFileTag(file);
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
  flatnessRule(r);
  r.up_axis_hint = hintUpAxis(mesh, r.orientation);
  const StraySizes strays = findStrays(r);
  MeshOptions fix;
  upAxisFinding(r, name, fix);
  orientationFindings(r, name, fix);
  strayFinding(r, name, strays, fix);
  r.passage_width = detail::typicalPassageWidth(mesh);
  unitFinding(r, name, fix);
  openFinding(r, name);
  mergeSuggestion(r, fix);
  return r;
}

namespace {

// A region's corner as YAML, its unbounded coordinates filled from `fill`; empty when all are.
std::string corner(const Eigen::Vector3d& c, const Eigen::Vector3d& fill) {
  if (!c.array().isFinite().any()) return {};
  Eigen::Vector3d v = c;
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(v[k])) v[k] = fill[k];
  }
  return vec(v, 1);
}

}  // namespace

std::string suggestedYaml(const MeshInspection& r) {
  std::ostringstream y;
  const MeshOptions& o = r.suggested;
  if (!o.identity()) {
    y << "mesh_options:\n";
    if (o.up_axis != UpAxis::kZ) y << "  up_axis: " << toString(o.up_axis) << "\n";
    if (o.scale != 1.0) y << "  scale: " << o.scale << "\n";
    if (o.flip_winding != FlipWinding::kFalse) {
      y << "  flip_winding: " << toString(o.flip_winding) << "\n";
    }
    if (o.min_component_triangles > 0) {
      y << "  min_component_triangles: " << o.min_component_triangles << "\n";
    }
    if (o.min_component_size_m > 0.0) {
      y << "  min_component_size_m: " << fmt(o.min_component_size_m) << "\n";
    }
    if (o.encloses != MeshEncloses::kFreeSpace) y << "  encloses: " << toString(o.encloses) << "\n";
  }
  if (r.suggest_region) {
    const Eigen::AlignedBox3d& b = r.suggested_region;
    // Unbounded coordinates of a written corner come from the mesh bounds in the same frame.
    Eigen::AlignedBox3d bounds;
    if (!r.bounds.isEmpty()) {
      const Eigen::Matrix3d m =
          upAxisRotation(o.up_axis) * upAxisRotation(r.given.options.up_axis).transpose();
      bounds = turned(m, Eigen::AlignedBox3d((r.bounds.min() / 0.1).array().floor() * 0.1,
                                             (r.bounds.max() / 0.1).array().ceil() * 0.1));
    } else {
      bounds = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    }
    const bool sides = std::isfinite(b.min().x()) || std::isfinite(b.min().y()) ||
                       std::isfinite(b.max().x()) || std::isfinite(b.max().y());
    std::string lines;
    if (sides) {
      const std::string lo = corner(b.min(), bounds.min());
      const std::string hi = corner(b.max(), bounds.max());
      if (!lo.empty()) lines += "  min: " + lo + "\n";
      if (!hi.empty()) lines += "  max: " + hi + "\n";
    }
    if ((!sides || r.region_floor_z) && std::isfinite(b.min().z())) {
      lines += "  floor_z: " + fmt(b.min().z(), 2) + "\n";
    }
    if ((!sides || r.region_ceiling_z) && std::isfinite(b.max().z())) {
      lines += "  ceiling_z: " + fmt(b.max().z(), 2) + "\n";
    }
    if (!lines.empty()) y << "region:\n" << lines;
  }
  return y.str();
}

std::string suggestedFlags(const MeshInspection& r) {
  std::ostringstream f;
  const MeshOptions& o = r.suggested;
  if (o.up_axis != UpAxis::kZ) f << " --up-axis " << toString(o.up_axis);
  if (o.scale != 1.0) f << " --mesh-scale " << o.scale;
  if (o.flip_winding != FlipWinding::kFalse) f << " --flip-winding " << toString(o.flip_winding);
  if (o.min_component_triangles > 0)
    f << " --min-component-triangles " << o.min_component_triangles;
  if (o.encloses != MeshEncloses::kFreeSpace) f << " --encloses " << toString(o.encloses);
  if (r.suggest_region) {
    const Eigen::AlignedBox3d& b = r.suggested_region;
    const auto flag = [&](const char* name, const Eigen::Vector3d& c) {
      if (!c.allFinite()) return;
      f << ' ' << name << ' ' << fmt(c.x(), 1) << ',' << fmt(c.y(), 1) << ',' << fmt(c.z(), 1);
    };
    const bool sides = std::isfinite(b.min().x()) || std::isfinite(b.max().x());
    if (sides) {
      flag("--region-min", b.min());
      flag("--region-max", b.max());
    }
    if ((!sides || r.region_floor_z) && std::isfinite(b.min().z()))
      f << " --floor-z " << fmt(b.min().z());
    if ((!sides || r.region_ceiling_z) && std::isfinite(b.max().z()))
      f << " --ceiling-z " << fmt(b.max().z());
  }
  const std::string s = f.str();
  return s.empty() ? s : s.substr(1);
}

}  // namespace rope::sim
