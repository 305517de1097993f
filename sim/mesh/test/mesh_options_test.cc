// The mesh options: axis remaps, scale, transform, dropping components, winding (true and
// auto, closed and open), and the warnings that name the option.
#include "rope/sim/mesh/mesh_options.h"

#include "rope/sim/testing/mesh_shapes.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/mesh/mesh_inspection.h"
#include "rope/sim/mesh/mesh_world.h"
#include "rope/sim/mesh/winding_number.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace rope::sim {
namespace {

using Eigen::Vector3d;

bool anyWarningNames(const MeshOptionsReport& r, const std::string& option) {
  for (const auto& w : r.warnings) {
    if (w.find(option) != std::string::npos) return true;
  }
  return false;
}

TEST(MeshOptions, EveryUpAxisTurnsThatAxisUpWithAProperRotation) {
  const std::vector<std::pair<UpAxis, Vector3d>> axes = {
      {UpAxis::kX, Vector3d::UnitX()},       {UpAxis::kY, Vector3d::UnitY()},
      {UpAxis::kZ, Vector3d::UnitZ()},       {UpAxis::kMinusX, -Vector3d::UnitX()},
      {UpAxis::kMinusY, -Vector3d::UnitY()}, {UpAxis::kMinusZ, -Vector3d::UnitZ()}};
  for (const auto& [axis, v] : axes) {
    const Eigen::Matrix3d r = upAxisRotation(axis);
    EXPECT_TRUE((r * v).isApprox(Vector3d::UnitZ())) << toString(axis);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12) << toString(axis);
    EXPECT_TRUE((r.transpose() * r).isIdentity(1e-12)) << toString(axis);
    EXPECT_EQ(parseUpAxis(toString(axis)), axis);
  }
  // -y undoes loadMesh's COLLADA turn (x, y, z) -> (x, -z, y).
  EXPECT_TRUE((upAxisRotation(UpAxis::kMinusY) * Vector3d(1, -3, 2)).isApprox(Vector3d(1, 2, 3)));
  EXPECT_TRUE((upAxisRotation(UpAxis::kY) * Vector3d(1, 2, 3)).isApprox(Vector3d(1, -3, 2)));
  EXPECT_EQ(parseUpAxis("+x"), UpAxis::kX);
  EXPECT_THROW((void)parseUpAxis("up"), InputError);
  EXPECT_THROW((void)parseFlipWinding("yes"), InputError);
}

TEST(MeshOptions, UpAxisScaleAndTransformMoveTheVerticesAndKeepTheWinding) {
  const TriangleMesh room = test::gridBoxRoom(Vector3d(0, 0, 0), Vector3d(4, 2, 1), 1);
  MeshOptions o;
  o.up_axis = UpAxis::kY;
  o.scale = 2.0;
  o.rotation_rpy_deg = Vector3d(0, 0, 90);
  o.translation_m = Vector3d(10, 0, -1);
  const TriangleMesh m = applyMeshOptions(room, o);
  ASSERT_EQ(m.triangles.size(), room.triangles.size());
  // The corner (4, 2, 1): up y -> (4, -1, 2); x2 -> (8, -2, 4); yaw 90 -> (2, 8, 4); +t.
  const Eigen::AlignedBox3d b = m.bounds();
  EXPECT_TRUE(b.max().isApprox(Vector3d(12, 8, 3), 1e-6)) << b.max().transpose();
  EXPECT_TRUE(b.min().isApprox(Vector3d(10, 0, -1), 1e-6)) << b.min().transpose();
  // A proper rotation keeps the triangles facing the room.
  EXPECT_NEAR(windingNumberExact(m, b.center()), 1.0, 1e-6);
  EXPECT_NEAR(enclosedVolume_m3(m), 8.0 * 8.0, 1e-3);
  // Identity options leave the mesh as it is, bit for bit.
  const TriangleMesh same = applyMeshOptions(room, MeshOptions{});
  EXPECT_EQ(same.vertices, room.vertices);
  EXPECT_EQ(same.triangles, room.triangles);
}

TEST(MeshOptions, InvalidOptionsNameTheField) {
  MeshOptions o;
  o.scale = 0.0;
  try {
    (void)applyMeshOptions(test::gridBoxRoom(Vector3d::Zero(), Vector3d::Ones(), 1), o, {}, nullptr,
                           "w.yaml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "w.yaml");
    EXPECT_EQ(e.field(), "mesh_options.scale");
  }
  o.scale = 1.0;
  o.translation_m.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(o.validate(), InputError);
}

TEST(MeshOptions, SmallComponentsAreDroppedAndTheLargestKept) {
  TriangleMesh m = test::gridBoxRoom(Vector3d(0, 0, 0), Vector3d(20, 10, 5), 4);  // 192 triangles
  const TriangleMesh cube =
      test::flipped(test::gridBoxRoom(Vector3d(3, 3, 1), Vector3d(5, 5, 3), 1));
  const int base = static_cast<int>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), cube.vertices.begin(), cube.vertices.end());
  for (const auto& t : cube.triangles) m.triangles.push_back(t + Eigen::Vector3i::Constant(base));
  int count = 0;
  {
    TriangleMesh welded = m;
    weldVertices(welded);
    (void)triangleComponents(welded, count);
    EXPECT_EQ(count, 2);
  }
  MeshOptions o;
  o.min_component_triangles = 13;  // the cube has 12
  MeshOptionsReport r;
  TriangleMesh kept = applyMeshOptions(m, o, {}, &r);
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.dropped_components, 1u);
  EXPECT_EQ(r.dropped_triangles, 12u);
  EXPECT_EQ(kept.triangles.size(), 192u);
  EXPECT_TRUE(kept.bounds().isApprox(Eigen::AlignedBox3d(Vector3d(0, 0, 0), Vector3d(20, 10, 5))));
  // By size: a 2 m cube's diagonal is 3.46 m.
  o = MeshOptions{};
  o.min_component_size_m = 4.0;
  kept = applyMeshOptions(m, o, {}, &r);
  EXPECT_EQ(r.dropped_triangles, 12u);
  // Never the largest: a threshold above every component keeps component 0.
  o = MeshOptions{};
  o.min_component_triangles = 100000;
  kept = applyMeshOptions(m, o, {}, &r);
  EXPECT_EQ(kept.triangles.size(), 192u);
}

TEST(MeshOptions, FlipTrueReversesEveryTriangle) {
  const TriangleMesh room = test::gridBoxRoom(Vector3d(0, 0, 0), Vector3d(3, 3, 3), 2);
  MeshOptions o;
  o.flip_winding = FlipWinding::kTrue;
  MeshOptionsReport r;
  const TriangleMesh m = applyMeshOptions(room, o, {Vector3d(1, 1, 1)}, &r);
  EXPECT_TRUE(r.flipped);
  EXPECT_NEAR(windingNumberExact(m, Vector3d(1, 1, 1)), -1.0, 1e-9);
  // Flipping a mesh that already faced the free space is warned about, naming the option.
  EXPECT_TRUE(anyWarningNames(r, "mesh_options.flip_winding"));
}

TEST(MeshOptions, AutoFlipsAnInsideOutClosedMeshAndLeavesAGoodOne) {
  const TriangleMesh room = test::gridBoxRoom(Vector3d(0, 0, 0), Vector3d(6, 4, 3), 3);
  MeshOptions o;
  o.flip_winding = FlipWinding::kAuto;
  MeshOptionsReport r;
  TriangleMesh m = applyMeshOptions(test::flipped(room), o, {Vector3d(3, 2, 1.5)}, &r);
  EXPECT_TRUE(r.flipped);
  EXPECT_NEAR(windingNumberExact(m, Vector3d(3, 2, 1.5)), 1.0, 1e-6);
  EXPECT_TRUE(r.warnings.empty());
  // Without free points, the signed volume decides the same.
  m = applyMeshOptions(test::flipped(room), o, {}, &r);
  EXPECT_TRUE(r.flipped);
  EXPECT_NE(r.orientation_basis.find("signed volume"), std::string::npos);
  m = applyMeshOptions(room, o, {Vector3d(3, 2, 1.5)}, &r);
  EXPECT_FALSE(r.flipped);
  EXPECT_GT(enclosedVolume_m3(m), 0.0);
}

TEST(MeshOptions, AutoOrientsAnOpenInsideOutMeshByItsFreePoints) {
  // A tube open at both ends, inside out: the signed volume depends on the reference point, the
  // winding number at a point in the tube does not.
  const TriangleMesh t = test::flipped(test::tube(2.0, 30.0, 24, 30));
  MeshOptions o;
  o.flip_winding = FlipWinding::kAuto;
  MeshOptionsReport r;
  const TriangleMesh m = applyMeshOptions(t, o, {Vector3d(15, 0, 0), Vector3d(40, 0, 0)}, &r);
  EXPECT_TRUE(r.flipped);
  EXPECT_EQ(r.free_point_votes, -1);  // the point outside the tube does not vote
  EXPECT_NE(r.orientation_basis.find("1 of 2 free points"), std::string::npos);
  EXPECT_GT(windingNumberExact(m, Vector3d(15, 0, 0)), 0.9);
}

TEST(MeshOptions, AnInsideOutMeshLeftAsLoadedIsWarnedAboutNamingTheOption) {
  const TriangleMesh room = test::gridBoxRoom(Vector3d(0, 0, 0), Vector3d(6, 4, 3), 2);
  MeshOptions o;
  o.min_component_triangles = 1;  // something to apply, the winding kept
  MeshOptionsReport r;
  const TriangleMesh m = applyMeshOptions(test::flipped(room), o, {Vector3d(3, 2, 1.5)}, &r);
  EXPECT_FALSE(r.flipped);
  EXPECT_TRUE(anyWarningNames(r, "mesh_options.flip_winding: auto")) << r.warnings.size();
  // Free space holds either way: |w| > 1/2.
  const MeshWorld world(m);
  EXPECT_TRUE(world.inFreeSpace(Vector3d(3, 2, 1.5)));
  EXPECT_FALSE(world.inFreeSpace(Vector3d(7, 2, 1.5)));
}

TEST(MeshOptions, AFlatMineStandingOnItsSideIsWarnedAboutNamingUpAxis) {
  // 40 x 2 x 30 m: thin along y, so y is vertical.
  const TriangleMesh flat = test::gridBoxRoom(Vector3d(0, 0, 0), Vector3d(40, 2, 30), 2);
  MeshOptions o;
  o.scale = 1.0 + 1e-9;  // something to apply
  MeshOptionsReport r;
  (void)applyMeshOptions(flat, o, {}, &r);
  EXPECT_TRUE(anyWarningNames(r, "mesh_options.up_axis"));
  o.up_axis = UpAxis::kY;
  (void)applyMeshOptions(flat, o, {}, &r);
  EXPECT_FALSE(anyWarningNames(r, "mesh_options.up_axis"));
}

}  // namespace
}  // namespace rope::sim
