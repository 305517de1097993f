#include "rope/sim/mesh/mesh_world.h"

#include "rope/sim/core/errors.h"
#include "free_space_grid.h"
#include "triangle_bvh.h"

#include <btBulletCollisionCommon.h>
#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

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
  std::unique_ptr<FastWindingNumber> winding;
  std::unique_ptr<detail::FreeSpaceGrid> grid;
  Eigen::AlignedBox3d region;
  bool has_region = false;
  MeshEncloses encloses = MeshEncloses::kFreeSpace;

  Eigen::Vector3d vertex(int i) const { return mesh.vertices[i].cast<double>(); }

  // The winding number's answer at p (file comment of free_space_grid.h: where the votes of the
  // surfaces cannot call a component).
  bool wrappedFree(const Eigen::Vector3d& p) const {
    const bool wrapped = std::abs((*winding)(p)) > 0.5;
    return encloses == MeshEncloses::kRock ? !wrapped : wrapped;
  }
};

MeshWorld::MeshWorld(TriangleMesh mesh, std::optional<Eigen::AlignedBox3d> region,
                     MeshEncloses encloses)
    : impl_(std::make_unique<Impl>()) {
  impl_->encloses = encloses;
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
  m.region = m.bounds;
  if (region) {
    if (region->isEmpty() || region->min().hasNaN() || region->max().hasNaN()) {
      throw InputError("", "region", "", "the region must be a non-empty box");
    }
    if (encloses == MeshEncloses::kRock) {
      // Solid bodies: the region is the free space's extent (its unbounded sides at the bounds).
      m.region = *region;
      for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(m.region.min()[k])) m.region.min()[k] = m.bounds.min()[k];
        if (!std::isfinite(m.region.max()[k])) m.region.max()[k] = m.bounds.max()[k];
      }
    } else {
      m.region = m.bounds.intersection(*region);
    }
    m.has_region = true;
  }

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
  m.shape =
      std::make_unique<btBvhTriangleMeshShape>(&m.array, /*useQuantizedAabbCompression=*/true);
  m.world = std::make_unique<btCollisionWorld>(&m.dispatcher, &m.broadphase, &m.config);
  m.object.setCollisionShape(m.shape.get());
  m.world->addCollisionObject(&m.object);
  m.world->updateAabbs();
  m.bvh = std::make_unique<detail::TriangleBvh>(m.mesh);
  m.winding = std::make_unique<FastWindingNumber>(m.mesh);
  if (!m.region.isEmpty()) {
    detail::FreeSpaceGrid::Options go;
    go.encloses_rock = encloses == MeshEncloses::kRock;
    m.grid = std::make_unique<detail::FreeSpaceGrid>(m.mesh, m.region, *m.winding, go);
  }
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
Eigen::AlignedBox3d MeshWorld::freeRegion() const { return impl_->region; }
bool MeshWorld::hasRegion() const { return impl_->has_region; }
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

double MeshWorld::windingNumber(const Eigen::Vector3d& p) const { return (*impl_->winding)(p); }

bool MeshWorld::inFreeSpace(const Eigen::Vector3d& p) const {
  const Impl& m = *impl_;
  if (!p.allFinite() || m.region.isEmpty() || !m.region.contains(p)) return false;
  using Cell = detail::FreeSpaceGrid::Cell;
  switch (m.grid->at(p)) {
    case Cell::kFree:
      return true;
    case Cell::kRock:
      return false;
    case Cell::kLeaky:
      return m.wrappedFree(p);
    case Cell::kSurface:
      break;
  }
  // In the surface band: free when p sees the centre of a voxel of the free space off the band
  // without crossing a triangle (p is on that voxel's side of the surface). Rings of voxels
  // outward, past the band's thickness, nearest first; at most 32 casts.
  thread_local std::vector<std::pair<Eigen::Vector3d, Cell>> around;
  std::optional<bool> wrapped;  // the winding number's answer at p, asked once if at all
  int casts = 0;
  for (int ring = 1; ring <= m.grid->bandRings() && casts < 32; ++ring) {
    m.grid->neighbours(p, ring, around);
    for (const auto& [centre, cell] : around) {
      if (cell == Cell::kRock) continue;
      if (cell == Cell::kLeaky) {
        if (!wrapped) wrapped = m.wrappedFree(p);
        if (!*wrapped) continue;
      }
      if (!castRay(p, centre)) return true;
      if (++casts >= 32) break;
    }
  }
  return false;
}

double MeshWorld::regionClearance_m(const Eigen::Vector3d& p) const {
  const Impl& m = *impl_;
  if (!m.has_region) return std::numeric_limits<double>::infinity();
  if (!p.allFinite() || !m.region.contains(p)) return 0.0;
  return std::min((p - m.region.min()).minCoeff(), (m.region.max() - p).minCoeff());
}

MeshWorld::FreeSpaceModel MeshWorld::freeSpaceModel() const {
  return impl_->grid ? impl_->grid->stats() : FreeSpaceModel{};
}

double MeshWorld::freeRayLength(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double end_m,
                                bool met_triangle) const {
  const Impl& m = *impl_;
  if (!(end_m > 0.0) || !o.allFinite() || !d.allFinite()) return 0.0;
  // A mesh of solid bodies: a ray that met no triangle entered no body, and is not a return
  // (the mapper does not clear beyond the region either).
  const bool rock = m.encloses == MeshEncloses::kRock;
  if (rock && !met_triangle) return end_m;
  double end = end_m;
  // Where the ray leaves the region (o inside it): the nearest exit face of the slabs.
  if (!m.region.isEmpty()) {
    double exit = end;
    for (int k = 0; k < 3; ++k) {
      if (d[k] > 0.0) exit = std::min(exit, (m.region.max()[k] - o[k]) / d[k]);
      if (d[k] < 0.0) exit = std::min(exit, (m.region.min()[k] - o[k]) / d[k]);
    }
    if (exit < end) end = std::max(0.0, exit - 1e-6);
  }
  // The free-space grid answers, but in a component it cannot call (an opening the region does
  // not close): there the winding number's crossing is found below.
  if (m.grid) {
    using Cell = detail::FreeSpaceGrid::Cell;
    const Cell origin = m.grid->at(o);
    if (origin == Cell::kRock) return end;  // the origin is not free: nothing to bound
    if (origin != Cell::kLeaky) {
      const auto walk = m.grid->firstRockAlong(o, d, end);
      if (!walk.leaky) return std::min(end, walk.t);
    }
  }
  // Inside the region, free means margin(t) > 0. Up to the end the ray crosses no triangle (it
  // stops short of the first one it met), so the winding number is smooth along it and the
  // crossing is found by regula falsi with the Illinois step (a few evaluations where bisection
  // to 1 cm takes a dozen), kept inside the bracket, to a bracket of 1 cm.
  const auto margin = [&](double t) {
    const double w = std::abs((*m.winding)(o + t * d));
    return rock ? 0.5 - w : w - 0.5;
  };
  double b = end;
  double fb = margin(b);
  if (fb > 0.0) return end;
  double a = 0.0;
  double fa = margin(a);
  if (!(fa > 0.0)) return end;  // the origin is not free: nothing to bound
  int side = 0;
  for (int k = 0; k < 60 && b - a > 0.01; ++k) {
    double c = (a * fb - b * fa) / (fb - fa);
    if (!(c > a + 0.002 && c < b - 0.002)) c = 0.5 * (a + b);
    const double fc = margin(c);
    if (fc > 0.0) {
      a = c;
      fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    } else {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    }
  }
  return a;
}

bool MeshWorld::sphereSweepFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                double radius_m) const {
  if (!a.allFinite() || !b.allFinite() || !(radius_m >= 0.0)) return false;
  if (!inFreeSpace(a) || !inFreeSpace(b)) return false;  // and so the box holds the segment
  if (impl_->bvh->segmentTouches(a, b, radius_m)) return false;
  return !firstPointOutside(a, b, std::clamp(0.5 * radius_m, 0.02, 0.25)).has_value();
}

std::optional<Eigen::Vector3d> MeshWorld::firstPointOutside(const Eigen::Vector3d& a,
                                                            const Eigen::Vector3d& b,
                                                            double step_m) const {
  if (!a.allFinite() || !b.allFinite() || !(step_m > 0.0)) return a;
  if (!inFreeSpace(a)) return a;
  const double length = (b - a).norm();
  constexpr double kMaxSamples = 1e6;
  const double n = std::min(std::ceil(length / step_m), kMaxSamples);
  const auto steps = static_cast<std::int64_t>(n);  // in [0, 1e6]
  for (std::int64_t i = 1; i < steps; ++i) {
    const Eigen::Vector3d p = a + (static_cast<double>(i) / n) * (b - a);
    if (!inFreeSpace(p)) return p;
  }
  if (!inFreeSpace(b)) return b;
  return std::nullopt;
}

bool MeshWorld::sweepTouchesMesh(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 double radius_m) const {
  if (!a.allFinite() || !b.allFinite() || !(radius_m >= 0.0)) return true;
  return impl_->bvh->segmentTouches(a, b, radius_m);
}

double MeshWorld::segmentClearance_m(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                     double max_distance_m) const {
  return impl_->bvh->segmentDistance(a, b, max_distance_m);
}

}  // namespace rope::sim
