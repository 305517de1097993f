#include "rope/render/gltf_scene.h"

#include "rope/render/errors.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <string_view>
#include <tuple>
#include <utility>

namespace rope::render {
namespace {

// ---- JSON text (the glTF JSON is small and regular: written by hand, byte for byte stable) ----

std::string jsonString(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

// The shortest text that reads back as the same float (locale-independent).
std::string num(float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string num(double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string num(std::size_t v) { return std::to_string(v); }

float srgbToLinear(float c) {
  return c <= 0.04045F ? c / 12.92F : std::pow((c + 0.055F) / 1.055F, 2.4F);
}

// ---- the binary buffer, its views and accessors ----

constexpr int kFloat = 5126;
constexpr int kUint32 = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

class Builder {
 public:
  // A VEC3 float accessor; with_bounds writes min/max (required for POSITION).
  int vec3(const std::vector<Eigen::Vector3f>& v, bool with_bounds) {
    const std::size_t offset = append(v.data(), v.size() * sizeof(float) * 3);
    const int view = addView(offset, v.size() * 12, kArrayBuffer);
    std::string a = "{\"bufferView\":" + std::to_string(view) +
                    ",\"componentType\":" + std::to_string(kFloat) + ",\"count\":" + num(v.size()) +
                    ",\"type\":\"VEC3\"";
    if (with_bounds && !v.empty()) {
      Eigen::Vector3f lo = v.front();
      Eigen::Vector3f hi = v.front();
      for (const auto& p : v) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      a += ",\"min\":[" + num(lo.x()) + "," + num(lo.y()) + "," + num(lo.z()) + "],\"max\":[" +
           num(hi.x()) + "," + num(hi.y()) + "," + num(hi.z()) + "]";
    }
    accessors_.push_back(a + "}");
    return static_cast<int>(accessors_.size()) - 1;
  }

  int scalars(const std::vector<float>& v) {
    const std::size_t offset = append(v.data(), v.size() * sizeof(float));
    const int view = addView(offset, v.size() * 4, kArrayBuffer);
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    accessors_.push_back("{\"bufferView\":" + std::to_string(view) +
                         ",\"componentType\":" + std::to_string(kFloat) +
                         ",\"count\":" + num(v.size()) + ",\"type\":\"SCALAR\",\"min\":[" +
                         num(*lo) + "],\"max\":[" + num(*hi) + "]}");
    return static_cast<int>(accessors_.size()) - 1;
  }

  // The triangles' vertex indices, straight from the faces (no uint32 copy): they are
  // non-negative int32s (checked by the callers), whose bytes are those of the same uint32s.
  int indices(const std::vector<Eigen::Vector3i>& faces) {
    static_assert(sizeof(Eigen::Vector3i) == 3 * sizeof(std::uint32_t));
    const std::size_t count = faces.size() * 3;
    const std::size_t offset = append(faces.data(), count * sizeof(std::uint32_t));
    const int view = addView(offset, count * 4, kElementArrayBuffer);
    accessors_.push_back("{\"bufferView\":" + std::to_string(view) +
                         ",\"componentType\":" + std::to_string(kUint32) +
                         ",\"count\":" + num(count) + ",\"type\":\"SCALAR\"}");
    return static_cast<int>(accessors_.size()) - 1;
  }

  [[nodiscard]] const std::vector<std::uint8_t>& bin() const { return bin_; }
  /// Moves the binary buffer out: bin() is empty after.
  [[nodiscard]] std::vector<std::uint8_t> takeBin() { return std::move(bin_); }
  [[nodiscard]] const std::vector<std::string>& views() const { return views_; }
  [[nodiscard]] const std::vector<std::string>& accessors() const { return accessors_; }

 private:
  std::size_t append(const void* data, std::size_t bytes) {
    const std::size_t offset = bin_.size();
    const auto* p = static_cast<const std::uint8_t*>(data);
    bin_.insert(bin_.end(), p, p + bytes);
    while (bin_.size() % 4 != 0) bin_.push_back(0);
    return offset;
  }
  int addView(std::size_t offset, std::size_t bytes, int target) {
    views_.push_back("{\"buffer\":0,\"byteOffset\":" + num(offset) + ",\"byteLength\":" +
                     num(bytes) + ",\"target\":" + std::to_string(target) + "}");
    return static_cast<int>(views_.size()) - 1;
  }

  std::vector<std::uint8_t> bin_;
  std::vector<std::string> views_;
  std::vector<std::string> accessors_;
};

// ---- geometry ----

// An icosphere of unit radius, refined `subdivisions` times (vertices are their own normals).
void icosphere(int subdivisions, std::vector<Eigen::Vector3f>& vertices,
               std::vector<Eigen::Vector3i>& triangles) {
  const float t = (1.0F + std::sqrt(5.0F)) / 2.0F;
  vertices = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
              {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
               {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
               {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& v : vertices) v.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoints;
    const auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoints.find(key);
      if (it != midpoints.end()) return it->second;
      vertices.push_back((vertices[a] + vertices[b]).normalized());
      const int id = static_cast<int>(vertices.size()) - 1;
      midpoints.emplace(key, id);
      return id;
    };
    std::vector<Eigen::Vector3i> refined;
    refined.reserve(triangles.size() * 4);
    for (const auto& f : triangles) {
      const int ab = mid(f[0], f[1]);
      const int bc = mid(f[1], f[2]);
      const int ca = mid(f[2], f[0]);
      refined.emplace_back(f[0], ab, ca);
      refined.emplace_back(f[1], bc, ab);
      refined.emplace_back(f[2], ca, bc);
      refined.emplace_back(ab, bc, ca);
    }
    triangles = std::move(refined);
  }
}

using Cell = std::array<long long, 3>;

struct Prim {
  int mode = 4;
  int position = -1;
  int normal = -1;
  int indices = -1;
  int material = -1;
  std::vector<std::pair<std::string, int>> extra_attributes;
};

struct Node {
  std::string name;
  std::string kind;
  bool visible = false;
  std::vector<Prim> prims;
};

bool validSemantic(const std::string& s) {
  if (s.size() < 2 || s[0] != '_') return false;
  return std::all_of(s.begin() + 1, s.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

}  // namespace

TriangleMesh voxelSurface(const VoxelSet& voxels) {
  voxels.validate();
  TriangleMesh out;
  out.name = voxels.name;
  out.color = voxels.color;
  if (voxels.centers.empty()) return out;
  const double s = voxels.size_m;
  const Eigen::Vector3d origin = voxels.centers.front();
  std::set<Cell> cells;
  for (const auto& c : voxels.centers) {
    const Eigen::Vector3d k = (c - origin) / s;
    cells.insert({std::llround(k.x()), std::llround(k.y()), std::llround(k.z())});
  }
  // Faces left open, by plane: (axis, side, layer) -> the (v, u) cells of the face in the plane,
  // where u is axis + 1 and v axis + 2 (mod 3), so that e_u x e_v = e_axis.
  std::map<std::tuple<int, int, long long>, std::set<std::pair<long long, long long>>> planes;
  for (const Cell& c : cells) {
    for (int axis = 0; axis < 3; ++axis) {
      for (const int side : {-1, 1}) {
        Cell n = c;
        n[axis] += side;
        if (cells.count(n) != 0) continue;
        planes[{axis, side, c[axis]}].insert({c[(axis + 2) % 3], c[(axis + 1) % 3]});
      }
    }
  }
  for (auto& [key, open] : planes) {
    // Plain variables, not structured bindings: the corner lambda captures them (clang 14).
    const int axis = std::get<0>(key);
    const int side = std::get<1>(key);
    const long long layer = std::get<2>(key);
    const int ua = (axis + 1) % 3;
    const int va = (axis + 2) % 3;
    while (!open.empty()) {
      // Greedy rectangles: grow along u from the lowest cell, then along v while whole rows fit.
      const auto [v0, u0] = *open.begin();
      long long w = 1;
      while (open.count({v0, u0 + w}) != 0) ++w;
      long long h = 1;
      for (;; ++h) {
        bool row = true;
        for (long long k = 0; k < w && row; ++k) row = open.count({v0 + h, u0 + k}) != 0;
        if (!row) break;
      }
      for (long long j = 0; j < h; ++j) {
        for (long long k = 0; k < w; ++k) open.erase({v0 + j, u0 + k});
      }
      const double plane = origin[axis] + (static_cast<double>(layer) + 0.5 * side) * s;
      const double ulo = origin[ua] + (static_cast<double>(u0) - 0.5) * s;
      const double uhi = ulo + static_cast<double>(w) * s;
      const double vlo = origin[va] + (static_cast<double>(v0) - 0.5) * s;
      const double vhi = vlo + static_cast<double>(h) * s;
      const auto corner = [&](double u, double v) {
        Eigen::Vector3d p;
        p[axis] = plane;
        p[ua] = u;
        p[va] = v;
        return p.cast<float>().eval();
      };
      const int base = static_cast<int>(out.vertices.size());
      out.vertices.push_back(corner(ulo, vlo));
      out.vertices.push_back(corner(uhi, vlo));
      out.vertices.push_back(corner(uhi, vhi));
      out.vertices.push_back(corner(ulo, vhi));
      Eigen::Vector3f normal = Eigen::Vector3f::Zero();
      normal[axis] = static_cast<float>(side);
      for (int i = 0; i < 4; ++i) out.normals.push_back(normal);
      if (side > 0) {
        out.triangles.emplace_back(base, base + 1, base + 2);
        out.triangles.emplace_back(base, base + 2, base + 3);
      } else {
        out.triangles.emplace_back(base, base + 2, base + 1);
        out.triangles.emplace_back(base, base + 3, base + 2);
      }
    }
  }
  return out;
}

namespace {

// The attributes name polylines of the scene, one finite value per point, under a valid semantic.
void checkGltfOptions(const Scene& scene, const GltfOptions& options) {
  if (options.marker_subdivisions < 0 || options.marker_subdivisions > 5) {
    throw InputError("", "marker_subdivisions", std::to_string(options.marker_subdivisions),
                     "must be in [0, 5]");
  }
  for (const GltfAttribute& a : options.attributes) {
    const auto it = std::find_if(scene.polylines.begin(), scene.polylines.end(),
                                 [&](const Polyline& p) { return p.name == a.layer; });
    if (it == scene.polylines.end()) {
      throw InputError("", "attributes.layer", a.layer, "names no polyline of the scene");
    }
    if (!validSemantic(a.semantic)) {
      throw InputError("", "attributes.semantic", a.semantic,
                       "must be '_' then upper-case letters, digits or '_'");
    }
    if (a.values.size() != it->points.size()) {
      throw InputError(
          "", "attributes.values", std::to_string(a.values.size()),
          "must be one per point of '" + a.layer + "' (" + std::to_string(it->points.size()) + ")");
    }
    for (const float v : a.values) {
      if (!std::isfinite(v)) throw InputError("", "attributes.values", num(v), "must be finite");
    }
  }
}

// The origin: the centre of every layer's bounds, visible or not, in whole metres.
Eigen::Vector3d sceneOrigin(const Scene& scene) {
  Box all;
  for (const auto& m : scene.meshes) {
    for (const auto& v : m.vertices) all.extend(v.cast<double>().eval());
  }
  for (const auto& l : scene.voxels) all.extend(l.bounds());
  for (const auto& l : scene.lines) all.extend(l.bounds());
  for (const auto& l : scene.polylines) all.extend(l.bounds());
  for (const auto& l : scene.markers) all.extend(l.bounds());
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  if (!all.empty()) origin = all.center().array().round().matrix();
  return origin;
}

// Items joined by commas, as a JSON array's contents.
std::string commaList(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += ',';
    out += items[i];
  }
  return out;
}

// One primitive's JSON: its attributes, indices, material and mode.
std::string primitiveJson(const Prim& p) {
  std::string out = std::string("{\"attributes\":{\"POSITION\":") + std::to_string(p.position);
  if (p.normal >= 0) out += ",\"NORMAL\":" + std::to_string(p.normal);
  for (const auto& [semantic, accessor] : p.extra_attributes) {
    out += ',';
    out += jsonString(semantic);
    out += ':';
    out += std::to_string(accessor);
  }
  out += "}";
  if (p.indices >= 0) out += ",\"indices\":" + std::to_string(p.indices);
  out +=
      ",\"material\":" + std::to_string(p.material) + ",\"mode\":" + std::to_string(p.mode) + "}";
  return out;
}

// The scene's layers as glTF nodes (one a layer name), their primitives over one binary buffer,
// and the materials they use, positions relative to `origin`.
class GlbScene {
 public:
  explicit GlbScene(const Eigen::Vector3d& origin) : origin_(origin) {}

  void addMeshes(const std::vector<TriangleMesh>& meshes) {
    for (const TriangleMesh& m : meshes) {
      Node& n = node(m.name, "mesh");
      n.visible = n.visible || m.visible;
      std::vector<Eigen::Vector3f> positions;
      positions.reserve(m.vertices.size());
      for (const auto& v : m.vertices) positions.push_back(rel(v.cast<double>()));
      triangles(n, positions, m.normals, m.triangles, material(m.name, m.color, false, false));
    }
  }

  // Voxel sets of one name (one per leaf size) go into one primitive.
  void addVoxels(const std::vector<VoxelSet>& voxels) {
    std::vector<std::string> names;
    for (const auto& v : voxels) {
      if (std::find(names.begin(), names.end(), v.name) == names.end()) names.push_back(v.name);
    }
    for (const std::string& name : names) addVoxelLayer(voxels, name);
  }

  void addLines(const std::vector<LineSet>& lines) {
    for (const LineSet& l : lines) {
      Node& n = node(l.name, "lines");
      n.visible = n.visible || l.visible;
      if (l.segments.empty()) continue;
      std::vector<Eigen::Vector3f> positions;
      positions.reserve(l.segments.size() * 2);
      for (const auto& [a, c] : l.segments) {
        positions.push_back(rel(a));
        positions.push_back(rel(c));
      }
      Prim p;
      p.mode = 1;
      p.position = b_.vec3(positions, true);
      p.material = material(l.name, l.color, true, false);
      any_unlit_ = true;
      n.prims.push_back(std::move(p));
    }
  }

  void addPolylines(const std::vector<Polyline>& polylines,
                    const std::vector<GltfAttribute>& attributes) {
    for (const Polyline& l : polylines) {
      Node& n = node(l.name, "polyline");
      n.visible = n.visible || l.visible;
      if (l.points.size() < 2) continue;
      std::vector<Eigen::Vector3f> positions;
      positions.reserve(l.points.size());
      for (const auto& q : l.points) positions.push_back(rel(q));
      Prim p;
      p.mode = 3;
      p.position = b_.vec3(positions, true);
      for (const GltfAttribute& a : attributes) {
        if (a.layer == l.name) p.extra_attributes.emplace_back(a.semantic, b_.scalars(a.values));
      }
      p.material = material(l.name, l.color, true, false);
      any_unlit_ = true;
      n.prims.push_back(std::move(p));
    }
  }

  // Each marker an icosphere refined `subdivisions` times, with its own normals.
  void addMarkers(const std::vector<MarkerSet>& markers, int subdivisions) {
    std::vector<Eigen::Vector3f> sphere;
    std::vector<Eigen::Vector3i> sphere_faces;
    icosphere(subdivisions, sphere, sphere_faces);
    for (const MarkerSet& m : markers) {
      Node& n = node(m.name, "markers");
      n.visible = n.visible || m.visible;
      std::vector<Eigen::Vector3f> positions;
      std::vector<Eigen::Vector3f> normals;
      std::vector<Eigen::Vector3i> faces;
      for (const auto& c : m.points) {
        const int base = static_cast<int>(positions.size());
        for (const auto& v : sphere) {
          positions.push_back(rel(c + m.radius_m * v.cast<double>()));
          normals.push_back(v);
        }
        for (const auto& f : sphere_faces) faces.emplace_back((f.array() + base).matrix());
      }
      triangles(n, positions, normals, faces, material(m.name, m.color, false, false));
    }
  }

  // The JSON chunk, padded with spaces to a multiple of 4 bytes.
  [[nodiscard]] std::string json(const GltfOptions& options) const {
    std::string j =
        "{\"asset\":{\"version\":\"2.0\",\"generator\":" + jsonString(options.generator) + "}";
    if (any_unlit_) j += ",\"extensionsUsed\":[\"KHR_materials_unlit\"]";
    j += ",\"scene\":0,\"scenes\":[{\"name\":\"scene\",\"nodes\":[";
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      if (i) j += ',';
      j += std::to_string(i);
    }
    j += "]";
    if (!options.scene_extras_json.empty()) j += ",\"extras\":" + options.scene_extras_json;
    j += "}],\"nodes\":[";
    std::string meshes;
    nodesJson(j, meshes);
    j += "],\"meshes\":[" + meshes + "],\"materials\":[" + commaList(materials_);
    j += "],\"accessors\":[" + commaList(b_.accessors());
    j += "],\"bufferViews\":[" + commaList(b_.views());
    j += "]";
    if (!b_.bin().empty()) j += ",\"buffers\":[{\"byteLength\":" + num(b_.bin().size()) + "}]";
    j += "}";
    while (j.size() % 4 != 0) j += ' ';
    return j;
  }

  [[nodiscard]] Builder& builder() { return b_; }

 private:
  [[nodiscard]] Eigen::Vector3f rel(const Eigen::Vector3d& p) const {
    return (p - origin_).cast<float>().eval();
  }

  // The material of a layer, one per name, colour and shading.
  int material(const std::string& name, const Color& c, bool unlit, bool two_sided) {
    const auto key = std::make_tuple(name, c.r, c.g, c.b, unlit);
    if (const auto it = material_ids_.find(key); it != material_ids_.end()) return it->second;
    std::string m = "{\"name\":" + jsonString(name) +
                    ",\"pbrMetallicRoughness\":{\"baseColorFactor\":[" + num(srgbToLinear(c.r)) +
                    "," + num(srgbToLinear(c.g)) + "," + num(srgbToLinear(c.b)) +
                    ",1],\"metallicFactor\":0,\"roughnessFactor\":1}";
    if (two_sided) m += ",\"doubleSided\":true";
    if (unlit) m += ",\"extensions\":{\"KHR_materials_unlit\":{}}";
    m += ",\"extras\":{\"srgb\":[" + num(c.r) + "," + num(c.g) + "," + num(c.b) + "]}}";
    materials_.push_back(std::move(m));
    const int id = static_cast<int>(materials_.size()) - 1;
    material_ids_.emplace(key, id);
    return id;
  }

  // The node named `name`, added (of `kind`) when there is none yet.
  Node& node(const std::string& name, const std::string& kind) {
    for (Node& n : nodes_) {
      if (n.name == name) return n;
    }
    nodes_.push_back({name, kind, false, {}});
    return nodes_.back();
  }

  void triangles(Node& n, const std::vector<Eigen::Vector3f>& positions,
                 const std::vector<Eigen::Vector3f>& normals,
                 const std::vector<Eigen::Vector3i>& faces, int mat) {
    if (positions.empty() || faces.empty()) return;
    Prim p;
    p.mode = 4;
    p.position = b_.vec3(positions, true);
    if (!normals.empty() && normals.size() == positions.size()) p.normal = b_.vec3(normals, false);
    p.indices = b_.indices(faces);
    p.material = mat;
    n.prims.push_back(std::move(p));
  }

  void addVoxelLayer(const std::vector<VoxelSet>& voxels, const std::string& name) {
    std::vector<Eigen::Vector3f> positions;
    std::vector<Eigen::Vector3f> normals;
    std::vector<Eigen::Vector3i> faces;
    std::map<std::tuple<float, float, float>, int> corner_ids;
    Color color;
    bool visible = false;
    for (const VoxelSet& v : voxels) {
      if (v.name != name) continue;
      color = v.color;
      visible = visible || v.visible;
      // Corners shared by the rectangles, no NORMAL: glTF viewers shade such a primitive flat
      // (the specification asks for flat normals where none are given). A third of the bytes.
      const TriangleMesh surface = voxelSurface(v);
      std::vector<int> id(surface.vertices.size());
      for (std::size_t k = 0; k < surface.vertices.size(); ++k) {
        const Eigen::Vector3f p = rel(surface.vertices[k].cast<double>());
        const auto [it, added] = corner_ids.try_emplace(std::make_tuple(p.x(), p.y(), p.z()),
                                                        static_cast<int>(positions.size()));
        if (added) positions.push_back(p);
        id[k] = it->second;
      }
      for (const auto& f : surface.triangles) faces.emplace_back(id[f[0]], id[f[1]], id[f[2]]);
    }
    Node& n = node(name, "voxels");
    n.visible = n.visible || visible;
    triangles(n, positions, normals, faces, material(name, color, false, false));
  }

  // The nodes' JSON into `j`, the meshes of those with primitives into `meshes`.
  void nodesJson(std::string& j, std::string& meshes) const {
    int mesh_count = 0;
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      const Node& n = nodes_[i];
      if (i) j += ',';
      j += "{\"name\":" + jsonString(n.name);
      if (!n.prims.empty()) {
        j += ",\"mesh\":" + std::to_string(mesh_count++);
        if (!meshes.empty()) meshes += ',';
        meshes += "{\"name\":" + jsonString(n.name) + ",\"primitives\":[";
        for (std::size_t k = 0; k < n.prims.size(); ++k) {
          if (k) meshes += ',';
          meshes += primitiveJson(n.prims[k]);
        }
        meshes += "]}";
      }
      j += ",\"translation\":[" + num(origin_.x()) + "," + num(origin_.y()) + "," +
           num(origin_.z()) + "],\"extras\":{\"kind\":" + jsonString(n.kind) +
           ",\"visible\":" + (n.visible ? "true" : "false") + "}}";
    }
  }

  Eigen::Vector3d origin_;
  Builder b_;
  std::vector<std::string> materials_;
  std::map<std::tuple<std::string, float, float, float, bool>, int> material_ids_;
  bool any_unlit_ = false;
  std::vector<Node> nodes_;
};

// GLB: header, JSON chunk, BIN chunk (little-endian words). The header, the JSON chunk and the BIN
// chunk's header are put in front of the binary buffer in its own storage: no second whole copy
// of the buffer (none at all when its capacity has room).
std::vector<std::uint8_t> glbBytes(const std::string& j, Builder& b) {
  const std::size_t bin_size = b.bin().size();
  const std::size_t total = 12 + 8 + j.size() + (bin_size == 0 ? 0 : 8 + bin_size);
  std::vector<std::uint8_t> head;
  head.reserve(total - bin_size);
  const auto word = [&](std::uint32_t v) {
    for (int k = 0; k < 4; ++k) head.push_back(static_cast<std::uint8_t>((v >> (8 * k)) & 0xFFU));
  };
  word(0x46546C67U);  // "glTF"
  word(2);
  word(static_cast<std::uint32_t>(total));
  word(static_cast<std::uint32_t>(j.size()));
  word(0x4E4F534AU);  // "JSON"
  head.insert(head.end(), j.begin(), j.end());
  if (bin_size != 0) {
    word(static_cast<std::uint32_t>(bin_size));
    word(0x004E4942U);  // "BIN"
  }
  std::vector<std::uint8_t> glb = b.takeBin();
  glb.insert(glb.begin(), head.begin(), head.end());
  return glb;
}

}  // namespace

std::vector<std::uint8_t> encodeGlb(const Scene& scene, const GltfOptions& options) {
  scene.validate();
  checkGltfOptions(scene, options);
  GlbScene glb(sceneOrigin(scene));
  glb.addMeshes(scene.meshes);
  glb.addVoxels(scene.voxels);
  glb.addLines(scene.lines);
  glb.addPolylines(scene.polylines, options.attributes);
  glb.addMarkers(scene.markers, options.marker_subdivisions);
  return glbBytes(glb.json(options), glb.builder());
}

}  // namespace rope::render
