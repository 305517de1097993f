#include "rope/sim/mesh_world.h"

#include "rope/sim/errors.h"
#include "triangle_bvh.h"

#include <btBulletCollisionCommon.h>
#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>

#include <array>
#include <cmath>
#include <string>

namespace rope::sim {
namespace {

// Keeps the nearest hit found while Bullet walks its BVH.
class NearestHitCallback : public btTriangleRaycastCallback {
 public:
  NearestHitCallback(const btVector3& from, const btVector3& to)
      : btTriangleRaycastCallback(from, to) {}
  btScalar reportHit(const btVector3& /*normal*/, btScalar fraction, int /*part*/,
                     int triangle) override {
    if (fraction < best_fraction) {
      best_fraction = fraction;
      best_triangle = triangle;
    }
    return fraction;
  }
  btScalar best_fraction = btScalar(2);
  int best_triangle = -1;
};

// Fixed, generic directions for the inside/outside vote (no axis or diagonal alignment).
const std::array<Eigen::Vector3d, 5>& voteDirections() {
  static const std::array<Eigen::Vector3d, 5> dirs = {
      Eigen::Vector3d(0.5377, 0.1834, 0.8229).normalized(),
      Eigen::Vector3d(-0.7071, 0.4123, -0.5744).normalized(),
      Eigen::Vector3d(0.2137, -0.9121, 0.3497).normalized(),
      Eigen::Vector3d(-0.3319, -0.6173, 0.7131).normalized(),
      Eigen::Vector3d(0.8467, -0.2941, -0.4433).normalized()};
  return dirs;
}

}  // namespace

struct MeshWorld::Impl {
  TriangleMesh mesh;
  Eigen::AlignedBox3d bounds;
  btTriangleIndexVertexArray array;
  std::unique_ptr<btBvhTriangleMeshShape> shape;
  // Declaration order matters: the world goes first on destruction, while the object, the
  // broadphase and the shape it refers to are still alive.
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionObject object;
  std::unique_ptr<btCollisionWorld> world;
  std::unique_ptr<detail::TriangleBvh> bvh;

  Eigen::Vector3d vertex(int i) const { return mesh.vertices[i].cast<double>(); }
};

MeshWorld::MeshWorld(TriangleMesh mesh) : impl_(std::make_unique<Impl>()) {
  if (mesh.triangles.empty()) throw InputError("", "mesh", "0 triangles", "the mesh is empty");
  const auto nv = static_cast<int>(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      throw InputError("", "mesh", "vertex " + std::to_string(i), "mesh vertex is not finite");
    }
  }
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    if (t.minCoeff() < 0 || t.maxCoeff() >= nv) {
      throw InputError("", "mesh", "triangle " + std::to_string(i), "vertex index out of range");
    }
  }
  Impl& m = *impl_;
  m.mesh = std::move(mesh);
  m.bounds = m.mesh.bounds();

  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float));
  static_assert(sizeof(Eigen::Vector3i) == 3 * sizeof(int));
  btIndexedMesh part;
  part.m_numTriangles = static_cast<int>(m.mesh.triangles.size());
  part.m_triangleIndexBase = reinterpret_cast<const unsigned char*>(m.mesh.triangles.data());
  part.m_triangleIndexStride = 3 * sizeof(int);
  part.m_numVertices = nv;
  part.m_vertexBase = reinterpret_cast<const unsigned char*>(m.mesh.vertices.data());
  part.m_vertexStride = 3 * sizeof(float);
  part.m_indexType = PHY_INTEGER;
  part.m_vertexType = PHY_FLOAT;
  m.array.addIndexedMesh(part, PHY_INTEGER);
  m.shape = std::make_unique<btBvhTriangleMeshShape>(&m.array, /*useQuantizedAabbCompression=*/true);
  m.world = std::make_unique<btCollisionWorld>(&m.dispatcher, &m.broadphase, &m.config);
  m.object.setCollisionShape(m.shape.get());
  m.world->addCollisionObject(&m.object);
  m.world->updateAabbs();
  m.bvh = std::make_unique<detail::TriangleBvh>(m.mesh);
}

MeshWorld::~MeshWorld() = default;
MeshWorld::MeshWorld(MeshWorld&&) noexcept = default;
MeshWorld& MeshWorld::operator=(MeshWorld&&) noexcept = default;

MeshWorld MeshWorld::load(const std::string& path) {
  try {
    return MeshWorld(loadMesh(path));
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    throw InputError(path, e.field(), e.value(), "invalid mesh");
  }
}

const TriangleMesh& MeshWorld::mesh() const { return impl_->mesh; }
Eigen::AlignedBox3d MeshWorld::bounds() const { return impl_->bounds; }
const btCollisionWorld& MeshWorld::collisionWorld() const { return *impl_->world; }
const btBvhTriangleMeshShape& MeshWorld::shape() const { return *impl_->shape; }

std::optional<RayHit> MeshWorld::castRay(const Eigen::Vector3d& from,
                                         const Eigen::Vector3d& to) const {
  const Impl& m = *impl_;
  const btVector3 bf(static_cast<btScalar>(from.x()), static_cast<btScalar>(from.y()),
                     static_cast<btScalar>(from.z()));
  const btVector3 bt(static_cast<btScalar>(to.x()), static_cast<btScalar>(to.y()),
                     static_cast<btScalar>(to.z()));
  NearestHitCallback cb(bf, bt);
  m.shape->performRaycast(&cb, bf, bt);
  if (cb.best_triangle < 0) return std::nullopt;

  const auto& t = m.mesh.triangles[cb.best_triangle];
  const Eigen::Vector3d a = m.vertex(t[0]);
  const Eigen::Vector3d b = m.vertex(t[1]);
  const Eigen::Vector3d c = m.vertex(t[2]);
  Eigen::Vector3d n = (b - a).cross(c - a);
  const double nn = n.norm();
  if (nn > 0.0) n /= nn;
  const Eigen::Vector3d d = to - from;
  const double len = d.norm();
  double fraction = static_cast<double>(cb.best_fraction);
  const double denom = n.dot(d);
  if (nn > 0.0 && std::abs(denom) > 1e-12 * len) {
    const double f = n.dot(a - from) / denom;
    if (f >= 0.0 && f <= 1.0 && std::abs(f - fraction) * len < 1e-3) fraction = f;
  }
  RayHit hit;
  hit.point = from + d * fraction;
  hit.normal = n;
  hit.distance_m = len * fraction;
  hit.triangle = cb.best_triangle;
  return hit;
}

double MeshWorld::clearance_m(const Eigen::Vector3d& p, double max_distance_m) const {
  return impl_->bvh->nearest(p, max_distance_m).distance_m;
}

bool MeshWorld::inFreeSpace(const Eigen::Vector3d& p) const {
  const Impl& m = *impl_;
  if (!p.allFinite() || !m.bounds.contains(p)) return false;
  const double reach = 2.0 * m.bounds.diagonal().norm() + 1.0;
  int free_votes = 0;
  int votes = 0;
  for (const auto& dir : voteDirections()) {
    const auto hit = castRay(p, p + reach * dir);
    ++votes;
    if (hit && hit->normal.dot(dir) < 0.0) ++free_votes;
    if (2 * free_votes > static_cast<int>(voteDirections().size())) return true;
    if (2 * (votes - free_votes) > static_cast<int>(voteDirections().size())) return false;
  }
  return 2 * free_votes > votes;
}

bool MeshWorld::sphereSweepFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                double radius_m) const {
  if (!a.allFinite() || !b.allFinite() || !(radius_m >= 0.0)) return false;
  if (impl_->bvh->segmentTouches(a, b, radius_m)) return false;
  return inFreeSpace(a);
}

double MeshWorld::segmentClearance_m(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                     double max_distance_m) const {
  return impl_->bvh->segmentDistance(a, b, max_distance_m);
}

}  // namespace rope::sim
