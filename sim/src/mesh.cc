#include "rope/sim/mesh.h"

#include "rope/sim/errors.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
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

void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
             TriangleMesh& out) {
  const aiMatrix4x4 m = parent * node.mTransformation;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = m * mesh.mVertices[v];
      out.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;
      out.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                 base + static_cast<int>(face.mIndices[1]),
                                 base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect(scene, *node.mChildren[c], m, out);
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

TriangleMesh loadMesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "", "", "mesh file not found");
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path, "", "", "mesh path is a directory");
  }
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw InputError(path, "", "", "mesh file cannot be opened for reading");
  }
  Assimp::Importer importer;
  // Keep only triangles; COLLADA's unit is applied by assimp (not ignored).
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // ValidateDataStructure runs first: it rejects out-of-range face indices before the other steps
  // read through them (fuzz/regressions/fuzz_mesh_ply).
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_ValidateDataStructure | aiProcess_Triangulate |
                aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    throw InputError(path, "", "", std::string("mesh file cannot be read: ") +
                                       importer.GetErrorString());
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
    const int axis = static_cast<int>(up_axis);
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
    if (metaNumber(scene->mMetaData, "UnitScaleFactor", unit) && unit > 0.0 &&
        format.find("FBX") != std::string::npos) {
      aiMatrix4x4 scale;
      aiMatrix4x4::Scaling(aiVector3D(static_cast<float>(unit / 100.0)), scale);
      fix = fix * scale;
    }
  }

  TriangleMesh mesh;
  collect(*scene, *scene->mRootNode, fix, mesh);
  if (mesh.triangles.empty()) throw InputError(path, "", "", "mesh file has no triangles");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      throw InputError(path, "vertex " + std::to_string(i), "", "mesh vertex is not finite");
    }
  }
  return mesh;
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
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path, "", "", "cannot open the PLY file for writing");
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
  out.close();
  if (!out) throw InputError(path, "", "", "failed to write the PLY file");
}

}  // namespace rope::sim
