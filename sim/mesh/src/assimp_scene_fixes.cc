#include "assimp_scene_fixes.h"

#include <assimp/scene.h>

#include <array>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace rope::sim::assimp_fixes {
namespace {

// ---- Leniency about what is not geometry -------------------------------------------------------
// assimp's data-structure validation refuses files that every viewer shows (two cameras named
// "Camera", a camera whose node name is shared); rope needs the validation for the geometry only
// (a face index out of range crashes the post-processing steps otherwise). What follows makes such
// files pass it. It runs on the scene as read, before the validation: every pointer is checked,
// and whatever looks damaged is left for the validation to report.

// A name as assimp stores it, read without trusting its length field.
std::string nameOf(const aiString& s) {
  return std::string(s.data, strnlen(s.data, sizeof s.data));
}

// A name fit for a warning line: printable ASCII, not too long.
std::string shown(const std::string& name) {
  std::string out;
  for (const char c : name.substr(0, 80)) out += c >= 0x20 && c < 0x7f ? c : '?';
  if (name.size() > 80) out += "...";
  return "'" + out + "'";
}

std::string shownList(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t k = 0; k < names.size() && k < 5; ++k)
    out += (k > 0 ? ", " : "") + shown(names[k]);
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
                         " named " + shown(name) + " without a scene node of that name ignored");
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

}  // namespace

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
                         " in mesh " + shown(nameOf(mesh->mName)) + " renamed " + shownList(names));
    }
  }
}

namespace {

const std::vector<ExtraKind>& extraKinds() {
  static const std::vector<ExtraKind> kinds = {
      {kCameras, "cameras", {"aiCamera", "mCameras"}},
      {kLights, "lights", {"aiLight", "mLights"}},
      {kAnimations,
       "animations",
       {"aiAnimation", "mAnimations", "aiNodeAnim", "aiMeshMorphAnim", "animation channel"}},
      {kBones, "bones", {"aiBone", "mBones", "Bone "}},
      {kTextures, "embedded textures", {"aiTexture", "mTextures"}},
      {kMaterials,
       "materials",
       {"aiMaterial", "mMaterials", "Material property", "texture property", "textures of type",
        "is set, but there are only", "mMaterialIndex"}},
  };
  return kinds;
}

}  // namespace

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
    scene.mMaterials = new aiMaterial* [1] { new aiMaterial() };
    scene.mNumMaterials = 1;
  }
}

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

}  // namespace rope::sim::assimp_fixes
