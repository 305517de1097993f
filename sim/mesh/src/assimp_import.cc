#include "assimp_import.h"

#include "rope/sim/core/errors.h"
#include "rope/sim/core/limits.h"

#include "assimp_scene_fixes.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace rope::sim::detail {
namespace {

using assimp_fixes::dropExtras;
using assimp_fixes::ExtraKind;
using assimp_fixes::extraNamedIn;
using assimp_fixes::makeNamesUnique;
using assimp_fixes::objMaterialWarnings;

// Reads a numeric metadata entry whatever its stored type.
bool metaNumber(const aiMetadata* meta, const char* key, double& out) {
  if (meta == nullptr) return false;
  for (unsigned i = 0; i < meta->mNumProperties; ++i) {
    if (std::string(meta->mKeys[i].C_Str()) != key) continue;
    const aiMetadataEntry& e = meta->mValues[i];
    switch (e.mType) {
      case AI_INT32:
        out = *static_cast<const int32_t*>(e.mData);
        return true;
      case AI_UINT64:
        out = static_cast<double>(*static_cast<const uint64_t*>(e.mData));
        return true;
      case AI_FLOAT:
        out = *static_cast<const float*>(e.mData);
        return true;
      case AI_DOUBLE:
        out = *static_cast<const double*>(e.mData);
        return true;
      default:
        return false;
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
      throw InputError(path, "nodes", std::to_string(visited),
                       "mesh file has too many scene nodes");
    }
    const aiNode& node = *item.node;
    const aiMatrix4x4 m = item.parent * node.mTransformation;
    for (unsigned k = 0; k < node.mNumMeshes; ++k) {
      const unsigned id = node.mMeshes[k];
      if (id >= scene.mNumMeshes || scene.mMeshes[id] == nullptr) {
        throw InputError(
            path, "node mesh index", std::to_string(id),
            "out of range (the file has " + std::to_string(scene.mNumMeshes) + " meshes)");
      }
      const aiMesh& mesh = *scene.mMeshes[id];
      const std::size_t nv = mesh.mNumVertices;
      if (nv > 0 && mesh.mVertices == nullptr) {
        throw InputError(path, "vertices", "", "mesh file has a mesh without vertex data");
      }
      if (out.vertices.size() + nv > limits::kMaxMeshVertices) {
        throw InputError(
            path, "vertices", std::to_string(out.vertices.size() + nv),
            "more than the limit of " + std::to_string(limits::kMaxMeshVertices) + " vertices");
      }
      if (out.triangles.size() + mesh.mNumFaces > limits::kMaxMeshTriangles) {
        throw InputError(
            path, "faces", std::to_string(out.triangles.size() + mesh.mNumFaces),
            "more than the limit of " + std::to_string(limits::kMaxMeshTriangles) + " triangles");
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
            throw InputError(
                path, "face " + std::to_string(f), std::to_string(index),
                "vertex index out of range (the mesh has " + std::to_string(nv) + " vertices)");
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

// Keep only triangles; COLLADA's unit is applied by assimp (not ignored).
// ValidateDataStructure runs before every other step (assimp's Importer::ReadFile and
// ApplyPostProcessing): a face index out of range (a damaged file) fails the import here instead
// of crashing the post-processing.
constexpr unsigned kSteps = aiProcess_ValidateDataStructure | aiProcess_Triangulate |
                            aiProcess_JoinIdenticalVertices | aiProcess_SortByPType;

// Reads the file into `importer`'s scene. When the validation refuses it for what is not geometry:
// reads again with no post-processing, makes the names unique, then validates and post-processes
// as above; when the validation still refuses one kind of what is not geometry, drops that kind
// and reads again. The geometry's checks are the same (and run after assimp's scene preprocessing
// here, which adds the checks of face sizes). `warnings` gets the renames, then the dropped kinds.
const aiScene& readScene(Assimp::Importer& importer, const std::string& path,
                         std::vector<std::string>& warnings) {
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(path, kSteps);
  std::vector<std::string> renamed;
  std::vector<std::string> ignored;  // what an earlier read's validation made us drop
  if (scene == nullptr) {
    std::string error = importer.GetErrorString();
    if (extraNamedIn(error) == nullptr) {
      throw InputError(path, "", "", "mesh file cannot be read: " + error);
    }
    unsigned dropped = 0;
    for (;;) {
      renamed.clear();
      const aiScene* read = importer.ReadFile(path, 0);
      if (read == nullptr || read->mRootNode == nullptr) {
        throw InputError(path, "", "",
                         std::string("mesh file cannot be read: ") + importer.GetErrorString());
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
      ignored.push_back(std::string("the file's ") + extra->what +
                        " ignored (assimp refused them: " + error + ")");
    }
  }
  if (scene->mRootNode == nullptr) {
    throw InputError(path, "", "", "mesh file cannot be read: the scene has no root node");
  }
  warnings = renamed;
  warnings.insert(warnings.end(), ignored.begin(), ignored.end());
  return *scene;
}

// The scene's frame -> metres, Z up.
aiMatrix4x4 frameFix(const aiScene& scene, const std::string& path) {
  aiMatrix4x4 fix;
  const std::string format = metaString(scene.mMetaData, "SourceAsset_Format");
  const std::string ext = std::filesystem::path(path).extension().string();
  const bool collada = format.find("Collada") != std::string::npos ||
                       format.find("COLLADA") != std::string::npos || ext == ".dae" ||
                       ext == ".DAE";
  double up_axis = 0.0;
  if (collada) {
    // assimp has applied <unit> and turned the scene Y up: turn Y up into Z up.
    fix = aiMatrix4x4(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1);
  } else if (metaNumber(scene.mMetaData, "UpAxis", up_axis)) {
    double sign = 1.0;
    metaNumber(scene.mMetaData, "UpAxisSign", sign);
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
    if (metaNumber(scene.mMetaData, "UnitScaleFactor", unit) && std::isfinite(unit) && unit > 0.0 &&
        format.find("FBX") != std::string::npos) {
      aiMatrix4x4 scale;
      aiMatrix4x4::Scaling(aiVector3D(static_cast<float>(unit / 100.0)), scale);
      fix = fix * scale;
    }
  }
  return fix;
}

}  // namespace

TriangleMesh importWithAssimp(const std::string& path, std::vector<std::string>& warnings) {
  warnings.clear();
  Assimp::Importer importer;
  const aiScene& scene = readScene(importer, path, warnings);
  objMaterialWarnings(path, warnings);
  if (scene.mNumMeshes > 0 && scene.mMeshes == nullptr) {
    throw InputError(path, "", "", "mesh file has no mesh data");
  }
  const aiMatrix4x4 fix = frameFix(scene, path);
  TriangleMesh mesh;
  collect(scene, fix, path, mesh);
  if (mesh.triangles.empty()) throw InputError(path, "", "", "mesh file has no triangles");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      throw InputError(path, "vertex " + std::to_string(i), "", "mesh vertex is not finite");
    }
  }
  return mesh;
}

}  // namespace rope::sim::detail
