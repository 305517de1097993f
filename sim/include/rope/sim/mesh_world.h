#pragma once
/// @file
/// The ground-truth world: a triangle mesh in a Bullet collision world, with ray casts, exact
/// clearance, inside/outside tests and swept-sphere checks.

#include "rope/sim/mesh.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <limits>
#include <memory>
#include <optional>
#include <string>

class btCollisionWorld;
class btBvhTriangleMeshShape;

namespace rope::sim {

/// The first surface hit of a ray.
struct RayHit {
  Eigen::Vector3d point;   ///< hit point, metres
  Eigen::Vector3d normal;  ///< unit normal of the hit triangle, facing the free space (by winding)
  double distance_m;       ///< distance from the ray origin to the hit point
  int triangle;            ///< index into TriangleMesh::triangles
};

/// A closed triangle mesh (the stope) in a Bullet `btCollisionWorld`, as a `btBvhTriangleMeshShape`.
///
/// Every query is const and safe to call from many threads at once. Not copyable; movable (the
/// mesh and the Bullet objects live behind a pointer, so references from shape() and mesh() stay
/// valid across a move of the MeshWorld).
class MeshWorld {
 public:
  /// @pre the mesh has at least one triangle, all indices in range, finite vertices.
  /// @throws InputError otherwise (field "mesh").
  explicit MeshWorld(TriangleMesh mesh);
  ~MeshWorld();
  MeshWorld(MeshWorld&&) noexcept;
  MeshWorld& operator=(MeshWorld&&) noexcept;
  MeshWorld(const MeshWorld&) = delete;
  MeshWorld& operator=(const MeshWorld&) = delete;

  /// loadMesh(path) then construct. @throws InputError as loadMesh.
  static MeshWorld load(const std::string& path);

  [[nodiscard]] const TriangleMesh& mesh() const;
  /// Bounds of the mesh vertices, metres.
  [[nodiscard]] Eigen::AlignedBox3d bounds() const;

  /// First hit on the segment from -> to (both faces count), or nothing. The triangle is found by
  /// traversing the Bullet BVH (`btBvhTriangleMeshShape::performRaycast`, single precision); the
  /// hit distance is then recomputed in double precision on that triangle's plane. Thread-safe.
  [[nodiscard]] std::optional<RayHit> castRay(const Eigen::Vector3d& from,
                                              const Eigen::Vector3d& to) const;

  /// Exact Euclidean distance (metres) from p to the nearest triangle, found by a branch-and-bound
  /// descent of a triangle BVH with exact point-triangle distances in double precision.
  /// Returns max_distance_m when no triangle is closer. Thread-safe.
  [[nodiscard]] double clearance_m(
      const Eigen::Vector3d& p,
      double max_distance_m = std::numeric_limits<double>::infinity()) const;

  /// Whether p lies on the free-space side of the closed mesh (inside the cavity). Majority vote of
  /// five rays in fixed directions: a ray whose first hit meets a triangle from its front (free
  /// space) side votes free. Points outside bounds() are rock. Thread-safe.
  [[nodiscard]] bool inFreeSpace(const Eigen::Vector3d& p) const;

  /// Whether a sphere of radius_m swept from a to b stays in the free space without touching the
  /// mesh: exact (segment-triangle distances against every triangle the BVH cannot rule out) plus
  /// inFreeSpace(a). @pre radius_m >= 0. Thread-safe.
  [[nodiscard]] bool sphereSweepFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                     double radius_m) const;

  /// Exact distance (metres) from the segment [a, b] to the nearest triangle, or max_distance_m
  /// when none is closer. Thread-safe.
  [[nodiscard]] double segmentClearance_m(
      const Eigen::Vector3d& a, const Eigen::Vector3d& b,
      double max_distance_m = std::numeric_limits<double>::infinity()) const;

  /// The Bullet world holding the mesh, for single-thread `rayTest` baselines (not thread-safe).
  [[nodiscard]] const btCollisionWorld& collisionWorld() const;
  [[nodiscard]] const btBvhTriangleMeshShape& shape() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rope::sim
