#include "rope/sim/mesh/mesh_options.h"

#include "mesh_repair_cgal.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/mesh/mesh_inspection.h"
#include "rope/sim/mesh/winding_number.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <utility>

namespace rope::sim {
namespace {

std::string fmt(double v, int precision = 2) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(precision);
  s << v;
  return s.str();
}

}  // namespace

std::string toString(UpAxis axis) {
  switch (axis) {
    case UpAxis::kX:
      return "x";
    case UpAxis::kY:
      return "y";
    case UpAxis::kZ:
      return "z";
    case UpAxis::kMinusX:
      return "-x";
    case UpAxis::kMinusY:
      return "-y";
    case UpAxis::kMinusZ:
      return "-z";
  }
  return "z";
}

UpAxis parseUpAxis(const std::string& text, const std::string& file, const std::string& field) {
  std::string t = text;
  if (!t.empty() && t[0] == '+') t = t.substr(1);
  for (UpAxis a :
       {UpAxis::kX, UpAxis::kY, UpAxis::kZ, UpAxis::kMinusX, UpAxis::kMinusY, UpAxis::kMinusZ}) {
    if (t == toString(a)) return a;
  }
  throw InputError(file, field, text, "expected one of x, y, z, -x, -y, -z");
}

Eigen::Matrix3d upAxisRotation(UpAxis axis) {
  Eigen::Matrix3d r;
  switch (axis) {
    case UpAxis::kX:
      r << 0, 0, -1, 0, 1, 0, 1, 0, 0;
      break;  // -90 deg about Y
    case UpAxis::kMinusX:
      r << 0, 0, 1, 0, 1, 0, -1, 0, 0;
      break;  // +90 deg about Y
    case UpAxis::kY:
      r << 1, 0, 0, 0, 0, -1, 0, 1, 0;
      break;  // +90 deg about X
    case UpAxis::kMinusY:
      r << 1, 0, 0, 0, 0, 1, 0, -1, 0;
      break;  // -90 deg about X
    case UpAxis::kZ:
      r.setIdentity();
      break;
    case UpAxis::kMinusZ:
      r << 1, 0, 0, 0, -1, 0, 0, 0, -1;
      break;  // 180 deg about X
  }
  return r;
}

std::string toString(FlipWinding flip) {
  switch (flip) {
    case FlipWinding::kFalse:
      return "false";
    case FlipWinding::kTrue:
      return "true";
    case FlipWinding::kAuto:
      return "auto";
  }
  return "false";
}

FlipWinding parseFlipWinding(const std::string& text, const std::string& file,
                             const std::string& field) {
  if (text == "auto") return FlipWinding::kAuto;
  if (text == "true") return FlipWinding::kTrue;
  if (text == "false") return FlipWinding::kFalse;
  throw InputError(file, field, text, "expected auto, true or false");
}

std::string toString(MeshEncloses encloses) {
  return encloses == MeshEncloses::kRock ? "rock" : "free_space";
}

MeshEncloses parseMeshEncloses(const std::string& text, const std::string& file,
                               const std::string& field) {
  if (text == "free_space") return MeshEncloses::kFreeSpace;
  if (text == "rock") return MeshEncloses::kRock;
  throw InputError(file, field, text, "expected free_space or rock");
}

void MeshOptions::validate(const std::string& where) const {
  if (!std::isfinite(scale) || !(scale > 0.0)) {
    throw InputError(where, "mesh_options.scale", fmt(scale, 6), "must be a positive number");
  }
  if (!rotation_rpy_deg.allFinite()) {
    throw InputError(where, "mesh_options.transform.rotation_rpy_deg", "", "must be finite");
  }
  if (!translation_m.allFinite()) {
    throw InputError(where, "mesh_options.transform.translation_m", "", "must be finite");
  }
  if (!std::isfinite(min_component_size_m) || min_component_size_m < 0.0) {
    throw InputError(where, "mesh_options.min_component_size_m", fmt(min_component_size_m, 6),
                     "must be a finite number >= 0");
  }
}

bool MeshOptions::identity() const {
  return up_axis == UpAxis::kZ && flip_winding == FlipWinding::kFalse && scale == 1.0 &&
         rotation_rpy_deg.isZero(0.0) && translation_m.isZero(0.0) &&
         min_component_triangles == 0 && min_component_size_m == 0.0 &&
         encloses == MeshEncloses::kFreeSpace;
}

Eigen::Affine3d MeshOptions::transform() const {
  constexpr double kDeg = std::numbers::pi / 180.0;
  const Eigen::Matrix3d rot =
      (Eigen::AngleAxisd(rotation_rpy_deg.z() * kDeg, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(rotation_rpy_deg.y() * kDeg, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(rotation_rpy_deg.x() * kDeg, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  Eigen::Affine3d a = Eigen::Affine3d::Identity();
  a.linear() = rot * (scale * upAxisRotation(up_axis));
  a.translation() = translation_m;
  return a;
}

namespace {

// Drops the components (all but the largest) with fewer triangles or a smaller bounding-box
// diagonal than the options ask, and the vertices no kept triangle uses (in their order).
void dropStrayComponents(TriangleMesh& mesh, const MeshOptions& options, MeshOptionsReport& r) {
  int count = 0;
  const std::vector<int> comp = triangleComponents(mesh, count);
  r.components = static_cast<std::size_t>(count);
  std::vector<std::size_t> size(static_cast<std::size_t>(count), 0);
  std::vector<Eigen::AlignedBox3d> box(static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    ++size[comp[i]];
    for (int k = 0; k < 3; ++k)
      box[comp[i]].extend(mesh.vertices[mesh.triangles[i][k]].cast<double>());
  }
  std::vector<bool> keep(static_cast<std::size_t>(count), true);
  for (int c = 1; c < count; ++c) {  // component 0, the largest, stays
    if (size[c] < options.min_component_triangles ||
        box[c].diagonal().norm() < options.min_component_size_m) {
      keep[c] = false;
      ++r.dropped_components;
      r.dropped_triangles += size[c];
    }
  }
  if (r.dropped_components > 0) {
    std::vector<Eigen::Vector3i> kept;
    kept.reserve(mesh.triangles.size() - r.dropped_triangles);
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      if (keep[comp[i]]) kept.push_back(mesh.triangles[i]);
    }
    mesh.triangles = std::move(kept);
    // Drop the vertices no kept triangle uses, keeping their order.
    std::vector<int> remap(mesh.vertices.size(), -1);
    for (const auto& t : mesh.triangles) {
      for (int k = 0; k < 3; ++k) remap[t[k]] = 0;
    }
    std::vector<Eigen::Vector3f> vertices;
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      if (remap[v] == 0) {
        remap[v] = static_cast<int>(vertices.size());
        vertices.push_back(mesh.vertices[v]);
      }
    }
    for (auto& t : mesh.triangles) t = Eigen::Vector3i(remap[t[0]], remap[t[1]], remap[t[2]]);
    mesh.vertices = std::move(vertices);
  }
}

// Which way the mesh faces: +1 the rock, -1 the free space, 0 unknown. From the winding number
// at the free points it encloses (exact, a few points), else the signed volume when it does not
// depend on where it is measured. Solid bodies face the free space with outward normals: the
// opposite signs, and free points lie outside them (they cannot vote).
int facesRock(const TriangleMesh& mesh, const MeshOptions& options,
              const std::vector<Eigen::Vector3d>& free_points, MeshOptionsReport& r) {
  const bool solid = options.encloses == MeshEncloses::kRock;
  int enclosed = 0;
  for (const Eigen::Vector3d& p : solid ? std::vector<Eigen::Vector3d>{} : free_points) {
    const double w = windingNumberExact(mesh, p);
    if (std::abs(w) > 0.5) {
      ++enclosed;
      r.free_point_votes += w > 0.0 ? 1 : -1;
    }
  }
  int faces_rock = 0;
  if (r.free_point_votes != 0) {
    faces_rock = r.free_point_votes < 0 ? 1 : -1;
    r.orientation_basis = "the winding number at " + std::to_string(enclosed) + " of " +
                          std::to_string(free_points.size()) + " free points (votes " +
                          std::to_string(r.free_point_votes) + ")";
  } else {
    const Eigen::AlignedBox3d b = mesh.bounds();
    const double v0 = signedVolume_m3(mesh, b.center());
    const double v1 = signedVolume_m3(mesh, b.min());
    if ((v0 > 0.0) == (v1 > 0.0) && v0 != 0.0 &&
        std::abs(v0 - v1) < 0.5 * std::min(std::abs(v0), std::abs(v1))) {
      faces_rock = (v0 < 0.0) != solid ? 1 : -1;
      r.orientation_basis = "the signed volume (" + fmt(v0, 1) + " m^3)";
    } else {
      r.orientation_basis =
          "nothing: no free point is enclosed and the signed volume depends on "
          "the reference point";
    }
  }
  return faces_rock;
}

// Flips the winding as flip_winding says (auto: when the mesh faces the rock), with a warning
// when auto cannot tell or the given choice turns the mesh to face the rock.
void applyFlip(TriangleMesh& mesh, const MeshOptions& options, int faces_rock,
               MeshOptionsReport& r) {
  bool flip = options.flip_winding == FlipWinding::kTrue;
  if (options.flip_winding == FlipWinding::kAuto) {
    flip = faces_rock > 0;
    if (faces_rock == 0) {
      r.warnings.push_back("flip_winding: auto could not tell which way the mesh faces (" +
                           r.orientation_basis +
                           "); kept its winding, set "
                           "mesh_options.flip_winding: true or false to choose");
    }
  } else if (faces_rock != 0 && (faces_rock > 0) != flip) {
    r.warnings.push_back(std::string("the mesh ") +
                         (flip ? "faces the free space as loaded, and flip_winding: true turns "
                                 "it to face the rock"
                               : "faces the rock (inside-out)") +
                         ", judged by " + r.orientation_basis +
                         "; set mesh_options.flip_winding: " + (flip ? "false" : "auto") +
                         " to turn its triangles towards the free space");
  }
  if (flip) {
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
    r.flipped = true;
  }
}

// Up axis: a flat mine's thinnest extent is vertical; warns when that is not z.
void warnIfFlatSideways(const TriangleMesh& mesh, MeshOptionsReport& r) {
  const Eigen::Vector3d e = mesh.bounds().sizes();
  int thin = 0;
  e.minCoeff(&thin);
  double next = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (k != thin) next = std::min(next, e[k]);
  }
  if (thin != 2 && e[thin] < 0.5 * next) {
    const char axis = static_cast<char>('x' + thin);
    r.warnings.push_back("the mine is flat along its " + std::string(1, axis) + " axis (" +
                         fmt(e[thin]) + " m against " + fmt(next) + " m), so " + axis +
                         " is vertical, not z: set mesh_options.up_axis (rope_mesh inspect "
                         "says which)");
  }
}

}  // namespace

TriangleMesh applyMeshOptions(TriangleMesh mesh, const MeshOptions& options,
                              const std::vector<Eigen::Vector3d>& free_points,
                              MeshOptionsReport* report, const std::string& where) {
  options.validate(where);
  MeshOptionsReport local;
  MeshOptionsReport& r = report != nullptr ? *report : local;
  r = MeshOptionsReport{};

  // Geometry. Identity options leave the float coordinates untouched (byte-identical worlds).
  const Eigen::Affine3d a = options.transform();
  if (options.up_axis != UpAxis::kZ || options.scale != 1.0 ||
      !options.rotation_rpy_deg.isZero(0.0) || !options.translation_m.isZero(0.0)) {
    for (auto& v : mesh.vertices) v = (a * v.cast<double>()).cast<float>();
  }

  // Topology is by position: corners an STL file or assimp kept apart are the same vertex.
  if (!options.identity()) weldVertices(mesh);

  // Stray components.
  if (options.min_component_triangles > 0 || options.min_component_size_m > 0.0) {
    dropStrayComponents(mesh, options, r);
  }

  // Winding: consistent first (auto), then the global decision.
  if (options.flip_winding == FlipWinding::kAuto) {
    const detail::SoupRepair repair = detail::repairAndOrientSoup(mesh);
    r.repaired = true;
    r.removed_triangles = repair.triangles_before - repair.triangles_after;
    r.reoriented_triangles = repair.reversed_triangles;
  }
  if (mesh.triangles.empty()) {
    throw InputError(where, "mesh_options", "", "no triangles are left after the mesh options");
  }
  const int faces_rock = facesRock(mesh, options, free_points, r);
  applyFlip(mesh, options, faces_rock, r);
  warnIfFlatSideways(mesh, r);
  return mesh;
}

}  // namespace rope::sim
