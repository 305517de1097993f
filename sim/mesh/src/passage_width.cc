#include "passage_width.h"

#include <btBulletCollisionCommon.h>
#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace rope::sim::detail {
namespace {

// The nearest hit of a ray, other than the triangle it starts on.
class NearestOther : public btTriangleRaycastCallback {
 public:
  NearestOther(const btVector3& from, const btVector3& to, int skip)
      : btTriangleRaycastCallback(from, to), skip_(skip) {}
  btScalar reportHit(const btVector3&, btScalar fraction, int, int triangle) override {
    if (triangle != skip_ && fraction < best) best = fraction;
    return m_hitFraction;
  }
  btScalar best = btScalar(2);

 private:
  int skip_;
};

}  // namespace

std::optional<double> typicalPassageWidth(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return std::nullopt;
  btTriangleIndexVertexArray array;
  btIndexedMesh part;
  part.m_numTriangles = static_cast<int>(mesh.triangles.size());
  part.m_triangleIndexBase = reinterpret_cast<const unsigned char*>(mesh.triangles.data());
  part.m_triangleIndexStride = 3 * sizeof(int);
  part.m_numVertices = static_cast<int>(mesh.vertices.size());
  part.m_vertexBase = reinterpret_cast<const unsigned char*>(mesh.vertices.data());
  part.m_vertexStride = 3 * sizeof(float);
  part.m_indexType = PHY_INTEGER;
  part.m_vertexType = PHY_FLOAT;
  array.addIndexedMesh(part, PHY_INTEGER);
  btBvhTriangleMeshShape shape(&array, true);
  const Eigen::AlignedBox3d box = mesh.bounds();
  const double reach = 2.0 * box.diagonal().norm();
  constexpr std::size_t kSamples = 2000;
  const std::size_t stride = std::max<std::size_t>(1, mesh.triangles.size() / kSamples);
  std::vector<double> widths;
  for (std::size_t i = 0; i < mesh.triangles.size(); i += stride) {
    const auto& t = mesh.triangles[i];
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (!(n.norm() > 0.0)) continue;
    n.normalize();
    const Eigen::Vector3d g = (a + b + c) / 3.0;
    double across = 0.0;
    for (double side : {1.0, -1.0}) {
      const Eigen::Vector3d to = g + side * reach * n;
      const btVector3 bf(static_cast<btScalar>(g.x()), static_cast<btScalar>(g.y()),
                         static_cast<btScalar>(g.z()));
      const btVector3 bt(static_cast<btScalar>(to.x()), static_cast<btScalar>(to.y()),
                         static_cast<btScalar>(to.z()));
      NearestOther cb(bf, bt, static_cast<int>(i));
      shape.performRaycast(&cb, bf, bt);
      if (cb.best <= btScalar(1)) across = std::max(across, reach * static_cast<double>(cb.best));
    }
    if (across > 0.0) widths.push_back(across);
  }
  if (widths.empty()) return std::nullopt;
  std::nth_element(widths.begin(), widths.begin() + static_cast<long>(widths.size() / 2),
                   widths.end());
  return widths[widths.size() / 2];
}

}  // namespace rope::sim::detail
