#pragma once
/// @file
/// The generalised winding number of a triangle mesh (Jacobson, Kavan and Sorkine-Hornung,
/// "Robust inside-outside segmentation using generalized winding numbers", SIGGRAPH 2013),
/// evaluated hierarchically as in Barill, Dickson, Schmidt, Levin and Jacobson, "Fast winding
/// numbers for soups and clouds", SIGGRAPH 2018.
///
/// Sign convention (rope's): a mesh wound as TriangleMesh requires (triangles facing the free
/// space) has winding number +1 in its free space and 0 in the rock, so that w is the number of
/// times the surface wraps around a point as seen from the free side. A mesh wound the other way
/// round gives -1 in its free space. On an open mesh w varies smoothly across the holes (it is
/// the fraction of the sphere of directions the surface covers, signed), which is what makes
/// `|w| > 0.5` a robust inside test for meshes with holes and non-manifold edges.

#include "rope/sim/mesh/mesh.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace rope::sim {

/// Exact generalised winding number at p: the sum of the signed solid angles of every triangle
/// seen from p (Van Oosterom and Strackee, IEEE TBME 1983), over 4 pi, in rope's sign
/// convention. O(triangles); the oracle of FastWindingNumber. Degenerate triangles add 0; on the
/// surface itself the value is that of one side or the other (undefined).
[[nodiscard]] double windingNumberExact(const TriangleMesh& mesh, const Eigen::Vector3d& p);

/// The signed solid angle (steradians) of triangle abc seen from p, positive when p sees the
/// triangle's back ((b-a)x(c-a) pointing away from p).
[[nodiscard]] double solidAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                const Eigen::Vector3d& c, const Eigen::Vector3d& p);

/// Hierarchical winding number: a bounding-volume hierarchy over the triangles in which every
/// node keeps the first two moments of its area-weighted normals (the dipole and quadrupole
/// terms of Barill et al., eq. 9-10). A node seen from farther than `accuracy` times its radius
/// contributes its second-order expansion; nearer nodes are opened down to exact solid angles.
/// Immutable after construction, so queries are safe from many threads.
class FastWindingNumber {
 public:
  /// @param accuracy beta of Barill et al.: a node is expanded when the query is farther than
  ///        beta times the node's radius from its centre. 2 (Barill et al.'s value) gives
  ///        |error| < 3e-2 (mean 2e-3) on the tests' meshes, 4 gives < 5e-3; the free-space
  ///        test compares |w| with 1/2, so 2 leaves a wide margin. Larger is slower.
  /// @pre accuracy > 1. @throws std::invalid_argument otherwise.
  explicit FastWindingNumber(const TriangleMesh& mesh, double accuracy = 2.0);

  /// The winding number at p, rope's sign convention (see the file comment).
  [[nodiscard]] double operator()(const Eigen::Vector3d& p) const;

  [[nodiscard]] std::size_t triangles() const { return tris_.size(); }

 private:
  struct Node {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // area-weighted centroid
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // sum of area * unit normal
    Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // sum of area * (c_t - centre) n_t^T
    double radius = 0.0;                               // farthest vertex from centre
    std::int32_t left = 0;                             // first child, or first triangle of a leaf
    std::int32_t count = 0;  // 0 for an inner node (children left, left + 1)
  };
  struct Tri {
    Eigen::Vector3d a, b, c;
  };
  std::vector<Node> nodes_;
  std::vector<Tri> tris_;
  double beta_;
};

}  // namespace rope::sim
