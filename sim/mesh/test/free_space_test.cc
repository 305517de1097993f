// The free-space model: what a mesh and its region enclose together (MeshWorld::inFreeSpace,
// MeshWorld::freeRayLength), on rooms whose answers are known.
#include "rope/sim/mesh/mesh_world.h"

#include "rope/sim/testing/mesh_shapes.h"

#include <gtest/gtest.h>

#include <random>

namespace rope::sim {
namespace {

using V3 = Eigen::Vector3d;

TriangleMesh merged(TriangleMesh a, const TriangleMesh& b) {
  const int base = static_cast<int>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const auto& t : b.triangles) a.triangles.emplace_back(t + Eigen::Vector3i::Constant(base));
  return a;
}

// A closed room and a solid pillar standing in it (a box wound outwards).
TriangleMesh roomWithPillar() {
  return merged(test::gridBoxRoom(V3(0, 0, 0), V3(10, 8, 4), 4),
                test::flipped(test::gridBoxRoom(V3(4, 3, 0.5), V3(6, 5, 3.5), 2)));
}

TEST(FreeSpace, ClosedRoomAgreesWithTheWindingNumberAwayFromTheSurface) {
  const MeshWorld world(roomWithPillar());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(0.0, 10.0), uy(0.0, 8.0), uz(0.0, 4.0);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const V3 p{ux(rng), uy(rng), uz(rng)};
    if (world.clearance_m(p) < 0.2) continue;
    const bool wrapped = std::abs(world.windingNumber(p)) > 0.5;
    EXPECT_EQ(world.inFreeSpace(p), wrapped) << p.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 1000);
  const auto model = world.freeSpaceModel();
  EXPECT_GE(model.free_components, 1u);
  EXPECT_GE(model.rock_components, 1u);  // the pillar's inside
  EXPECT_EQ(model.leaky_components, 0u);
  EXPECT_NEAR(model.resolution_m, 0.1, 1e-12);
}

TEST(FreeSpace, NextToTheSurfaceTheSideOfTheWallDecides) {
  const MeshWorld world(roomWithPillar());
  // The pillar's -x face is at x = 4: just in front of it is free, just behind it is rock.
  for (double off : {0.01, 0.03, 0.07, 0.12}) {
    EXPECT_TRUE(world.inFreeSpace(V3(4.0 - off, 4.0, 2.0))) << off;
    EXPECT_FALSE(world.inFreeSpace(V3(4.0 + off, 4.0, 2.0))) << off;
  }
  // The room's own wall at z = 0 (its floor), from above.
  EXPECT_TRUE(world.inFreeSpace(V3(2.0, 2.0, 0.02)));
}

TEST(FreeSpace, AnInsideOutRoomIsStillACavity) {
  const MeshWorld world(test::flipped(test::gridBoxRoom(V3(0, 0, 0), V3(10, 8, 4), 4)));
  EXPECT_TRUE(world.inFreeSpace(V3(5, 4, 2)));
  EXPECT_TRUE(world.inFreeSpace(V3(0.05, 4, 2)));
  EXPECT_EQ(world.freeSpaceModel().free_components, 1u);
}

// A wide, low room without a roof round a pillar whose top is open too (walls only): how a mine
// plan extruded for Gazebo looks. The region's ceiling at the walls' top closes the cavity: the
// room is free, the pillar's inside is rock, and a beam up through the missing roof stops at the
// ceiling.
TEST(FreeSpace, ARooflessRoomUnderItsCeilingIsFree) {
  const TriangleMesh pillar =
      test::flipped(test::gridBoxRoom(V3(15, 15, 0), V3(25, 25, 2), 4, 16u | 32u));
  // The floor covers the room but not the pillar's footprint: four panels round it.
  TriangleMesh room = test::gridBoxRoom(V3(0, 0, 0), V3(40, 40, 2), 8, 16u | 32u);
  test::addGrid(room, V3(0, 0, 0), V3(40, 0, 0), V3(0, 15, 0), 4);
  test::addGrid(room, V3(0, 25, 0), V3(40, 0, 0), V3(0, 15, 0), 4);
  test::addGrid(room, V3(0, 15, 0), V3(15, 0, 0), V3(0, 10, 0), 2);
  test::addGrid(room, V3(25, 15, 0), V3(15, 0, 0), V3(0, 10, 0), 2);
  const TriangleMesh roofless = merged(room, pillar);
  const MeshWorld world(roofless, Eigen::AlignedBox3d(V3(-1e9, -1e9, 0.0), V3(1e9, 1e9, 2.0)));
  const V3 p(5, 20, 1.8);
  EXPECT_TRUE(world.inFreeSpace(p));
  EXPECT_TRUE(world.inFreeSpace(V3(1, 39, 1.95)));
  EXPECT_TRUE(world.inFreeSpace(V3(14.9, 20, 1.0)));   // just before the pillar
  EXPECT_FALSE(world.inFreeSpace(V3(15.1, 20, 1.0)));  // just inside it
  EXPECT_FALSE(world.inFreeSpace(V3(20, 20, 1.9)));    // under its open top
  EXPECT_EQ(world.freeSpaceModel().leaky_components, 0u);
  EXPECT_NEAR(world.freeRayLength(p, V3(0, 0, 1), 20.0, false), 0.2, 1e-3);
  // A beam that meets a wall is not cut.
  const auto hit = world.castRay(p, p + V3(-30, 0, 0));
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(world.freeRayLength(p, V3(-1, 0, 0), hit->distance_m, true), hit->distance_m, 1e-9);
  // Up at a slant, over where the pillar's walls end: stopped at the ceiling, not inside it.
  const V3 d = V3(1, 0, 0.1).normalized();
  EXPECT_NEAR(world.freeRayLength(p, d, 40.0, false), 0.2 / d.z(), 1e-3);
}

// A shaft closed at the top whose only opening is a hole in its floor, above a larger room it
// opens into; the region's floor at the shaft's floor closes it.
TEST(FreeSpace, AShaftWithAHoleInItsFloorIsClosedByTheRegionFloor) {
  TriangleMesh shaft = test::gridBoxRoom(V3(0, 0, 0), V3(4, 4, 20), 4, 16u);  // no floor
  // The floor, but for a 2 x 2 m hole in its middle: a ring of four panels.
  test::addGrid(shaft, V3(0, 0, 0), V3(4, 0, 0), V3(0, 1, 0), 2);
  test::addGrid(shaft, V3(0, 3, 0), V3(4, 0, 0), V3(0, 1, 0), 2);
  test::addGrid(shaft, V3(0, 1, 0), V3(1, 0, 0), V3(0, 2, 0), 2);
  test::addGrid(shaft, V3(3, 1, 0), V3(1, 0, 0), V3(0, 2, 0), 2);
  // Rock below the floor, down to a closed room under it.
  const TriangleMesh mesh = merged(shaft, test::gridBoxRoom(V3(-8, -8, -10), V3(12, 12, -6), 4));
  const MeshWorld world(mesh, Eigen::AlignedBox3d(V3(-1e9, -1e9, 0.0), V3::Constant(1e9)));
  const V3 p(2, 2, 10);
  EXPECT_TRUE(world.inFreeSpace(p));
  EXPECT_FALSE(world.inFreeSpace(V3(2, 2, -3)));  // out of the region
  // Straight down through the hole: the beam stops at the region's floor.
  EXPECT_NEAR(world.freeRayLength(p, V3(0, 0, -1), 16.0, true), 10.0, 1e-3);
  EXPECT_EQ(world.freeSpaceModel().leaky_components, 0u);
}

// A tube without a roof along part of its length, with no region: through the gap the inside
// connects to the space round the tube within its bounds, the surfaces face that component from
// both sides, and the winding number answers there point by point, as it always did.
TEST(FreeSpace, AnOpeningNoRegionClosesFallsBackToTheWindingNumber) {
  const MeshWorld world(merged(test::tube(2.0, 40.0, 16, 16, {10.0, 20.0}),
                               test::gridBoxRoom(V3(0, 6, -6), V3(40, 14, 6), 4)));
  EXPECT_GE(world.freeSpaceModel().leaky_components, 1u);
  for (const V3& p : {V3(30, 0, 0), V3(15, 0, 1.0), V3(15, 0, 1.7), V3(30, 1.9, 1.9)}) {
    EXPECT_EQ(world.inFreeSpace(p), std::abs(world.windingNumber(p)) > 0.5) << p.transpose();
  }
}

// A beam out through a window into the rock, which would meet the back of another room's wall:
// it stops where it leaves the free space, at the window, not at that wall.
TEST(FreeSpace, ABeamOutThroughAnOpeningStopsWhereItLeaves) {
  // Room A with a window in its +x wall (the wall at x = 10 built of panels round the window),
  // room B behind the rock from x = 12; the region box closes nothing here: A's window opens
  // into the rock, which the region's box bounds, and A's component is faced from both sides.
  TriangleMesh a = test::gridBoxRoom(V3(0, 0, 0), V3(10, 10, 4), 4, 2u);
  const V3 X(10, 0, 0);
  test::addGrid(a, X, V3(0, 0, 4), V3(0, 4, 0), 2);                // y 0..4
  test::addGrid(a, X + V3(0, 6, 0), V3(0, 0, 4), V3(0, 4, 0), 2);  // y 6..10
  test::addGrid(a, X + V3(0, 4, 0), V3(0, 0, 1), V3(0, 2, 0), 1);  // below the window
  test::addGrid(a, X + V3(0, 4, 3), V3(0, 0, 1), V3(0, 2, 0), 1);  // above it
  const TriangleMesh mesh = merged(a, test::gridBoxRoom(V3(12, 0, 0), V3(22, 10, 4), 4));
  // The region ends at room A's window wall: the window is closed by the region's face.
  const MeshWorld world(mesh, Eigen::AlignedBox3d(V3::Constant(-1e9), V3(10.0, 1e9, 1e9)));
  const V3 o(5, 5, 2);
  ASSERT_TRUE(world.inFreeSpace(o));
  const auto hit = world.castRay(o, o + V3(20, 0, 0));
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->point.x(), 12.0, 1e-3);  // the back of B's wall
  EXPECT_NEAR(world.freeRayLength(o, V3(1, 0, 0), hit->distance_m, true), 5.0, 1e-3);
}

// A crack in a roof, narrower than the grid's voxels, with a closed room above the rock: Bullet's
// beam slips through the crack and meets the back of the upper room's floor; the beam stops where
// it leaves the free space, at the roof, and does not come back in.
TEST(FreeSpace, ABeamThroughACrackStopsAtTheRoof) {
  TriangleMesh lower = test::gridBoxRoom(V3(0, 0, 0), V3(10, 10, 4), 4, 32u);  // no roof
  test::addGrid(lower, V3(0, 0, 4), V3(0, 10, 0), V3(5, 0, 0), 4);
  test::addGrid(lower, V3(5.04, 0, 4), V3(0, 10, 0), V3(4.96, 0, 0), 4);
  const MeshWorld world(merged(lower, test::gridBoxRoom(V3(0, 0, 6), V3(10, 10, 10), 4)));
  const V3 o(5.02, 5, 2);
  ASSERT_TRUE(world.inFreeSpace(o));
  const auto hit = world.castRay(o, o + V3(0, 0, 20));
  ASSERT_TRUE(hit.has_value());
  ASSERT_NEAR(hit->point.z(), 6.0, 1e-3);  // through the crack
  const double free = world.freeRayLength(o, V3(0, 0, 1), hit->distance_m, true);
  EXPECT_GT(free, 1.7);  // within the surface band (0.25 m) of the roof, never past it
  EXPECT_LT(free, 2.0);
  EXPECT_FALSE(world.inFreeSpace(V3(5.02, 5, 5)));  // the rock between the rooms
  EXPECT_TRUE(world.inFreeSpace(V3(5, 5, 8)));      // the upper room
}

// A region that misses the mesh leaves no free space, and asking of it is no crash.
TEST(FreeSpace, ARegionThatMissesTheMeshHasNoFreeSpace) {
  const MeshWorld world(test::gridBoxRoom(V3(0, 0, 0), V3(10, 8, 4), 4),
                        Eigen::AlignedBox3d(V3(20, 20, 20), V3(30, 30, 30)));
  EXPECT_FALSE(world.inFreeSpace(V3(5, 4, 2)));
  EXPECT_FALSE(world.inFreeSpace(V3(25, 25, 25)));
  EXPECT_EQ(world.freeSpaceModel().components, 0u);
  const double t = world.freeRayLength(V3(5, 4, 2), V3(1, 0, 0), 3.0, true);
  EXPECT_GE(t, 0.0);
  EXPECT_LE(t, 3.0);
}

// A mesh 300 km long and 0.2 m across (one long strip): at 0.1 m its voxels would number more
// along it than a voxel coordinate holds (2^21), so the grid coarsens until they fit, and answers.
TEST(FreeSpace, AVeryLongThinWorldStillFits) {
  TriangleMesh strip;
  strip.vertices = {{0, 0, 0}, {300000, 0, 0}, {300000, 0.2F, 0.2F}, {0, 0.2F, 0.2F}};
  strip.triangles = {{0, 1, 2}, {0, 2, 3}};
  const MeshWorld world(strip);
  const auto model = world.freeSpaceModel();
  EXPECT_GT(model.resolution_m, 300000.0 / double((1 << 21) - 1));
  EXPECT_LT(model.resolution_m, 0.2);
  EXPECT_FALSE(world.inFreeSpace(V3(-1, 0.1, 0.1)));
  const double t = world.freeRayLength(V3(150000, 0.1, 0.05), V3(1, 0, 0), 10.0, false);
  EXPECT_GE(t, 0.0);
  EXPECT_LE(t, 10.0);
}

}  // namespace
}  // namespace rope::sim
