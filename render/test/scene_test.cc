#include "rope/render/scene.h"

#include "rope/render/errors.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace rope::render {
namespace {

using test::expectInputError;

TEST(RenderTriangleMesh, NormalsPointIntoTheRoom) {
  const TriangleMesh room = test::boxRoom();
  ASSERT_EQ(room.normals.size(), room.vertices.size());
  const Eigen::Vector3f center(10, 5, 4);
  for (std::size_t i = 0; i < room.vertices.size(); ++i) {
    EXPECT_NEAR(room.normals[i].norm(), 1.0F, 1e-5F);
    // Each face has its own vertices, so a vertex normal is its face's normal, pointing inwards.
    EXPECT_GT(room.normals[i].dot(center - room.vertices[i]), 0.0F) << i;
  }
}

TEST(RenderTriangleMesh, NormalsAreAreaWeighted) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 3}};
  // A unit triangle in z = 0 (normal +z, area 0.5) and a bigger one in x = 0 (normal +x, area 1.5)
  // sharing the edge (0, 2).
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.computeNormals();
  const Eigen::Vector3f expected = Eigen::Vector3f(1.5F, 0.0F, 0.5F).normalized();
  EXPECT_TRUE(m.normals[0].isApprox(expected, 1e-5F));
  EXPECT_TRUE(m.normals[1].isApprox(Eigen::Vector3f::UnitZ(), 1e-5F));
  EXPECT_TRUE(m.normals[3].isApprox(Eigen::Vector3f::UnitX(), 1e-5F));
}

TEST(RenderTriangleMesh, FlipWindingReversesNormals) {
  TriangleMesh room = test::boxRoom();
  const std::vector<Eigen::Vector3f> before = room.normals;
  room.flipWinding();
  room.computeNormals();
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_TRUE(room.normals[i].isApprox(-before[i], 1e-5F)) << i;
  }
}

TEST(RenderTriangleMesh, SignedVolumeAndOrientationIntoTheCavity) {
  TriangleMesh room = test::boxRoom();
  EXPECT_NEAR(room.signedVolume(), -20.0 * 10.0 * 8.0, 1e-3);  // normals point inwards
  EXPECT_FALSE(room.orientIntoCavity());
  room.flipWinding();
  EXPECT_NEAR(room.signedVolume(), 1600.0, 1e-3);
  EXPECT_TRUE(room.orientIntoCavity());
  EXPECT_NEAR(room.signedVolume(), -1600.0, 1e-3);
  const TriangleMesh reference = test::boxRoom();
  for (std::size_t i = 0; i < room.normals.size(); ++i) {
    EXPECT_TRUE(room.normals[i].isApprox(reference.normals[i], 1e-5F)) << i;
  }
}

TEST(RenderTriangleMesh, BadInputNamesFieldAndValue) {
  TriangleMesh m;
  m.name = "stope";
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 1, 3}};
  InputError e = expectInputError([&] { m.validate(); });
  EXPECT_EQ(e.field(), "stope.triangles[1]");
  EXPECT_EQ(e.value(), "0,1,3");
  m.triangles = {{0, -1, 2}};
  EXPECT_EQ(expectInputError([&] { m.computeNormals(); }).field(), "stope.triangles[0]");
  m.triangles = {{0, 1, 2}};
  m.vertices[2].y() = std::numeric_limits<float>::quiet_NaN();
  e = expectInputError([&] { m.validate(); });
  EXPECT_EQ(e.field(), "stope.vertices[2]");
  EXPECT_NE(e.value().find("nan"), std::string::npos);
  m.vertices[2].y() = 1.0F;
  m.normals = {{0, 0, 1}};
  EXPECT_EQ(expectInputError([&] { m.validate(); }).field(), "stope.normals");
}

TEST(RenderLayers, BadSizesNameFieldAndValue) {
  VoxelSet v;
  v.centers = {{0, 0, 0}};
  v.size_m = 0.0;
  InputError e = expectInputError([&] { v.validate(); });
  EXPECT_EQ(e.field(), "voxels.size_m");
  EXPECT_EQ(e.value(), "0");
  v.size_m = -0.2;
  EXPECT_EQ(expectInputError([&] { v.validate(); }).value(), "-0.2");
  v.size_m = 0.2;
  v.colors = {colors::kVoxel, colors::kVoxel};
  EXPECT_EQ(expectInputError([&] { v.validate(); }).field(), "voxels.colors");

  LineSet l;
  l.segments = {{{0, 0, 0}, {1, 1, 1}}};
  l.width_px = 0.0F;
  EXPECT_EQ(expectInputError([&] { l.validate(); }).field(), "lines.width_px");
  l.width_px = 1.0F;
  l.segments[0].second.z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(expectInputError([&] { l.validate(); }).field(), "lines.segments[0]");

  Polyline p;
  p.points = {{0, 0, 0}, {std::nan(""), 0, 0}};
  EXPECT_EQ(expectInputError([&] { p.validate(); }).field(), "path.points[1]");
  p.points.pop_back();
  p.width_px = -3.0F;
  EXPECT_EQ(expectInputError([&] { p.validate(); }).field(), "path.width_px");

  MarkerSet m;
  m.points = {{0, 0, 0}};
  m.radius_m = -1.0;
  EXPECT_EQ(expectInputError([&] { m.validate(); }).field(), "markers.radius_m");
}

TEST(RenderLayers, ColorByHeightRampsFromLowToHigh) {
  VoxelSet v;
  v.centers = {{0, 0, 1}, {5, 0, 3}, {0, 2, 2}};
  v.colorByHeight({0, 0, 1}, {1, 0.5F, 0});
  ASSERT_EQ(v.colors.size(), 3U);
  EXPECT_EQ(v.colors[0], (Color{0, 0, 1}));
  EXPECT_EQ(v.colors[1], (Color{1, 0.5F, 0}));
  EXPECT_EQ(v.colors[2], (Color{0.5F, 0.25F, 0.5F}));
  EXPECT_NO_THROW(v.validate());
  v.centers = {{0, 0, 4}, {1, 0, 4}};
  v.colorByHeight({0.2F, 0.2F, 0.2F}, {1, 1, 1});
  EXPECT_EQ(v.colors[1], (Color{0.2F, 0.2F, 0.2F}));
}

TEST(RenderScene, BoundsCoverVisibleLayersOnly) {
  Scene s = test::roomScene();
  Box b = s.bounds();
  EXPECT_TRUE(b.min.isApprox(Eigen::Vector3d(0, 0, 0)));
  EXPECT_TRUE(b.max.isApprox(Eigen::Vector3d(20, 10, 8)));
  s.showOnly("home");
  b = s.bounds();
  EXPECT_TRUE(b.min.isApprox(Eigen::Vector3d(17.4, 4.4, 5.9)));
  EXPECT_TRUE(b.max.isApprox(Eigen::Vector3d(18.6, 5.6, 7.1)));
  s.setVisible("home", false);
  EXPECT_TRUE(s.bounds().empty());
  VoxelSet v;
  v.size_m = 2.0;
  v.centers = {{1, 1, 1}};
  EXPECT_TRUE(v.bounds().min.isApprox(Eigen::Vector3d(0, 0, 0)));
  EXPECT_TRUE(v.bounds().max.isApprox(Eigen::Vector3d(2, 2, 2)));
}

TEST(RenderBox, GrowIntersectContain) {
  Box a;
  a.extend(Eigen::Vector3d(0, 0, 0));
  a.extend(Eigen::Vector3d(10, 4, 2));
  const Box g = a.grown(1.0);
  EXPECT_EQ(g.min, Eigen::Vector3d(-1, -1, -1));
  EXPECT_EQ(g.max, Eigen::Vector3d(11, 5, 3));
  EXPECT_TRUE(g.contains(a));
  EXPECT_FALSE(a.contains(g));
  EXPECT_TRUE(a.contains(Box{}));
  EXPECT_TRUE(Box{}.grown(5.0).empty());
  Box b;
  b.extend(Eigen::Vector3d(5, 2, -3));
  b.extend(Eigen::Vector3d(20, 20, 1));
  const Box i = a.intersection(b);
  EXPECT_EQ(i.min, Eigen::Vector3d(5, 2, 0));
  EXPECT_EQ(i.max, Eigen::Vector3d(10, 4, 1));
  Box far;
  far.extend(Eigen::Vector3d(50, 50, 50));
  EXPECT_TRUE(a.intersection(far).empty());
  EXPECT_TRUE(a.intersection(Box{}).empty());
}

TEST(RenderTriangleMesh, CropClipsBoundsAndIsValidated) {
  TriangleMesh room = test::boxRoom();
  room.crop.extend(Eigen::Vector3d(5, -5, 1));
  room.crop.extend(Eigen::Vector3d(8, 50, 50));
  const Box b = room.bounds();
  EXPECT_EQ(b.min, Eigen::Vector3d(5, 0, 1));
  EXPECT_EQ(b.max, Eigen::Vector3d(8, 10, 8));
  room.crop.max.x() = std::numeric_limits<double>::quiet_NaN();
  const InputError e = expectInputError([&] { room.validate(); });
  EXPECT_EQ(e.field(), "stope.crop");
}

TEST(RenderScene, MarkerPixelRadiusAndCutPlaneAreValidated) {
  Scene s = test::roomScene();
  s.markers[0].min_radius_px = -1.0F;
  EXPECT_EQ(expectInputError([&] { s.validate(); }).field(), "mission_end.min_radius_px");
  s.markers[0].min_radius_px = 6.0F;
  EXPECT_NO_THROW(s.validate());
  s.cut_plane = Eigen::Vector4d(0, 0, 0, 1);
  EXPECT_EQ(expectInputError([&] { s.validate(); }).field(), "cut_plane");
  s.cut_plane = Eigen::Vector4d(0, 0, -1, std::numeric_limits<double>::infinity());
  EXPECT_EQ(expectInputError([&] { s.validate(); }).field(), "cut_plane");
  s.cut_plane = Eigen::Vector4d(0, 0, -1, 4);
  EXPECT_NO_THROW(s.validate());
}

TEST(RenderLayers, ColorByHeightWithASharedRange) {
  VoxelSet v;
  v.centers = {{0, 0, 1}, {0, 0, 2}, {0, 0, 9}};
  const Color low{0, 0, 0};
  const Color high{1, 1, 1};
  v.colorByHeight(low, high, 0.0, 4.0);
  ASSERT_EQ(v.colors.size(), 3U);
  EXPECT_FLOAT_EQ(v.colors[0].r, 0.25F);
  EXPECT_FLOAT_EQ(v.colors[1].r, 0.5F);
  EXPECT_FLOAT_EQ(v.colors[2].r, 1.0F);  // above the range: the end colour
}

TEST(RenderScene, TogglesLayersByName) {
  Scene s = test::roomScene();
  s.showOnly("tree_b");
  EXPECT_FALSE(s.meshes[0].visible);
  EXPECT_FALSE(s.lines[0].visible);
  EXPECT_TRUE(s.lines[1].visible);
  EXPECT_FALSE(s.polylines[1].visible);
  s.setVisible("stope", true);
  EXPECT_TRUE(s.meshes[0].visible);
}

TEST(RenderScene, UnknownLayerNameThrowsAndChangesNothing) {
  Scene s = test::roomScene();
  InputError e = expectInputError([&] { s.setVisible("tree_c", false); });
  EXPECT_EQ(e.field(), "layer");
  EXPECT_EQ(e.value(), "tree_c");
  EXPECT_EQ(expectInputError([&] { s.showOnly("nope"); }).value(), "nope");
  EXPECT_TRUE(s.meshes[0].visible);
  EXPECT_TRUE(s.lines[0].visible);
}

TEST(RenderScene, ValidateReachesEveryLayer) {
  Scene s = test::roomScene();
  EXPECT_NO_THROW(s.validate());
  s.markers[1].radius_m = 0.0;
  EXPECT_EQ(expectInputError([&] { s.validate(); }).field(), "home.radius_m");
}

}  // namespace
}  // namespace rope::render
