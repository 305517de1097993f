#include "rope/render/scene.h"

#include "rope/render/errors.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rope::render {
namespace {

template <typename V>
std::string text(const V& v) {
  std::ostringstream s;
  s << v.x() << "," << v.y() << "," << v.z();
  return s.str();
}

std::string indexed(const std::string& name, const char* field, std::size_t i) {
  return name + "." + field + "[" + std::to_string(i) + "]";
}

template <typename V>
void checkFinite(const std::string& name, const char* field, const std::vector<V>& points) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw InputError("", indexed(name, field, i), text(points[i]), "coordinates must be finite");
    }
  }
}

void checkPositive(const std::string& name, const char* field, double v) {
  if (!std::isfinite(v) || v <= 0.0) {
    std::ostringstream s;
    s << v;
    throw InputError("", name + "." + field, s.str(), "must be a positive finite number");
  }
}

template <typename V>
Box boxOf(const std::vector<V>& points, double pad = 0.0) {
  Box b;
  for (const auto& p : points) {
    const Eigen::Vector3d q = p.template cast<double>();
    b.extend(q - Eigen::Vector3d::Constant(pad));
    b.extend(q + Eigen::Vector3d::Constant(pad));
  }
  return b;
}

template <typename Layer>
bool setIn(std::vector<Layer>& layers, const std::string& name, bool visible) {
  bool found = false;
  for (auto& l : layers) {
    if (l.name == name) {
      l.visible = visible;
      found = true;
    }
  }
  return found;
}

template <typename Layer>
bool hasIn(const std::vector<Layer>& layers, const std::string& name) {
  for (const auto& l : layers) {
    if (l.name == name) return true;
  }
  return false;
}

template <typename Layer>
void setAll(std::vector<Layer>& layers, bool visible) {
  for (auto& l : layers) l.visible = visible;
}

}  // namespace

void TriangleMesh::validate() const {
  checkFinite(name, "vertices", vertices);
  const auto n = static_cast<int>(vertices.size());
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const Eigen::Vector3i& t = triangles[i];
    if ((t.array() < 0).any() || (t.array() >= n).any()) {
      throw InputError("", indexed(name, "triangles", i), text(t),
                       "vertex index out of range [0, " + std::to_string(n) + ")");
    }
  }
  if (!normals.empty() && normals.size() != vertices.size()) {
    throw InputError(
        "", name + ".normals", std::to_string(normals.size()),
        "need one normal per vertex (" + std::to_string(vertices.size()) + ") or none");
  }
  checkFinite(name, "normals", normals);
  if (!crop.empty() && (!crop.min.allFinite() || !crop.max.allFinite())) {
    throw InputError("", name + ".crop", text(crop.min) + " " + text(crop.max),
                     "must be finite (or empty: no crop)");
  }
}

void TriangleMesh::computeNormals() {
  normals.clear();
  validate();
  std::vector<Eigen::Vector3d> sum(vertices.size(), Eigen::Vector3d::Zero());
  for (const Eigen::Vector3i& t : triangles) {
    const Eigen::Vector3d a = vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = vertices[t[2]].cast<double>();
    const Eigen::Vector3d n = (b - a).cross(c - a);  // length = twice the area: area weighting
    for (int k = 0; k < 3; ++k) sum[t[k]] += n;
  }
  normals.resize(vertices.size());
  for (std::size_t i = 0; i < sum.size(); ++i) {
    const double len = sum[i].norm();
    normals[i] =
        len > 0.0 ? Eigen::Vector3f((sum[i] / len).cast<float>()) : Eigen::Vector3f::UnitZ();
  }
}

void TriangleMesh::flipWinding() {
  for (Eigen::Vector3i& t : triangles) std::swap(t[1], t[2]);
  for (Eigen::Vector3f& n : normals) n = -n;
}

double TriangleMesh::signedVolume() const {
  double six_v = 0.0;
  for (const Eigen::Vector3i& t : triangles) {
    const Eigen::Vector3d a = vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = vertices[t[2]].cast<double>();
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

bool TriangleMesh::orientIntoCavity() {
  validate();
  if (signedVolume() <= 0.0) return false;
  flipWinding();
  return true;
}

Box TriangleMesh::bounds() const {
  const Box b = boxOf(vertices);
  return crop.empty() ? b : b.intersection(crop);
}

void VoxelSet::validate() const {
  checkPositive(name, "size_m", size_m);
  checkFinite(name, "centers", centers);
  if (!colors.empty() && colors.size() != centers.size()) {
    throw InputError("", name + ".colors", std::to_string(colors.size()),
                     "need one colour per centre (" + std::to_string(centers.size()) + ") or none");
  }
}

Box VoxelSet::bounds() const { return boxOf(centers, 0.5 * size_m); }

void VoxelSet::colorByHeight(const Color& low, const Color& high) {
  double z_min = 1e300;
  double z_max = -1e300;
  for (const Eigen::Vector3d& c : centers) {
    z_min = std::min(z_min, c.z());
    z_max = std::max(z_max, c.z());
  }
  colorByHeight(low, high, z_min, z_max);
}

void VoxelSet::colorByHeight(const Color& low, const Color& high, double z_low_m, double z_high_m) {
  colors.resize(centers.size());
  for (std::size_t i = 0; i < centers.size(); ++i) {
    const auto t = z_high_m > z_low_m
                       ? static_cast<float>(std::clamp(
                             (centers[i].z() - z_low_m) / (z_high_m - z_low_m), 0.0, 1.0))
                       : 0.0F;
    colors[i] = {low.r + t * (high.r - low.r), low.g + t * (high.g - low.g),
                 low.b + t * (high.b - low.b)};
  }
}

void LineSet::validate() const {
  checkPositive(name, "width_px", width_px);
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (!segments[i].first.allFinite() || !segments[i].second.allFinite()) {
      throw InputError("", indexed(name, "segments", i),
                       text(segments[i].first) + " " + text(segments[i].second),
                       "coordinates must be finite");
    }
  }
}

Box LineSet::bounds() const {
  Box b;
  for (const auto& [p, q] : segments) {
    b.extend(p);
    b.extend(q);
  }
  return b;
}

void Polyline::validate() const {
  checkPositive(name, "width_px", width_px);
  checkFinite(name, "points", points);
}

Box Polyline::bounds() const { return boxOf(points); }

void MarkerSet::validate() const {
  checkPositive(name, "radius_m", radius_m);
  if (!std::isfinite(min_radius_px) || min_radius_px < 0.0F) {
    std::ostringstream s;
    s << min_radius_px;
    throw InputError("", name + ".min_radius_px", s.str(), "must be finite and non-negative");
  }
  checkFinite(name, "points", points);
}

Box MarkerSet::bounds() const { return boxOf(points, radius_m); }

void Scene::setVisible(const std::string& name, bool visible) {
  bool found = setIn(meshes, name, visible);
  found = setIn(voxels, name, visible) || found;
  found = setIn(lines, name, visible) || found;
  found = setIn(polylines, name, visible) || found;
  found = setIn(markers, name, visible) || found;
  if (!found) throw InputError("", "layer", name, "no layer with this name in the scene");
}

void Scene::showOnly(const std::string& name) {
  if (!hasIn(meshes, name) && !hasIn(voxels, name) && !hasIn(lines, name) &&
      !hasIn(polylines, name) && !hasIn(markers, name)) {
    throw InputError("", "layer", name, "no layer with this name in the scene");
  }
  setAll(meshes, false);
  setAll(voxels, false);
  setAll(lines, false);
  setAll(polylines, false);
  setAll(markers, false);
  setVisible(name, true);
}

void Scene::validate() const {
  for (const auto& l : meshes) l.validate();
  for (const auto& l : voxels) l.validate();
  for (const auto& l : lines) l.validate();
  for (const auto& l : polylines) l.validate();
  for (const auto& l : markers) l.validate();
  if (cut_plane && (!cut_plane->allFinite() || cut_plane->head<3>().norm() == 0.0)) {
    std::ostringstream s;
    s << (*cut_plane)[0] << "," << (*cut_plane)[1] << "," << (*cut_plane)[2] << ","
      << (*cut_plane)[3];
    throw InputError("", "cut_plane", s.str(), "needs a finite plane with a non-zero normal");
  }
}

Box Scene::bounds() const {
  Box b;
  for (const auto& l : meshes)
    if (l.visible) b.extend(l.bounds());
  for (const auto& l : voxels)
    if (l.visible) b.extend(l.bounds());
  for (const auto& l : lines)
    if (l.visible) b.extend(l.bounds());
  for (const auto& l : polylines)
    if (l.visible) b.extend(l.bounds());
  for (const auto& l : markers)
    if (l.visible) b.extend(l.bounds());
  return b;
}

}  // namespace rope::render
