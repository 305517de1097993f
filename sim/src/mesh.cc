#include "rope/sim/mesh.h"

#include "rope/sim/atomic_file.h"
#include "rope/sim/errors.h"
#include "rope/sim/limits.h"

#include "isolated_call.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <csignal>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>
#include <sstream>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace rope::sim {
namespace {

// Reads a numeric metadata entry whatever its stored type.
bool metaNumber(const aiMetadata* meta, const char* key, double& out) {
  if (meta == nullptr) return false;
  for (unsigned i = 0; i < meta->mNumProperties; ++i) {
    if (std::string(meta->mKeys[i].C_Str()) != key) continue;
    const aiMetadataEntry& e = meta->mValues[i];
    switch (e.mType) {
      case AI_INT32: out = *static_cast<const int32_t*>(e.mData); return true;
      case AI_UINT64: out = static_cast<double>(*static_cast<const uint64_t*>(e.mData)); return true;
      case AI_FLOAT: out = *static_cast<const float*>(e.mData); return true;
      case AI_DOUBLE: out = *static_cast<const double*>(e.mData); return true;
      default: return false;
    }
  }
  return false;
}

std::string metaString(const aiMetadata* meta, const char* key) {
  if (meta == nullptr) return {};
  aiString s;
  if (meta->Get(key, s)) return s.C_Str();
  return {};
}

// Merges every mesh of the node tree into `out` with its node transform. Walks the tree with an
// explicit stack (a crafted file cannot overflow the call stack) and checks every index before it
// is used: the node's mesh ids, each face's vertex ids, and the caps on the merged size.
void collect(const aiScene& scene, const aiMatrix4x4& fix, const std::string& path,
             TriangleMesh& out) {
  struct Item {
    const aiNode* node;
    aiMatrix4x4 parent;
  };
  std::vector<Item> stack{{scene.mRootNode, fix}};
  std::size_t visited = 0;
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    if (item.node == nullptr) throw InputError(path, "node", "", "mesh file has a null scene node");
    if (++visited > limits::kMaxMeshTriangles) {
      throw InputError(path, "nodes", std::to_string(visited), "mesh file has too many scene nodes");
    }
    const aiNode& node = *item.node;
    const aiMatrix4x4 m = item.parent * node.mTransformation;
    for (unsigned k = 0; k < node.mNumMeshes; ++k) {
      const unsigned id = node.mMeshes[k];
      if (id >= scene.mNumMeshes || scene.mMeshes[id] == nullptr) {
        throw InputError(path, "node mesh index", std::to_string(id),
                         "out of range (the file has " + std::to_string(scene.mNumMeshes) +
                             " meshes)");
      }
      const aiMesh& mesh = *scene.mMeshes[id];
      const std::size_t nv = mesh.mNumVertices;
      if (nv > 0 && mesh.mVertices == nullptr) {
        throw InputError(path, "vertices", "", "mesh file has a mesh without vertex data");
      }
      if (out.vertices.size() + nv > limits::kMaxMeshVertices) {
        throw InputError(path, "vertices", std::to_string(out.vertices.size() + nv),
                         "more than the limit of " + std::to_string(limits::kMaxMeshVertices) +
                             " vertices");
      }
      if (out.triangles.size() + mesh.mNumFaces > limits::kMaxMeshTriangles) {
        throw InputError(path, "faces", std::to_string(out.triangles.size() + mesh.mNumFaces),
                         "more than the limit of " + std::to_string(limits::kMaxMeshTriangles) +
                             " triangles");
      }
      const int base = static_cast<int>(out.vertices.size());
      out.vertices.reserve(out.vertices.size() + nv);
      for (std::size_t v = 0; v < nv; ++v) {
        const aiVector3D p = m * mesh.mVertices[v];
        out.vertices.emplace_back(p.x, p.y, p.z);
      }
      if (mesh.mNumFaces > 0 && mesh.mFaces == nullptr) {
        throw InputError(path, "faces", "", "mesh file has a mesh without face data");
      }
      for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices != 3) continue;
        if (face.mIndices == nullptr) {
          throw InputError(path, "face " + std::to_string(f), "", "face without vertex indices");
        }
        Eigen::Vector3i t;
        for (int c = 0; c < 3; ++c) {
          const unsigned index = face.mIndices[c];
          if (index >= nv) {
            throw InputError(path, "face " + std::to_string(f), std::to_string(index),
                             "vertex index out of range (the mesh has " + std::to_string(nv) +
                                 " vertices)");
          }
          t[c] = base + static_cast<int>(index);
        }
        out.triangles.push_back(t);
      }
    }
    if (node.mNumChildren > 0 && node.mChildren == nullptr) {
      throw InputError(path, "node", "", "mesh file has a scene node without its children");
    }
    for (unsigned c = node.mNumChildren; c-- > 0;) stack.push_back({node.mChildren[c], m});
  }
}
}  // namespace

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& v : vertices) box.extend(v.cast<double>());
  return box;
}

MeshTopology analyseTopology(const TriangleMesh& mesh) {
  MeshTopology topo;
  // Key: (min, max) vertex pair; value: uses in the min->max direction, uses in the other.
  std::vector<std::pair<std::uint64_t, int>> directed;
  directed.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) {
      ++topo.degenerate_triangles;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(t[k]);
      const auto b = static_cast<std::uint32_t>(t[(k + 1) % 3]);
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      directed.emplace_back(key, a < b ? 1 : -1);
    }
  }
  std::sort(directed.begin(), directed.end());
  for (std::size_t i = 0; i < directed.size();) {
    std::size_t j = i;
    int forward = 0;
    int backward = 0;
    while (j < directed.size() && directed[j].first == directed[i].first) {
      (directed[j].second > 0 ? forward : backward) += 1;
      ++j;
    }
    ++topo.edges;
    const int uses = forward + backward;
    if (uses == 1) ++topo.boundary_edges;
    if (uses > 2) ++topo.nonmanifold_edges;
    if (uses == 2 && forward != 1) ++topo.inconsistent_edges;
    i = j;
  }
  return topo;
}

double enclosedVolume_m3(const TriangleMesh& mesh) {
  double six_v = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    six_v += a.dot(b.cross(c));
  }
  return -six_v / 6.0;  // outward-facing triangles give a positive sum
}

namespace {

// Byte size of a PLY scalar type, 0 for an unknown one.
std::size_t plyTypeBytes(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") {
    return 4;
  }
  if (t == "double" || t == "float64") return 8;
  return 0;
}

// assimp sizes its arrays from a PLY header's element counts before reading a byte of them: a
// header that promises 10^8 faces in a 1.5 MB file costs 30 s and 1.5 GB. Checks the counts
// against the caps and against what the rest of the file can hold (each element takes at least
// its fixed-size properties and list counts in binary, two characters a property in ASCII).
void checkPlyHeader(const std::string& path, std::uintmax_t file_bytes) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) return;  // not PLY
  // assimp takes any file starting "ply" as PLY, and its ASCII reader spins on some malformed
  // headers (fuzz_mesh_ply): only a well-formed first line goes on.
  if (line != "ply" && line != "ply\r") {
    throw InputError(path, "header", "", "the first line of a PLY file must be 'ply' alone");
  }
  bool ascii = false;
  struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::size_t min_bytes = 0;
    std::size_t properties = 0;
  };
  std::vector<Element> elements;
  std::size_t header_bytes = line.size() + 1;
  for (int lines = 0; std::getline(in, line); ++lines) {
    header_bytes += line.size() + 1;
    if (lines > 10'000 || header_bytes > (1U << 20)) {
      throw InputError(path, "header", "", "PLY header without end_header in its first 1 MB");
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "end_header") {
      const std::uintmax_t left = file_bytes > header_bytes ? file_bytes - header_bytes : 0;
      std::uintmax_t need = 0;
      for (const Element& e : elements) {
        const std::size_t per = ascii ? 2 * std::max<std::size_t>(e.properties, 1) : e.min_bytes;
        if (per > 0 && e.count > (left + per) / per) {
          throw InputError(path, "element " + e.name, std::to_string(e.count),
                           "the PLY header declares more elements than the file's " +
                               std::to_string(left) + " bytes of data can hold");
        }
        need += e.count * per;
      }
      if (need > left) {
        throw InputError(path, "header", "", "the PLY header declares more data than the file's " +
                                                 std::to_string(left) + " bytes hold");
      }
      return;
    }
    if (key == "format") {
      std::string f;
      words >> f;
      ascii = f == "ascii";
    } else if (key == "element") {
      Element e;
      std::string count;
      words >> e.name >> count;
      if (count.empty() || count.find_first_not_of("0123456789") != std::string::npos ||
          count.size() > 12) {
        throw InputError(path, "element " + e.name, count, "expected an element count");
      }
      e.count = std::stoull(count);
      const bool face = e.name == "face" || e.name == "tristrips";
      const std::uint64_t cap = face ? limits::kMaxMeshTriangles : limits::kMaxMeshVertices;
      if (e.count > cap) {
        throw InputError(path, "element " + e.name, count,
                         "more than the limit of " + std::to_string(cap));
      }
      elements.push_back(e);
    } else if (key == "property" && !elements.empty()) {
      std::string type;
      words >> type;
      Element& e = elements.back();
      ++e.properties;
      if (type == "list") {
        std::string count_type;
        words >> count_type;
        e.min_bytes += plyTypeBytes(count_type);
      } else {
        e.min_bytes += plyTypeBytes(type);
      }
    }
  }
  // No `end_header` line at all (assimp's ASCII reader spins on such a file: fuzz_mesh_ply).
  throw InputError(path, "header", "", "PLY header without an end_header line");
}

// ---- Leniency about what is not geometry -------------------------------------------------------
// assimp's data-structure validation refuses files that every viewer shows (two cameras named
// "Camera", a camera whose node name is shared); rope needs the validation for the geometry only
// (a face index out of range crashes the post-processing steps otherwise). What follows makes such
// files pass it. It runs on the scene as read, before the validation: every pointer is checked,
// and whatever looks damaged is left for the validation to report.

// A name as assimp stores it, read without trusting its length field.
std::string nameOf(const aiString& s) { return std::string(s.data, strnlen(s.data, sizeof s.data)); }

// A name fit for a warning line: printable ASCII, not too long.
std::string shown(const std::string& name) {
  std::string out;
  for (const char c : name.substr(0, 80)) out += c >= 0x20 && c < 0x7f ? c : '?';
  if (name.size() > 80) out += "...";
  return "'" + out + "'";
}

std::string shownList(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t k = 0; k < names.size() && k < 5; ++k) out += (k > 0 ? ", " : "") + shown(names[k]);
  if (names.size() > 5) out += ", ...";
  return out;
}

// Unique names: "base.1", "base.2", ... none of which is in `used` (then added to it).
struct NamePool {
  std::unordered_set<std::string> used;
  std::string fresh(const std::string& base) {
    const std::string stem = base.substr(0, 900);  // aiString::Set ignores names over 1023 bytes
    for (unsigned k = 1;; ++k) {
      std::string name = stem + "." + std::to_string(k);
      if (used.insert(name).second) return name;
    }
  }
};

// The scene's nodes in pre-order (the order assimp's COLLADA reader makes cameras and lights in),
// each visited once.
std::vector<aiNode*> nodesInOrder(aiNode* root) {
  std::vector<aiNode*> out;
  std::unordered_set<const aiNode*> seen;
  std::vector<aiNode*> stack{root};
  while (!stack.empty()) {
    aiNode* node = stack.back();
    stack.pop_back();
    if (node == nullptr || !seen.insert(node).second) continue;
    out.push_back(node);
    if (node->mChildren == nullptr) continue;
    for (unsigned c = node->mNumChildren; c-- > 0;) stack.push_back(node->mChildren[c]);
  }
  return out;
}

// Entries sharing one name, in index order, grouped in the order of their first appearance.
template <typename T>
std::vector<std::pair<std::string, std::vector<unsigned>>> byName(T* const* items, unsigned count) {
  std::vector<std::pair<std::string, std::vector<unsigned>>> groups;
  std::unordered_map<std::string, std::size_t> at;
  for (unsigned i = 0; i < count; ++i) {
    if (items[i] == nullptr) continue;
    const std::string name = nameOf(items[i]->mName);
    const auto [it, added] = at.emplace(name, groups.size());
    if (added) groups.push_back({name, {}});
    groups[it->second].second.push_back(i);
  }
  return groups;
}

template <typename T>
void deleteAll(T**& items, unsigned& count) {
  if (items != nullptr) {
    for (unsigned i = 0; i < count; ++i) delete items[i];
    delete[] items;
  }
  items = nullptr;
  count = 0;
}

// assimp's validation wants the cameras' names unique, and each the name of exactly one node (the
// node that places it); the same of the lights. The k-th camera (or light) named N goes with the
// k-th node named N; when there are more of them than nodes (one node with two cameras), the extra
// ones get an empty child node of the last node named N, so they stay where they were.
template <typename T>
void nameAfterNodes(T**& items, unsigned& count, const char* one, const char* many,
                    std::unordered_map<std::string, std::vector<aiNode*>>& nodes_by_name,
                    NamePool& pool, std::vector<std::string>& warnings) {
  if (items == nullptr || count == 0) return;
  std::vector<bool> drop(count, false);
  for (const auto& [name, indices] : byName(items, count)) {
    const auto found = nodes_by_name.find(name);
    if (found == nodes_by_name.end() || found->second.empty()) {
      for (const unsigned i : indices) drop[i] = true;
      warnings.push_back(std::to_string(indices.size()) + " " + (indices.size() == 1 ? one : many) +
                         " named " + shown(name) +
                         " without a scene node of that name ignored");
      continue;
    }
    if (indices.size() == 1) continue;
    std::vector<aiNode*>& nodes = found->second;
    std::vector<std::string> names{name};
    for (std::size_t k = 1; k < indices.size(); ++k) {
      if (k >= nodes.size()) {
        auto* child = new aiNode(pool.fresh(name));
        nodes.back()->addChildren(1, &child);
        nodes.push_back(child);
      }
      names.push_back(nameOf(nodes[k]->mName));
      items[indices[k]]->mName.Set(names.back());
    }
    warnings.push_back(std::to_string(indices.size()) + " " + many + " named " + shown(name) +
                       " renamed " + shownList(names));
  }
  unsigned kept = 0;
  for (unsigned i = 0; i < count; ++i) {
    if (drop[i]) {
      delete items[i];
    } else {
      items[kept++] = items[i];
    }
  }
  count = kept;
  if (count == 0) deleteAll(items, count);
}

void makeNamesUnique(aiScene& scene, std::vector<std::string>& warnings) {
  const bool cameras = scene.mCameras != nullptr && scene.mNumCameras > 0;
  const bool lights = scene.mLights != nullptr && scene.mNumLights > 0;
  if (cameras || lights) {
    const std::vector<aiNode*> nodes = nodesInOrder(scene.mRootNode);
    NamePool pool;
    std::unordered_map<std::string, std::vector<aiNode*>> nodes_by_name;
    for (aiNode* n : nodes) {
      const std::string name = nameOf(n->mName);
      pool.used.insert(name);
      nodes_by_name[name].push_back(n);
    }
    std::vector<std::string> placed;  // names of cameras and lights, in order of appearance
    std::unordered_set<std::string> placed_set;
    const auto note = [&](const std::string& name) {
      pool.used.insert(name);
      if (placed_set.insert(name).second) placed.push_back(name);
    };
    for (unsigned i = 0; cameras && i < scene.mNumCameras; ++i) {
      if (scene.mCameras[i] != nullptr) note(nameOf(scene.mCameras[i]->mName));
    }
    for (unsigned i = 0; lights && i < scene.mNumLights; ++i) {
      if (scene.mLights[i] != nullptr) note(nameOf(scene.mLights[i]->mName));
    }
    // A camera's or light's name carried by several nodes: the first keeps it.
    for (const std::string& name : placed) {
      const auto found = nodes_by_name.find(name);
      if (found == nodes_by_name.end() || found->second.size() < 2) continue;
      std::vector<std::string> names{name};
      for (std::size_t k = 1; k < found->second.size(); ++k) {
        names.push_back(pool.fresh(name));
        found->second[k]->mName.Set(names.back());
      }
      warnings.push_back(std::to_string(names.size()) + " nodes named " + shown(name) +
                         " renamed " + shownList(names));
    }
    if (cameras) {
      nameAfterNodes(scene.mCameras, scene.mNumCameras, "camera", "cameras", nodes_by_name, pool,
                     warnings);
    }
    if (lights) {
      nameAfterNodes(scene.mLights, scene.mNumLights, "light", "lights", nodes_by_name, pool,
                     warnings);
    }
  }
  // Bones sharing a name in one mesh (assimp's validation refuses them; rope uses no bones).
  for (unsigned m = 0; scene.mMeshes != nullptr && m < scene.mNumMeshes; ++m) {
    aiMesh* mesh = scene.mMeshes[m];
    if (mesh == nullptr || mesh->mBones == nullptr) continue;
    NamePool pool;
    for (unsigned b = 0; b < mesh->mNumBones; ++b) {
      if (mesh->mBones[b] != nullptr) pool.used.insert(nameOf(mesh->mBones[b]->mName));
    }
    for (const auto& [name, indices] : byName(mesh->mBones, mesh->mNumBones)) {
      if (indices.size() < 2) continue;
      std::vector<std::string> names{name};
      for (std::size_t k = 1; k < indices.size(); ++k) {
        names.push_back(pool.fresh(name));
        mesh->mBones[indices[k]]->mName.Set(names.back());
      }
      warnings.push_back(std::to_string(indices.size()) + " bones named " + shown(name) +
                         " in mesh " + shown(nameOf(mesh->mName)) + " renamed " +
                         shownList(names));
    }
  }
}

// What rope does not use and assimp's validation may still refuse a file for (a camera's clip
// planes, an animation without channels, an embedded texture's format hint, a material's texture
// list): when the validation names one of these, the file is read again without them.
enum Extra : unsigned {
  kCameras = 1U << 0,
  kLights = 1U << 1,
  kAnimations = 1U << 2,
  kBones = 1U << 3,
  kTextures = 1U << 4,
  kMaterials = 1U << 5,
};

struct ExtraKind {
  Extra bit;
  const char* what;
  std::vector<const char*> marks;  // what the validation's messages about it contain
};

const std::vector<ExtraKind>& extraKinds() {
  static const std::vector<ExtraKind> kinds = {
      {kCameras, "cameras", {"aiCamera", "mCameras"}},
      {kLights, "lights", {"aiLight", "mLights"}},
      {kAnimations, "animations",
       {"aiAnimation", "mAnimations", "aiNodeAnim", "aiMeshMorphAnim", "animation channel"}},
      {kBones, "bones", {"aiBone", "mBones", "Bone "}},
      {kTextures, "embedded textures", {"aiTexture", "mTextures"}},
      {kMaterials, "materials",
       {"aiMaterial", "mMaterials", "Material property", "texture property", "textures of type",
        "is set, but there are only", "mMaterialIndex"}},
  };
  return kinds;
}

const ExtraKind* extraNamedIn(const std::string& error) {
  for (const ExtraKind& kind : extraKinds()) {
    for (const char* mark : kind.marks) {
      if (error.find(mark) != std::string::npos) return &kind;
    }
  }
  return nullptr;
}

void dropExtras(aiScene& scene, unsigned drop) {
  if ((drop & kCameras) != 0) deleteAll(scene.mCameras, scene.mNumCameras);
  if ((drop & kLights) != 0) deleteAll(scene.mLights, scene.mNumLights);
  if ((drop & kAnimations) != 0) deleteAll(scene.mAnimations, scene.mNumAnimations);
  if ((drop & kTextures) != 0) deleteAll(scene.mTextures, scene.mNumTextures);
  for (unsigned m = 0; scene.mMeshes != nullptr && m < scene.mNumMeshes; ++m) {
    aiMesh* mesh = scene.mMeshes[m];
    if (mesh == nullptr) continue;
    if ((drop & kBones) != 0) deleteAll(mesh->mBones, mesh->mNumBones);
    if ((drop & kMaterials) != 0) mesh->mMaterialIndex = 0;
  }
  if ((drop & kMaterials) != 0) {
    deleteAll(scene.mMaterials, scene.mNumMaterials);
    scene.mMaterials = new aiMaterial*[1]{new aiMaterial()};
    scene.mNumMaterials = 1;
  }
}

// assimp reads an OBJ whose material library (`mtllib`) is missing without its materials and says
// so only in its log: the warning says it here. assimp looks for the library beside the OBJ, then
// for the OBJ's own name with `.mtl`. Lines are read 4 KiB at most (a file without line ends
// costs no memory).
void objMaterialWarnings(const std::string& path, std::vector<std::string>& warnings) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".obj") return;
  std::ifstream in(path, std::ios::binary);
  std::array<char, 4096> buf{};
  std::unordered_set<std::string> said;
  while (in) {
    in.getline(buf.data(), buf.size());
    const bool cut = in.fail() && !in.eof();  // the line is longer than the buffer
    std::string line(buf.data(), strnlen(buf.data(), buf.size()));
    if (cut) {
      in.clear();
      in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
    }
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line.compare(first, 6, "mtllib") != 0) continue;
    std::string name = line.substr(first + 6);
    if (name.empty() || (name[0] != ' ' && name[0] != '\t')) continue;
    const auto b = name.find_first_not_of(" \t");
    const auto e = name.find_last_not_of(" \t\r");
    if (b == std::string::npos) continue;
    name = name.substr(b, e - b + 1);
    if (!said.insert(name).second) continue;
    std::error_code ec;
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    if (std::filesystem::is_regular_file(dir / name, ec)) continue;
    const std::string fallback = path.substr(0, path.size() - 3) + "mtl";
    if (std::filesystem::is_regular_file(fallback, ec)) {
      warnings.push_back("material file " + shown(name) + " not found: " +
                         shown(std::filesystem::path(fallback).filename().string()) +
                         " read instead");
    } else {
      warnings.push_back("material file " + shown(name) + " not found: materials ignored");
    }
  }
}

// assimp's import and rope's walk of the scene it returns: every index checked, the frame made
// metres and Z up.
TriangleMesh importWithAssimp(const std::string& path, std::vector<std::string>& warnings) {
  warnings.clear();
  Assimp::Importer importer;
  // Keep only triangles; COLLADA's unit is applied by assimp (not ignored).
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  constexpr unsigned kSteps = aiProcess_ValidateDataStructure | aiProcess_Triangulate |
                              aiProcess_JoinIdenticalVertices | aiProcess_SortByPType;
  // ValidateDataStructure runs before every other step (assimp's Importer::ReadFile and
  // ApplyPostProcessing): a face index out of range (a damaged file) fails the import here instead
  // of crashing the post-processing.
  const aiScene* scene = importer.ReadFile(path, kSteps);
  std::vector<std::string> renamed;
  std::vector<std::string> ignored;  // what an earlier read's validation made us drop
  if (scene == nullptr) {
    std::string error = importer.GetErrorString();
    if (extraNamedIn(error) == nullptr) {
      throw InputError(path, "", "", "mesh file cannot be read: " + error);
    }
    // Refused for what is not geometry: read again with no post-processing, make the names
    // unique, then validate and post-process as above; when the validation still refuses one kind
    // of what is not geometry, drop that kind and read again. The geometry's checks are the same
    // (and run after assimp's scene preprocessing here, which adds the checks of face sizes).
    unsigned dropped = 0;
    for (;;) {
      renamed.clear();
      const aiScene* read = importer.ReadFile(path, 0);
      if (read == nullptr || read->mRootNode == nullptr) {
        throw InputError(path, "", "", std::string("mesh file cannot be read: ") +
                                           importer.GetErrorString());
      }
      // The scene is the importer's, made by assimp as a mutable object.
      aiScene& editable = *const_cast<aiScene*>(read);
      dropExtras(editable, dropped);
      makeNamesUnique(editable, renamed);
      scene = importer.ApplyPostProcessing(kSteps);
      if (scene != nullptr) break;
      error = importer.GetErrorString();
      const ExtraKind* extra = extraNamedIn(error);
      if (extra == nullptr || (dropped & extra->bit) != 0) {
        throw InputError(path, "", "", "mesh file cannot be read: " + error);
      }
      dropped |= extra->bit;
      const std::string prefix = "Validation failed: ";
      if (error.rfind(prefix, 0) == 0) error.erase(0, prefix.size());
      ignored.push_back(std::string("the file's ") + extra->what + " ignored (assimp refused them: " +
                        error + ")");
    }
  }
  if (scene->mRootNode == nullptr) {
    throw InputError(path, "", "", "mesh file cannot be read: the scene has no root node");
  }
  warnings = renamed;
  warnings.insert(warnings.end(), ignored.begin(), ignored.end());
  objMaterialWarnings(path, warnings);
  if (scene->mNumMeshes > 0 && scene->mMeshes == nullptr) {
    throw InputError(path, "", "", "mesh file has no mesh data");
  }

  // The scene's frame -> metres, Z up.
  aiMatrix4x4 fix;
  const std::string format = metaString(scene->mMetaData, "SourceAsset_Format");
  const std::string ext = std::filesystem::path(path).extension().string();
  const bool collada = format.find("Collada") != std::string::npos ||
                       format.find("COLLADA") != std::string::npos || ext == ".dae" ||
                       ext == ".DAE";
  double up_axis = 0.0;
  if (collada) {
    // assimp has applied <unit> and turned the scene Y up: turn Y up into Z up.
    fix = aiMatrix4x4(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1);
  } else if (metaNumber(scene->mMetaData, "UpAxis", up_axis)) {
    double sign = 1.0;
    metaNumber(scene->mMetaData, "UpAxisSign", sign);
    const int axis = up_axis == 0.0 ? 0 : up_axis == 1.0 ? 1 : 2;  // no cast of an unchecked double
    const float s = sign < 0.0 ? -1.0F : 1.0F;
    if (axis == 1) {
      fix = aiMatrix4x4(1, 0, 0, 0, 0, 0, -s, 0, 0, s, 0, 0, 0, 0, 0, 1);
    } else if (axis == 0) {
      fix = aiMatrix4x4(0, 0, -s, 0, 0, 1, 0, 0, s, 0, 0, 0, 0, 0, 0, 1);
    } else if (s < 0.0F) {
      fix = aiMatrix4x4(1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1);
    }
    double unit = 0.0;
    // FBX: UnitScaleFactor is centimetres per file unit.
    if (metaNumber(scene->mMetaData, "UnitScaleFactor", unit) && std::isfinite(unit) &&
        unit > 0.0 && format.find("FBX") != std::string::npos) {
      aiMatrix4x4 scale;
      aiMatrix4x4::Scaling(aiVector3D(static_cast<float>(unit / 100.0)), scale);
      fix = fix * scale;
    }
  }

  TriangleMesh mesh;
  collect(*scene, fix, path, mesh);
  if (mesh.triangles.empty()) throw InputError(path, "", "", "mesh file has no triangles");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      throw InputError(path, "vertex " + std::to_string(i), "", "mesh vertex is not finite");
    }
  }
  return mesh;
}


// The child's answer: 'M', the mesh and the import's warnings, or 'E' and the four parts of an
// InputError.
// At most this many warning lines cross from the child (the last says how many more there were).
constexpr std::size_t kMaxImportWarnings = 1000;

void putString(std::string& out, const std::string& s) {
  const std::uint64_t n = s.size();
  out.append(reinterpret_cast<const char*>(&n), sizeof n);
  out += s;
}

bool getString(const std::string& in, std::size_t& at, std::string& s) {
  std::uint64_t n = 0;
  if (in.size() - at < sizeof n) return false;
  std::memcpy(&n, in.data() + at, sizeof n);
  at += sizeof n;
  if (in.size() - at < n) return false;
  s.assign(in, at, n);
  at += n;
  return true;
}

std::string encodeImport(const std::string& path) {
  std::string out;
  try {
    std::vector<std::string> warnings;
    const TriangleMesh mesh = importWithAssimp(path, warnings);
    const std::uint64_t nv = mesh.vertices.size();
    const std::uint64_t nt = mesh.triangles.size();
    out.reserve(1 + 16 + nv * 12 + nt * 12);
    out += 'M';
    out.append(reinterpret_cast<const char*>(&nv), sizeof nv);
    out.append(reinterpret_cast<const char*>(&nt), sizeof nt);
    for (const auto& v : mesh.vertices) out.append(reinterpret_cast<const char*>(v.data()), 12);
    for (const auto& t : mesh.triangles) out.append(reinterpret_cast<const char*>(t.data()), 12);
    if (warnings.size() > kMaxImportWarnings) {
      const std::size_t more = warnings.size() - kMaxImportWarnings + 1;
      warnings.resize(kMaxImportWarnings - 1);
      warnings.push_back("and " + std::to_string(more) + " more warnings");
    }
    const std::uint64_t nw = warnings.size();
    out.append(reinterpret_cast<const char*>(&nw), sizeof nw);
    for (const std::string& w : warnings) putString(out, w);
  } catch (const InputError& e) {
    out = "E";
    for (const std::string* s : {&e.file(), &e.field(), &e.value(), &e.problem()}) putString(out, *s);
  } catch (const std::bad_alloc&) {
    out = "E";
    for (const char* s : {path.c_str(), "", "", "out of memory while loading the mesh"}) putString(out, s);
  } catch (const std::exception& e) {
    out = "E";
    putString(out, path);
    putString(out, "");
    putString(out, "");
    putString(out, std::string("mesh file cannot be read: ") + e.what());
  }
  return out;
}

TriangleMesh decodeImport(const std::string& path, const std::string& in,
                          std::vector<std::string>& warnings) {
  const auto broken = [&] {
    return InputError(path, "", "", "the mesh importer process returned a malformed answer");
  };
  if (in.empty()) throw broken();
  std::size_t at = 1;
  if (in[0] == 'E') {
    std::string file;
    std::string field;
    std::string value;
    std::string problem;
    if (!getString(in, at, file) || !getString(in, at, field) || !getString(in, at, value) ||
        !getString(in, at, problem)) {
      throw broken();
    }
    throw InputError(file, field, value, problem);
  }
  std::uint64_t nv = 0;
  std::uint64_t nt = 0;
  if (in[0] != 'M' || in.size() < 17) throw broken();
  std::memcpy(&nv, in.data() + 1, 8);
  std::memcpy(&nt, in.data() + 9, 8);
  if (nv > limits::kMaxMeshVertices || nt > limits::kMaxMeshTriangles ||
      in.size() < 17 + (nv + nt) * 12 + 8) {
    throw broken();
  }
  TriangleMesh mesh;
  mesh.vertices.resize(nv);
  mesh.triangles.resize(nt);
  at = 17;
  for (auto& v : mesh.vertices) {
    std::memcpy(v.data(), in.data() + at, 12);
    at += 12;
  }
  for (auto& t : mesh.triangles) {
    std::memcpy(t.data(), in.data() + at, 12);
    at += 12;
  }
  std::uint64_t nw = 0;
  std::memcpy(&nw, in.data() + at, 8);
  at += 8;
  if (nw > kMaxImportWarnings) throw broken();
  warnings.assign(nw, std::string());
  for (std::string& w : warnings) {
    if (!getString(in, at, w)) throw broken();
  }
  if (at != in.size()) throw broken();
  // The parent checks again what the child checked: the mesh crossed a process boundary.
  for (const auto& t : mesh.triangles) {
    for (int c = 0; c < 3; ++c) {
      if (t[c] < 0 || static_cast<std::uint64_t>(t[c]) >= nv) throw broken();
    }
  }
  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) throw broken();
  }
  return mesh;
}

std::string signalName(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV";
    case SIGABRT: return "SIGABRT";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGKILL: return "SIGKILL";
    default: return "signal " + std::to_string(sig);
  }
}

TriangleMesh readMesh(const std::string& path, std::vector<std::string>& warnings) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "", "", "mesh file not found");
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path, "", "", "mesh path is a directory");
  }
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw InputError(path, "", "", "mesh file cannot be opened for reading");
  }
  const auto bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > limits::kMaxMeshFileBytes) {
    throw InputError(path, "", std::to_string(bytes) + " bytes",
                     "mesh file larger than the limit of " +
                         std::to_string(limits::kMaxMeshFileBytes) + " bytes");
  }
  if (!ec) checkPlyHeader(path, bytes);
  // assimp runs in a child process: on a malformed file it can abort (ai_assert), crash or spin,
  // and none of that may end rope (fuzz/open, fuzz/regressions). The limit grows with the file.
  const double mb = ec ? 0.0 : static_cast<double>(bytes) / 1e6;
  const double timeout_s = limits::kMeshImportBase_s + limits::kMeshImportPerMb_s * mb;
  const detail::IsolatedResult r =
      detail::runIsolated([&path] { return encodeImport(path); }, timeout_s);
  using Status = detail::IsolatedResult::Status;
  const std::string said = r.stderr_tail.empty() ? "" : " (it said: " + r.stderr_tail + ")";
  switch (r.status) {
    case Status::kDone: return decodeImport(path, r.output, warnings);
    case Status::kNoProcess:  // no process to spare: read here
      return importWithAssimp(path, warnings);
    case Status::kSignal:
      throw InputError(path, "", "",
                       "the mesh importer (assimp) crashed on this file with " +
                           signalName(r.signal) + said + "; the file is malformed or of a kind " +
                           "assimp cannot read");
    case Status::kTimeout: {
      std::ostringstream limit;
      limit << timeout_s;
      throw InputError(path, "", "",
                       "the mesh importer (assimp) ran longer than " + limit.str() +
                           " s on this file and was stopped; the file is malformed" + said);
    }
    case Status::kExit:
      break;
  }
  throw InputError(path, "", "",
                   "the mesh importer (assimp) stopped with exit code " +
                       std::to_string(r.exit_code) + said);
}

}  // namespace

TriangleMesh loadMesh(const std::string& path, std::vector<std::string>* warnings) {
  if (warnings != nullptr) warnings->clear();
  try {
    std::vector<std::string> said;
    TriangleMesh mesh = readMesh(path, said);
    if (warnings != nullptr) *warnings = std::move(said);
    return mesh;
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw InputError(path, "", "", "out of memory while loading the mesh");
  } catch (const std::exception& e) {
    throw InputError(path, "", "", std::string("mesh file cannot be read: ") + e.what());
  }
}

void savePly(const TriangleMesh& mesh, const std::string& path) {
  static_assert(std::endian::native == std::endian::little, "savePly assumes a little-endian host");
  const auto nv = mesh.vertices.size();
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= nv) {
        throw InputError(path, "triangles", std::to_string(t[k]), "vertex index out of range");
      }
    }
  }
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\ncomment rope stope mesh, metres, Z up\n"
        << "element vertex " << nv << "\nproperty float x\nproperty float y\nproperty float z\n"
        << "element face " << mesh.triangles.size() << "\nproperty list uchar int vertex_indices\n"
        << "end_header\n";
    std::string buf;
    buf.resize(nv * 12);
    for (std::size_t i = 0; i < nv; ++i) std::memcpy(&buf[i * 12], mesh.vertices[i].data(), 12);
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    buf.resize(mesh.triangles.size() * 13);
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      buf[i * 13] = 3;
      std::memcpy(&buf[i * 13 + 1], mesh.triangles[i].data(), 12);
    }
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  });
}

}  // namespace rope::sim
