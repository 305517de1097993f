#include "rope/sim/mesh_inspection.h"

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

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::string trimmed(const std::string& text) {
  const auto b = text.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = text.find_last_not_of(" \t\r\n");
  return text.substr(b, e - b + 1);
}

// An XML attribute's value inside one tag's text (`name="value"` or `name='value'`).
std::optional<std::string> xmlAttribute(const std::string& tag, const std::string& name) {
  for (std::size_t at = tag.find(name); at != std::string::npos; at = tag.find(name, at + 1)) {
    if (at > 0 && !std::isspace(static_cast<unsigned char>(tag[at - 1]))) continue;
    std::size_t k = at + name.size();
    while (k < tag.size() && std::isspace(static_cast<unsigned char>(tag[k]))) ++k;
    if (k >= tag.size() || tag[k] != '=') continue;
    ++k;
    while (k < tag.size() && std::isspace(static_cast<unsigned char>(tag[k]))) ++k;
    if (k >= tag.size() || (tag[k] != '"' && tag[k] != '\'')) continue;
    const auto end = tag.find(tag[k], k + 1);
    if (end == std::string::npos) return std::nullopt;
    return tag.substr(k + 1, end - k - 1);
  }
  return std::nullopt;
}

std::optional<double> number(const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(trimmed(text), &used);
    if (used == 0 || !std::isfinite(v)) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// COLLADA: the <asset> element's <up_axis> and <unit>, read from the text.
void readColladaTag(const std::string& head, MeshFileTag& tag) {
  const auto asset = head.find("<asset");
  if (asset == std::string::npos) return;
  auto asset_end = head.find("</asset>", asset);
  if (asset_end == std::string::npos) asset_end = head.size();
  const std::string a = head.substr(asset, asset_end - asset);
  const auto up = a.find("<up_axis>");
  if (up != std::string::npos) {
    const auto end = a.find('<', up + 9);
    if (end != std::string::npos) tag.up_axis = trimmed(a.substr(up + 9, end - up - 9));
  }
  const auto unit = a.find("<unit");
  if (unit != std::string::npos) {
    const auto end = a.find('>', unit);
    const std::string u = a.substr(unit, end == std::string::npos ? std::string::npos : end - unit);
    if (const auto meter = xmlAttribute(u, "meter")) {
      if (const auto v = number(*meter); v && *v > 0.0) tag.unit_m = *v;
    }
    if (const auto name = xmlAttribute(u, "name")) tag.unit_name = *name;
  }
}

// FBX, ASCII: `P: "UpAxis", "int", "Integer", "",1`; binary: the same property record, its
// strings each 'S' + uint32 length + bytes and the value 'I' int32, 'L' int64 or 'D' double.
std::optional<double> fbxProperty(const std::string& head, const std::string& name, bool binary) {
  if (!binary) {
    const std::string key = "\"" + name + "\"";
    const auto at = head.find(key);
    if (at == std::string::npos) return std::nullopt;
    const auto eol = head.find('\n', at);
    const std::string line = head.substr(at, eol == std::string::npos ? std::string::npos : eol - at);
    const auto comma = line.rfind(',');
    if (comma == std::string::npos) return std::nullopt;
    return number(line.substr(comma + 1));
  }
  std::string key(1, 'S');
  const auto len = static_cast<std::uint32_t>(name.size());
  key.append(reinterpret_cast<const char*>(&len), 4);
  key += name;
  const auto at = head.find(key);
  if (at == std::string::npos) return std::nullopt;
  std::size_t k = at + key.size();
  for (int field = 0; field < 8 && k < head.size(); ++field) {
    const char type = head[k++];
    if (type == 'S') {
      if (head.size() - k < 4) return std::nullopt;
      std::uint32_t n = 0;
      std::memcpy(&n, head.data() + k, 4);
      k += 4 + n;
    } else if (type == 'I' && head.size() - k >= 4) {
      std::int32_t v = 0;
      std::memcpy(&v, head.data() + k, 4);
      return v;
    } else if (type == 'L' && head.size() - k >= 8) {
      std::int64_t v = 0;
      std::memcpy(&v, head.data() + k, 8);
      return static_cast<double>(v);
    } else if (type == 'D' && head.size() - k >= 8) {
      double v = 0.0;
      std::memcpy(&v, head.data() + k, 8);
      return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
    } else {
      return std::nullopt;
    }
  }
  return std::nullopt;
}

void readFbxTag(const std::string& head, MeshFileTag& tag) {
  const bool binary = head.rfind("Kaydara FBX Binary", 0) == 0;
  const auto axis = fbxProperty(head, "UpAxis", binary);
  if (axis && (*axis == 0.0 || *axis == 1.0 || *axis == 2.0)) {
    const auto sign = fbxProperty(head, "UpAxisSign", binary);
    tag.up_axis = std::string(sign && *sign < 0.0 ? "-" : "+") +
                  static_cast<char>('X' + static_cast<int>(*axis));
  }
  if (const auto unit = fbxProperty(head, "UnitScaleFactor", binary); unit && *unit > 0.0) {
    tag.unit_m = *unit / 100.0;  // centimetres per file unit
  }
}

}  // namespace

MeshFileTag readMeshFileTag(const std::string& file) {
  MeshFileTag tag;
  const std::string ext = lower(std::filesystem::path(file).extension().string());
  if (ext == ".dae") {
    tag.format = "COLLADA";
  } else if (ext == ".fbx") {
    tag.format = "FBX";
  } else if (ext.size() > 1) {
    tag.format = ext.substr(1);
    std::transform(tag.format.begin(), tag.format.end(), tag.format.begin(),
                   [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  }
  tag.can_tag = tag.format == "COLLADA" || tag.format == "FBX";
  if (!tag.can_tag) return tag;
  std::ifstream in(file, std::ios::binary);
  std::string head(std::size_t{1} << 20, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  if (tag.format == "COLLADA") {
    readColladaTag(head, tag);
  } else {
    readFbxTag(head, tag);
  }
  return tag;
}

namespace {

constexpr double kPi = 3.14159265358979323846;
// Faces within this of an axis count as floors or roofs for it.
const double kHorizontalCos = std::cos(25.0 * kPi / 180.0);
// Faces within this of an axis are level ground (or a flat back) for it.
const double kLevelCos = std::cos(10.0 * kPi / 180.0);

int pairOf(UpAxis a) { return static_cast<int>(a) % 3; }
bool isMinus(UpAxis a) { return static_cast<int>(a) >= 3; }
UpAxis axisOf(int pair, bool minus) { return static_cast<UpAxis>(pair + (minus ? 3 : 0)); }
UpAxis opposite(UpAxis a) { return axisOf(pairOf(a), !isMinus(a)); }
Eigen::Vector3d unit(UpAxis a) {
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  u[pairOf(a)] = isMinus(a) ? -1.0 : 1.0;
  return u;
}
// The axis a unit vector along a coordinate axis is (the largest component's).
UpAxis axisAlong(const Eigen::Vector3d& v) {
  Eigen::Index i = 0;
  v.cwiseAbs().maxCoeff(&i);
  return axisOf(static_cast<int>(i), v[i] < 0.0);
}

// Boundary loops: the boundary edges (used by one triangle) chained head to tail in the
// direction their triangle runs them. Returns each loop's vector area.
std::vector<Eigen::Vector3d> openingVectorAreas(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> uses;  // undirected edge -> uses
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a != b) ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  std::multimap<int, int> next;  // boundary edge a -> b, as its triangle runs it
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a != b && uses[{std::min(a, b), std::max(a, b)}] == 1) next.emplace(a, b);
    }
  }
  std::vector<Eigen::Vector3d> loops;
  while (!next.empty()) {
    auto it = next.begin();
    const int start = it->first;
    int at = start;
    const Eigen::Vector3d origin = mesh.vertices[start].cast<double>();
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    while (it != next.end()) {
      const int b = it->second;
      next.erase(it);
      const Eigen::Vector3d p = mesh.vertices[at].cast<double>() - origin;
      const Eigen::Vector3d q = mesh.vertices[b].cast<double>() - origin;
      s += 0.5 * p.cross(q);
      at = b;
      if (at == start) break;
      it = next.find(at);
    }
    loops.push_back(s);
  }
  return loops;
}

}  // namespace

UpAxisHint hintUpAxis(const TriangleMesh& mesh, MeshOrientation orientation) {
  UpAxisHint h;
  const std::size_t n = mesh.triangles.size();
  const Eigen::AlignedBox3d box = mesh.bounds();
  if (n == 0 || box.isEmpty()) {
    h.reason = "the mesh is empty";
    return h;
  }
  const Eigen::Vector3d lo = box.min();
  const Eigen::Vector3d ext = box.sizes().cwiseMax(1e-9);
  std::vector<Eigen::Vector3d> normal(n), centre(n);
  std::vector<double> area(n);
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[i];
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    const Eigen::Vector3d x = (b - a).cross(c - a);
    const double norm = x.norm();
    area[i] = 0.5 * norm;
    normal[i] = norm > 0.0 ? Eigen::Vector3d(x / norm) : Eigen::Vector3d::Zero();
    centre[i] = (a + b + c) / 3.0;
    total += area[i];
  }
  if (!(total > 0.0)) {
    h.reason = "the mesh has no area";
    return h;
  }
  // Pairs of triangles that share an edge, for the patches.
  std::vector<std::pair<std::uint64_t, int>> edges;
  edges.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(t[k]);
      const auto b = static_cast<std::uint32_t>(t[(k + 1) % 3]);
      if (a == b) continue;
      edges.emplace_back((static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b),
                         static_cast<int>(i));
    }
  }
  std::sort(edges.begin(), edges.end());
  // Heights along an axis: 0 at the bounds' lowest point, 1 at the highest.
  const auto height = [&](UpAxis a, const Eigen::Vector3d& p) {
    const int i = pairOf(a);
    const double t = (p[i] - lo[i]) / ext[i];
    return isMinus(a) ? 1.0 - t : t;
  };
  for (int k = 0; k < 6; ++k) {
    UpAxisEvidence& e = h.axes[static_cast<std::size_t>(k)];
    e.axis = static_cast<UpAxis>(k);
    const Eigen::Vector3d u = unit(e.axis);
    std::vector<char> in(n, 0);
    double weighted = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (normal[i].dot(u) >= kLevelCos) e.level_m2 += area[i];
      if (normal[i].dot(u) < kHorizontalCos) continue;
      in[i] = 1;
      e.up_facing_m2 += area[i];
      weighted += area[i] * height(e.axis, centre[i]);
    }
    if (e.up_facing_m2 > 0.0) e.up_facing_height = weighted / e.up_facing_m2;
    std::vector<int> parent(n);
    std::iota(parent.begin(), parent.end(), 0);
    for (std::size_t j = 1; j < edges.size(); ++j) {
      if (edges[j].first != edges[j - 1].first) continue;
      const int p = edges[j].second, q = edges[j - 1].second;
      if (!in[p] || !in[q]) continue;
      const int rp = findRoot(parent, p), rq = findRoot(parent, q);
      if (rp != rq) parent[std::max(rp, rq)] = std::min(rp, rq);
    }
    std::vector<double> patch(n, 0.0), patch_h(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      if (!in[i]) continue;
      const int r = findRoot(parent, static_cast<int>(i));
      patch[r] += area[i];
      patch_h[r] += area[i] * height(e.axis, centre[i]);
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (patch[i] > e.largest_patch_m2) {
        e.largest_patch_m2 = patch[i];
        e.largest_patch_height = patch_h[i] / patch[i];
      }
    }
  }
  // The vertical pair.
  const std::vector<Eigen::Vector3d> loops = openingVectorAreas(mesh);
  h.opening_loops = loops.size();
  double opening_area = 0.0;
  for (const auto& s : loops) opening_area += s.norm();
  std::array<int, 3> order = {0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int a, int b) { return ext[a] < ext[b]; });
  const bool flat = ext[order[0]] < 0.5 * ext[order[1]];
  double best_share = 0.0;
  for (int i = 0; i < 3; ++i) {
    h.horizontal_share[i] = (h.axes[i].up_facing_m2 + h.axes[i + 3].up_facing_m2) / total;
    for (std::size_t f = 0; f < n; ++f) h.normal_moment[i] += area[f] * normal[f][i] * normal[f][i];
    h.normal_moment[i] /= total;
    best_share = std::max(best_share, h.horizontal_share[i]);
    h.thinnest[i] = flat && order[0] == i;
    if (opening_area > 0.0) {
      double across = 0.0;
      for (const auto& s : loops) {
        const double norm = s.norm();
        if (norm > 0.0) across += s[i] * s[i] / norm;
      }
      h.openings_across[i] = across / opening_area;
    }
  }
  // How much of the mesh the openings are: a tile's ends weigh, a few small holes do not.
  const double opening_weight = std::min(1.0, 4.0 * opening_area / total);
  std::array<double, 3> distinct{};
  double best_level = 0.0, best_distinct = 0.0;
  for (int i = 0; i < 3; ++i) {
    h.level_share[i] = (h.axes[i].level_m2 + h.axes[i + 3].level_m2) / total;
    best_level = std::max(best_level, h.level_share[i]);
    const double others = 0.5 * (h.normal_moment[(i + 1) % 3] + h.normal_moment[(i + 2) % 3]);
    distinct[i] = std::abs(h.normal_moment[i] - others);
    best_distinct = std::max(best_distinct, distinct[i]);
  }
  for (int i = 0; i < 3; ++i) {
    // Floors without roofs along the axis (a roofless mine, a tile whose backs are arched): the
    // axis is vertical, and an opening across it is the open top, not a tile end.
    const double up = h.axes[i].up_facing_m2, down = h.axes[i + 3].up_facing_m2;
    const double lopsided = up + down > 0.0 ? std::abs(up - down) / (up + down) : 0.0;
    h.pair_score[i] = (best_share > 0.0 ? h.horizontal_share[i] / best_share : 0.0) +
                      (best_level > 0.0 ? h.level_share[i] / best_level : 0.0) +
                      (best_distinct > 0.0 ? distinct[i] / best_distinct : 0.0) + lopsided +
                      (h.thinnest[i] ? 0.5 : 0.0) -
                      opening_weight * h.openings_across[i] * (1.0 - lopsided);
  }
  // The sign, with the orientation: the floors are the faces that face up.
  bool inside_out = orientation == MeshOrientation::kFacesRock;
  const auto ratio = [](double a, double b) { return a + b > 0.0 ? (a - b) / (a + b) : 0.0; };
  const auto fill = [&](bool io) {
    for (int k = 0; k < 6; ++k) {
      UpAxisEvidence& e = h.axes[static_cast<std::size_t>(k)];
      const UpAxisEvidence& f = h.axes[static_cast<std::size_t>(io ? opposite(e.axis) : e.axis)];
      const UpAxisEvidence& r = h.axes[static_cast<std::size_t>(io ? e.axis : opposite(e.axis))];
      e.floor_over_roof = ratio(f.up_facing_m2, r.up_facing_m2);
      e.patch_floor_over_roof = ratio(f.largest_patch_m2, r.largest_patch_m2);
      e.level_floor_over_roof = ratio(f.level_m2, r.level_m2);
      const double floor_h = io ? 1.0 - f.largest_patch_height : f.largest_patch_height;
      e.floor_low = f.largest_patch_m2 > 0.0 ? 1.0 - 2.0 * floor_h : 0.0;
    }
    for (int k = 0; k < 6; ++k) {
      UpAxisEvidence& e = h.axes[static_cast<std::size_t>(k)];
      const UpAxisEvidence& o = h.axes[static_cast<std::size_t>(opposite(e.axis))];
      e.sign = 0.25 * (e.floor_over_roof + e.patch_floor_over_roof + e.level_floor_over_roof) +
               0.125 * (e.floor_low - o.floor_low);
      e.score = h.pair_score[pairOf(e.axis)] + e.sign;
    }
  };
  fill(inside_out);
  std::array<int, 3> pairs = {0, 1, 2};
  std::sort(pairs.begin(), pairs.end(),
            [&](int a, int b) { return h.pair_score[a] > h.pair_score[b]; });
  const int v = pairs[0];
  const double pair_margin = h.pair_score[v] - h.pair_score[pairs[1]];
  // The sign within the vertical pair.
  const auto signOf = [&](int pair) { return h.axes[static_cast<std::size_t>(pair)].sign; };
  if (orientation == MeshOrientation::kUndetermined) {
    // The dominant near-horizontal surface is the floor: if, taken as it faces, it lies at the
    // top (the walls hanging from it), the mesh is inside out.
    const bool plus = signOf(v) >= 0.0;
    const UpAxisEvidence& facing = h.axes[static_cast<std::size_t>(axisOf(v, !plus))];
    if (facing.largest_patch_m2 > 0.0 && facing.largest_patch_height > 0.5) {
      inside_out = true;
      h.inside_out_inferred = true;
      fill(true);
    }
  }
  h.inside_out = inside_out;
  const double sign = signOf(v);
  const UpAxis best = axisOf(v, sign < 0.0);
  const double pair_conf = std::clamp(pair_margin / 0.3, 0.0, 1.0);
  const double sign_conf = std::clamp(std::abs(sign) / 0.1, 0.0, 1.0);
  h.confidence = std::min(pair_conf, sign_conf);
  const std::string name = std::string(1, static_cast<char>('x' + v));
  if (pair_conf >= 0.5) h.vertical = v;
  if (pair_conf < 0.5) {
    h.reason = "the vertical axis is not clear: " + std::string(1, static_cast<char>('x' + v)) +
               " scores " + fmt(h.pair_score[v]) + ", " +
               std::string(1, static_cast<char>('x' + pairs[1])) + " " +
               fmt(h.pair_score[pairs[1]]) +
               " (near-horizontal and level area, normal moment, flatness, openings)";
  } else if (sign_conf < 0.5) {
    h.reason = name + " is vertical, but which way is up cannot be told: floors and roofs along " +
               name + " are alike (floor against roof " + fmt(sign) + ")";
  } else {
    h.axis = best;
    h.reason = "floors face " + toString(best) + " (" + name + " vertical: near-horizontal area " +
               fmt(100.0 * h.horizontal_share[v], 0) + "% of the mesh, level " +
               fmt(100.0 * h.level_share[v], 0) + "%, pair score " + fmt(h.pair_score[v]) +
               " against " + fmt(h.pair_score[pairs[1]]) + "; floor against roof " +
               fmt(std::abs(sign)) + ")" + (inside_out ? ", the mesh taken inside out" : "");
  }
  return h;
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
    return "the " + tag.format + " file says nothing of its up axis (the format has no tag; "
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
    r.findings.push_back(
        name + ": " + frame + "but its floors face " + a + ", not z (" + h.reason +
        ", confidence " + fmt(h.confidence) + "): the mesh is not Z up; set "
        "mesh_options.up_axis: " + a + (given ? " applied after it (composed below)" : ""));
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
                         fmt(v0, 1) + " m^3, rope wants them to face the free space); set "
                         "mesh_options.flip_winding: " + (r.closed ? "true" : "auto"));
    fix.flip_winding = r.closed ? FlipWinding::kTrue : FlipWinding::kAuto;
  } else if (r.orientation == MeshOrientation::kUndetermined && r.up_axis_hint.inside_out_inferred &&
             r.up_axis_hint.axis) {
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
      option = "mesh_options.min_component_triangles: " +
               std::to_string(fix.min_component_triangles);
    } else {
      const double cut = std::isfinite(z.smallest_kept_diagonal)
                             ? 0.5 * (z.largest_stray_diagonal + z.smallest_kept_diagonal)
                             : z.largest_stray_diagonal * 1.1 + 0.01;
      fix.min_component_size_m = std::ceil(cut * 100.0) / 100.0;
      option = "mesh_options.min_component_size_m: " + fmt(fix.min_component_size_m);
    }
    r.findings.push_back(name + ": " + std::to_string(r.stray_components) +
                         " stray components (" + std::to_string(r.stray_triangles) +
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
                       unit + " would be (drifts are 2-30 m wide) and the file names no unit; "
                       "set mesh_options.scale: " + fmt(fix.scale));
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
    r.findings.push_back(
        "the given region is turned with the up axis (" + toString(g.up_axis) + " -> " +
        toString(o.up_axis) + "): check it in the new frame");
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
  if (o.min_component_triangles > 0) f << " --min-component-triangles " << o.min_component_triangles;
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
    if ((!sides || r.region_floor_z) && std::isfinite(b.min().z())) f << " --floor-z " << fmt(b.min().z());
    if ((!sides || r.region_ceiling_z) && std::isfinite(b.max().z())) f << " --ceiling-z " << fmt(b.max().z());
  }
  const std::string s = f.str();
  return s.empty() ? s : s.substr(1);
}

}  // namespace rope::sim
