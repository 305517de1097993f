#pragma once
/// @file
/// The ground-truth world: a triangle mesh in a Bullet collision world, with ray casts, exact
/// clearance, inside/outside tests and swept-sphere checks.

#include "rope/sim/mesh/mesh.h"
#include "rope/sim/mesh/mesh_options.h"
#include "rope/sim/mesh/winding_number.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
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

/// A triangle mesh (the stope) in a Bullet `btCollisionWorld`, as a `btBvhTriangleMeshShape`, with
/// its free space: what the mesh and the region's faces enclose together. The mesh may be open
/// (tunnel ends, a missing roof, a hole in the floor), non-manifold or wound either way; the
/// region closes what the mesh leaves open. The free space is a voxel grid over the region
/// (0.1 m, coarser only for regions too large to hold): the voxels off the surface fall into
/// connected components that the surface band and the region's faces bound, and each is called
/// free or rock by the surfaces around it (the side rope's winding says they face), with the
/// generalised winding number (winding_number.h) for an inside-out cavity and, point by point,
/// for a component the region leaves open to the outside (sim/mesh/src/free_space_grid.h says how).
///
/// Every query is const and safe to call from many threads at once. Not copyable; movable (the
/// mesh and the Bullet objects live behind a pointer, so references from shape() and mesh() stay
/// valid across a move of the MeshWorld).
class MeshWorld {
 public:
  /// @param region the mine's region (metres, world frame): space outside it is rock, whatever
  ///        the mesh says (the scenario's `region:`). Unset: the mesh bounds.
  /// @param encloses which side of the surfaces is free space (mesh_options.encloses).
  /// @pre the mesh has at least one triangle, all indices in range, finite vertices; the region,
  ///      if given, is not empty and finite.
  /// @throws InputError otherwise (field "mesh" or "region").
  explicit MeshWorld(TriangleMesh mesh, std::optional<Eigen::AlignedBox3d> region = std::nullopt,
                     MeshEncloses encloses = MeshEncloses::kFreeSpace);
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
  /// The free region: the constructor's region intersected with bounds() (bounds() without one);
  /// for solid bodies (MeshEncloses::kRock) the region itself, its unbounded sides at bounds().
  /// Space outside it is rock.
  [[nodiscard]] Eigen::AlignedBox3d freeRegion() const;
  /// Whether a region was given at construction.
  [[nodiscard]] bool hasRegion() const;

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

  /// The generalised winding number of the mesh at p (FastWindingNumber, rope's sign: +1 in the
  /// free space of a mesh wound to face it, -1 in that of an inside-out mesh, 0 in the rock, and
  /// in between near the holes of an open mesh). Thread-safe.
  [[nodiscard]] double windingNumber(const Eigen::Vector3d& p) const;

  /// Whether p lies in the free space: inside freeRegion() and in a free component of the
  /// free-space grid (class comment). Within a voxel of the surface, p is free when it sees the
  /// centre of a neighbouring free voxel without crossing a triangle. In a component the
  /// surfaces face from both sides (an opening that no region closes) the winding number
  /// answers: |w| > 1/2 (Jacobson et al. 2013, section 3; |w| < 1/2 for a mesh of solid bodies,
  /// MeshEncloses::kRock). Points outside freeRegion() are rock. Thread-safe.
  [[nodiscard]] bool inFreeSpace(const Eigen::Vector3d& p) const;

  /// Distance (metres) from p to the nearest face of freeRegion() when a region was given (its
  /// faces are walls of the free space), 0 outside it; +infinity without a region.
  [[nodiscard]] double regionClearance_m(const Eigen::Vector3d& p) const;

  /// The free-space model's figures: the voxel grid that the surfaces and the region bound
  /// (inFreeSpace), and how its components were called.
  struct FreeSpaceModel {
    double resolution_m = 0.0;         ///< voxel edge
    std::size_t components = 0;        ///< connected components off the surface band
    std::size_t free_components = 0;   ///< faced by the surfaces (or wrapped, inside out)
    std::size_t rock_components = 0;   ///< turned away from
    std::size_t leaky_components = 0;  ///< faced from both sides: an opening the region leaves
    double free_volume_m3 = 0.0;
    double leaky_volume_m3 = 0.0;  ///< answered by the winding number, point by point
  };
  [[nodiscard]] FreeSpaceModel freeSpaceModel() const;

  /// How far the ray o + t d (d a unit vector, o in the free space) stays in the free space up to
  /// end_m, for a lidar beam that must not leave the mine through a hole in its mesh
  /// (Lidar::scan's RayBound). For a mesh of solid bodies (MeshEncloses::kRock) a ray that met
  /// no triangle cannot have entered a body: end_m (no cut). Otherwise the ray is first cut where
  /// it leaves freeRegion() (exact, slab test), then where it first enters a rock voxel of the
  /// free-space grid (a walk that crosses open space block by block): a ray that leaves through
  /// an opening stops there, and does not come back in through another. In a component the grid
  /// cannot call, the last free point of a bracket of 1 cm around where |w| crosses 1/2 (regula
  /// falsi, Illinois). Returns a value in [0, end_m]. Thread-safe.
  [[nodiscard]] double freeRayLength(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                     double end_m, bool met_triangle) const;

  /// Whether a sphere of radius_m swept from a to b stays in the free space without touching the
  /// mesh: exact for the mesh (segment-triangle distances against every triangle the BVH cannot
  /// rule out) and for the region (both ends inside the box), and firstPointOutside(a, b, step)
  /// with step = radius_m / 2 in [2 cm, 25 cm] for the openings. @pre radius_m >= 0.
  /// Thread-safe.
  [[nodiscard]] bool sphereSweepFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                     double radius_m) const;

  /// The first of a, the points every step_m along [a, b], and b that is not inFreeSpace, if any.
  /// Clear of the mesh, a segment leaves the free space only out of the region or through an
  /// opening of the mesh (a hole, an open end: the winding number passes 1/2 with no triangle
  /// crossed), which these samples find unless the segment goes out and back within one step.
  /// Non-finite input or a step that is not positive gives a; at most 10^6 samples (a longer
  /// segment is sampled more coarsely). Thread-safe.
  [[nodiscard]] std::optional<Eigen::Vector3d> firstPointOutside(const Eigen::Vector3d& a,
                                                                 const Eigen::Vector3d& b,
                                                                 double step_m) const;

  /// Whether a sphere of radius_m swept from a to b meets the mesh (some triangle closer than
  /// radius_m to the segment; a segment that crosses the surface has distance 0): the contact
  /// test of the ground-truth monitor, free space aside. Non-finite input counts as contact.
  /// Thread-safe.
  [[nodiscard]] bool sweepTouchesMesh(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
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
