#pragma once
// The free space that a mesh and its region enclose together, as a voxel grid (internal to
// rope::sim; MeshWorld answers every free-space question through it).
//
// The grid spans the region (the mesh bounds without one) at a resolution finer than any map's.
// Voxels that a triangle touches are the surface band (exact triangle-box overlap, Akenine-Moller,
// "Fast 3D triangle-box overlap testing", JGT 2001). The other voxels fall into connected
// components (6-connected, a flood fill that the surface band and the region's faces bound), and
// each component is classified by the surfaces around it: a triangle votes, with its area, for
// the component its front (the side rope's winding says is free) looks into and against the one
// its back looks into. A component that (nearly) all the surfaces round it face is free space, one
// they (nearly) all turn their backs on is rock, so a roofless mine under a ceiling, a tile with open ends inside a box and a raise with
// a hole in its floor are each a closed cavity. The generalised winding number stays where it is
// right: it tells an inside-out closed cavity (faced away from, yet wrapped: |w| > 1/2) from rock,
// and it answers point by point in a component the votes cannot call: one faced from both sides
// (an opening the region does not close, so that the cavity and the rock outside are one
// component, or a mesh too noisy to say).
//
// The grid is stored as blocks of 8^3 voxels: a block wholly in one component is one byte, a
// block the surface crosses keeps a byte per voxel. A Chebyshev distance over the blocks (to the
// nearest block that is not wholly free) lets a ray walk cross open space in long jumps.
// Immutable after construction; every query is safe from many threads.

#include "rope/sim/mesh/mesh.h"
#include "rope/sim/mesh/mesh_world.h"
#include "rope/sim/mesh/winding_number.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rope::sim::detail {

class FreeSpaceGrid {
 public:
  /// What a voxel is.
  enum class Cell : std::uint8_t {
    kRock = 0,     ///< in a component classified as rock
    kFree = 1,     ///< in a component classified as free space
    kLeaky = 2,    ///< in a component the votes cannot call: ask the winding number
    kSurface = 3,  ///< a triangle touches the voxel
  };

  struct Options {
    double resolution_m = 0.1;  ///< voxel edge; grown by 1.25x steps until the grid fits
    std::size_t max_blocks = std::size_t{1} << 23;  ///< 8^3-voxel blocks at most
    std::size_t max_bytes = std::size_t{96} << 20;  ///< estimated memory at most
    bool encloses_rock = false;  ///< MeshEncloses::kRock: free space is outside the bodies
    /// The surface band is every voxel within this many voxels of a triangle (a box test, so up
    /// to sqrt(3) times more along a diagonal): gaps narrower than about twice it plus a voxel,
    /// too narrow for any UAV, are sealed, as published meshes have them between their parts.
    double band_voxels = 1.5;
  };

  /// @pre box is not empty and finite; the mesh's indices are in range.
  FreeSpaceGrid(const TriangleMesh& mesh, const Eigen::AlignedBox3d& box,
                const FastWindingNumber& winding, const Options& options);

  /// The voxel of p; kRock outside the box.
  [[nodiscard]] Cell at(const Eigen::Vector3d& p) const;

  /// Where the ray o + t d (d unit) first enters a rock voxel, walking up to end_m: end_m when it
  /// does not. `leaky` is set when the walk met a kLeaky voxel first (the caller decides there).
  struct Walk {
    double t = 0.0;
    bool leaky = false;
  };
  [[nodiscard]] Walk firstRockAlong(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                    double end_m) const;

  /// Centres of the voxels on the cube of Chebyshev radius `ring` (in voxels) round p's voxel
  /// that are not surface and lie in the grid, nearest first, with their cells.
  void neighbours(const Eigen::Vector3d& p, int ring,
                  std::vector<std::pair<Eigen::Vector3d, Cell>>& out) const;
  /// The rings that reach past the surface band from any voxel in it.
  [[nodiscard]] int bandRings() const { return band_rings_; }

  [[nodiscard]] double resolution_m() const { return h_; }
  [[nodiscard]] const Eigen::AlignedBox3d& box() const { return box_; }

  /// Figures of the construction (MeshWorld::freeSpaceModel; resolution_m set once built).
  using Stats = MeshWorld::FreeSpaceModel;
  [[nodiscard]] const Stats& stats() const { return stats_; }

 private:
  static constexpr int kB = 8;  // voxels per block edge
  static constexpr int kBV = kB * kB * kB;
  static constexpr std::uint8_t kMixed = 0xFF;
  struct Builder;

  [[nodiscard]] bool voxelOf(const Eigen::Vector3d& p, std::array<long, 3>& v) const;
  [[nodiscard]] Cell cellAt(long x, long y, long z) const;
  [[nodiscard]] std::size_t blockIndex(long bx, long by, long bz) const {
    return (static_cast<std::size_t>(bz) * static_cast<std::size_t>(nb_[1]) +
            static_cast<std::size_t>(by)) *
               static_cast<std::size_t>(nb_[0]) +
           static_cast<std::size_t>(bx);
  }

  Eigen::AlignedBox3d box_;
  double h_ = 0.1;
  int band_rings_ = 1;
  std::array<long, 3> nv_{};                          // voxels per axis
  std::array<long, 3> nb_{};                          // blocks per axis
  std::vector<std::uint8_t> block_state_;             // a Cell, or kMixed
  std::vector<std::int32_t> block_mixed_;             // index into mixed_, or -1
  std::vector<std::array<std::uint8_t, kBV>> mixed_;  // per-voxel Cells of the mixed blocks
  std::vector<std::uint8_t> block_free_distance_;     // Chebyshev blocks to one not wholly free
  Stats stats_;
};

}  // namespace rope::sim::detail
