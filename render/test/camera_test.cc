#include "rope/render/camera.h"

#include "rope/render/errors.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace rope::render {
namespace {

using test::expectInputError;

Box roomBox() {
  Box b;
  b.extend(Eigen::Vector3d(0, 0, 0));
  b.extend(Eigen::Vector3d(20, 10, 8));
  return b;
}

TEST(RenderCameraPreset, ParsesNamesBothWays) {
  for (CameraPreset p : {CameraPreset::kSide, CameraPreset::kTop, CameraPreset::kOblique}) {
    EXPECT_EQ(parseCameraPreset(toString(p)), p);
  }
  const InputError e = expectInputError([] { (void)parseCameraPreset("front"); });
  EXPECT_EQ(e.field(), "camera");
  EXPECT_EQ(e.value(), "front");
}

TEST(RenderFitCamera, PresetsLookFromTheirDirection) {
  const Box box = roomBox();
  const Camera side = fitCamera(CameraPreset::kSide, box, 4.0 / 3.0);
  EXPECT_TRUE(side.forward().isApprox(Eigen::Vector3d::UnitY(), 1e-9));
  const Camera top = fitCamera(CameraPreset::kTop, box, 4.0 / 3.0);
  EXPECT_TRUE(top.forward().isApprox(-Eigen::Vector3d::UnitZ(), 1e-9));
  const Camera oblique = fitCamera(CameraPreset::kOblique, box, 4.0 / 3.0);
  // From the -x -y quadrant, looking towards +x +y and downwards.
  EXPECT_GT(oblique.forward().x(), 0.5);
  EXPECT_GT(oblique.forward().y(), 0.5);
  EXPECT_LT(oblique.forward().z(), -0.5);
  for (const Camera& c : {side, top, oblique}) {
    EXPECT_TRUE(c.target.isApprox(box.center()));
    EXPECT_NO_THROW(c.validate());
  }
}

TEST(RenderFitCamera, FramesAllCornersTightly) {
  const Box box = roomBox();
  for (CameraPreset p : {CameraPreset::kSide, CameraPreset::kTop, CameraPreset::kOblique}) {
    for (double aspect : {0.5, 4.0 / 3.0, 3.0}) {
      const int h = 300;
      const int w = static_cast<int>(h * aspect);
      const Camera c = fitCamera(p, box, static_cast<double>(w) / h);
      double max_extent = 0.0;  // largest |ndc| over the corners
      for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3d corner((i & 1) ? 20 : 0, (i & 2) ? 10 : 0, (i & 4) ? 8 : 0);
        Eigen::Vector2d px;
        ASSERT_TRUE(test::project(c, corner, w, h, px));
        const double nx = std::abs(px.x() / w * 2.0 - 1.0);
        const double ny = std::abs(px.y() / h * 2.0 - 1.0);
        EXPECT_LE(nx, 1.0) << toString(p) << " aspect " << aspect;
        EXPECT_LE(ny, 1.0) << toString(p) << " aspect " << aspect;
        max_extent = std::max({max_extent, nx, ny});
        const double depth = (corner - c.eye).dot(c.forward());
        EXPECT_GT(depth, c.near_m);
        EXPECT_LT(depth, c.far_m);
      }
      EXPECT_GT(max_extent, 0.85) << toString(p) << " aspect " << aspect << ": frame too loose";
    }
  }
}

TEST(RenderFitCamera, FromAnyDirectionMatchesThePresetsAndFrames) {
  const Box box = roomBox();
  const Camera oblique = fitCamera(CameraPreset::kOblique, box, 4.0 / 3.0);
  const Camera same =
      fitCameraFrom(directionFrom(-135.0, 35.0), Eigen::Vector3d::UnitZ(), box, 4.0 / 3.0);
  EXPECT_EQ(oblique.eye, same.eye);
  EXPECT_EQ(oblique.near_m, same.near_m);
  // From +x with the image's up along z: y runs to the right.
  const Camera from_x = fitCameraFrom(Eigen::Vector3d(3, 0, 0), Eigen::Vector3d::UnitZ(), box, 1.0);
  EXPECT_TRUE(from_x.forward().isApprox(-Eigen::Vector3d::UnitX(), 1e-12));
  Eigen::Vector2d left;
  Eigen::Vector2d right;
  ASSERT_TRUE(test::project(from_x, {20, 0, 4}, 300, 300, left));
  ASSERT_TRUE(test::project(from_x, {20, 10, 4}, 300, 300, right));
  EXPECT_LT(left.x(), right.x());
  EXPECT_EQ(expectInputError([&] {
              (void)fitCameraFrom(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), box, 1.0);
            }).field(),
            "to_eye");
  EXPECT_EQ(expectInputError([&] {
              (void)fitCameraFrom(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(), box, 1.0);
            }).field(),
            "up");
}

TEST(RenderFitCamera, BadInputNamesTheField) {
  EXPECT_EQ(expectInputError([] { (void)fitCamera(CameraPreset::kSide, Box{}, 1.0); }).field(),
            "box");
  EXPECT_EQ(expectInputError([] { (void)fitCamera(CameraPreset::kSide, roomBox(), 0.0); }).field(),
            "aspect");
  EXPECT_EQ(
      expectInputError([] { (void)fitCamera(CameraPreset::kTop, roomBox(), 1.0, -5.0); }).field(),
      "fov_y_deg");
  Box nan_box = roomBox();
  nan_box.max.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(expectInputError([&] { (void)fitCamera(CameraPreset::kTop, nan_box, 1.0); }).field(),
            "box");
}

TEST(RenderCamera, ValidateRejectsDegenerateCameras) {
  Camera c;
  EXPECT_NO_THROW(c.validate());
  c.target = c.eye;
  EXPECT_EQ(expectInputError([&] { c.validate(); }).field(), "camera.target");
  c = Camera{};
  c.up = c.forward();
  EXPECT_EQ(expectInputError([&] { c.validate(); }).field(), "camera.up");
  c = Camera{};
  c.fov_y_deg = 180.0;
  EXPECT_EQ(expectInputError([&] { c.validate(); }).field(), "camera.fov_y_deg");
  c = Camera{};
  c.near_m = 0.0;
  EXPECT_EQ(expectInputError([&] { c.validate(); }).field(), "camera.near_m");
  c = Camera{};
  c.far_m = c.near_m;
  EXPECT_EQ(expectInputError([&] { c.validate(); }).field(), "camera.far_m");
  c = Camera{};
  c.eye.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(expectInputError([&] { c.validate(); }).field(), "camera.eye");
}

}  // namespace
}  // namespace rope::render
