#include "rope/render/renderer.h"

#include "rope/render/errors.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

#include <sys/wait.h>
#include <unistd.h>

namespace rope::render {
namespace {

using test::colorDistance;
using test::countNear;
using test::expectInputError;
using test::pixel;

constexpr int kW = 320;
constexpr int kH = 240;

RenderOptions smallOptions(CutAway cut = CutAway::kBackFaces) {
  RenderOptions o;
  o.width_px = kW;
  o.height_px = kH;
  o.supersample = 2;
  o.cut_away = cut;
  return o;
}

// The side camera framed on the whole room scene, used for every layer so positions agree.
Camera sideCamera() {
  return fitCamera(CameraPreset::kSide, test::roomScene().bounds(), static_cast<double>(kW) / kH);
}

Eigen::Vector2d at(const Camera& c, const Eigen::Vector3d& p) {
  Eigen::Vector2d px;
  EXPECT_TRUE(test::project(c, p, kW, kH, px));
  return px;
}

Color pixelAt(const Image& im, const Eigen::Vector2d& px) {
  return pixel(im, static_cast<int>(px.x()), static_cast<int>(px.y()));
}

double distanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t =
      ab.squaredNorm() > 0.0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Expects every pixel farther than `margin_px` from all the projected segments to be background.
void expectBackgroundAwayFrom(const Image& im, const Camera& c,
                              const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& segs,
                              double margin_px) {
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> proj;
  for (const auto& [a, b] : segs) proj.emplace_back(at(c, a), at(c, b));
  int wrong = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const Eigen::Vector2d p(x + 0.5, y + 0.5);
      double d = 1e9;
      for (const auto& [a, b] : proj) d = std::min(d, distanceToSegment(p, a, b));
      // Within byte quantisation of the background colour.
      if (d > margin_px && colorDistance(pixel(im, x, y), colors::kBackground) > 0.6F / 255.0F) {
        ++wrong;
      }
    }
  }
  EXPECT_EQ(wrong, 0) << "pixels drawn away from the layer";
}

// A point of the rope path away from other layers.
const Eigen::Vector3d kRopePoint(2 + 16 * 0.3, 5, 1.5 + 5 * 0.3);

TEST(Renderer, DefaultImageIsAtLeast1600x1200) {
  const RenderOptions o;
  EXPECT_GE(o.width_px, 1600);
  EXPECT_GE(o.height_px, 1200);
  Renderer r;
  const Image im = r.render(test::roomScene(), CameraPreset::kOblique);
  EXPECT_EQ(im.width(), o.width_px);
  EXPECT_EQ(im.height(), o.height_px);
  EXPECT_EQ(im.channels(), 3);
  EXPECT_FALSE(r.glRenderer().empty());
}

TEST(Renderer, MeshAloneIsVisibleAndShaded) {
  Scene s = test::roomScene();
  s.showOnly("stope");
  Renderer r(smallOptions());
  const Camera cam = sideCamera();
  const Image im = r.render(s, cam);
  const int background = countNear(im, colors::kBackground, 0.01F);
  EXPECT_LT(background, kW * kH * 3 / 4) << "the mesh should cover a good part of the frame";
  // The far wall (y = 10) seen through the culled near wall, at the image centre: rock colour.
  const Color back = pixelAt(im, at(cam, {10, 10, 4}));
  EXPECT_GT(back.r, back.g);
  EXPECT_GT(back.g, back.b);
  EXPECT_GT(back.r, 0.3F);
  // The floor, seen at a grazing angle, is shaded differently from the far wall.
  const Color floor = pixelAt(im, at(cam, {10, 2, 0}));
  EXPECT_GT(colorDistance(back, floor), 0.05F);
  EXPECT_GT(colorDistance(floor, colors::kBackground), 0.05F);
  // No layer colour shows.
  for (const Color& c : {colors::kTreeA, colors::kTreeB, colors::kRopePath, colors::kHome}) {
    EXPECT_EQ(countNear(im, c, 0.05F), 0);
  }
}

TEST(Renderer, DepthCueFadesFarWallsButNotLines) {
  const Camera cam = sideCamera();
  const Scene s = test::roomScene();
  RenderOptions flat = smallOptions();
  flat.depth_cue = 0.0F;
  RenderOptions cued = smallOptions();
  cued.depth_cue = 0.6F;
  Renderer r_flat(flat);
  Renderer r_cued(cued);
  const Image a = r_flat.render(s, cam);
  const Image b = r_cued.render(s, cam);
  const Eigen::Vector2d far_wall = at(cam, {4, 10, 6.5});
  EXPECT_GT(colorDistance(pixelAt(a, far_wall), colors::kBackground),
            colorDistance(pixelAt(b, far_wall), colors::kBackground) + 0.05F);
  EXPECT_LE(colorDistance(pixelAt(b, at(cam, kRopePoint)), colors::kRopePath), 0.02F);
}

TEST(Renderer, EachLineLayerAloneHasItsColourWhereExpectedOnly) {
  const Camera cam = sideCamera();
  Renderer r(smallOptions());
  for (const std::string name : {"tree_a", "tree_b"}) {
    Scene s = test::roomScene();
    s.showOnly(name);
    const LineSet& layer = name == "tree_a" ? s.lines[0] : s.lines[1];
    const Image im = r.render(s, cam);
    for (const auto& [a, b] : layer.segments) {
      EXPECT_LE(colorDistance(pixelAt(im, at(cam, 0.5 * (a + b))), layer.color), 0.02F)
          << name << " segment midpoint";
    }
    EXPECT_GT(countNear(im, layer.color, 0.02F), 50) << name;
    const Color other = name == "tree_a" ? colors::kTreeB : colors::kTreeA;
    EXPECT_EQ(countNear(im, other, 0.1F), 0) << name;
    expectBackgroundAwayFrom(im, cam, layer.segments, 4.0);
  }
}

TEST(Renderer, EachPathAloneHasItsColourWhereExpectedOnly) {
  const Camera cam = sideCamera();
  Renderer r(smallOptions());
  for (const std::string name : {"raw_path", "rope_path"}) {
    Scene s = test::roomScene();
    s.showOnly(name);
    const Polyline& path = name == "raw_path" ? s.polylines[0] : s.polylines[1];
    const Image im = r.render(s, cam);
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> segs;
    for (std::size_t i = 0; i + 1 < path.points.size(); ++i) {
      segs.emplace_back(path.points[i], path.points[i + 1]);
      EXPECT_LE(colorDistance(pixelAt(im, at(cam, 0.5 * (path.points[i] + path.points[i + 1]))),
                              path.color),
                0.02F)
          << name << " segment " << i;
    }
    expectBackgroundAwayFrom(im, cam, segs, 5.0);
  }
}

TEST(Renderer, RopePathIsThickerThanRawPath) {
  // Count the path's pixels along a vertical scan line crossing a horizontal piece of each path.
  const Camera cam = sideCamera();
  Renderer r(smallOptions());
  Scene s = test::roomScene();
  auto thickness = [&](const std::string& name, const Color& color) {
    s.showOnly(name);
    const Image im = r.render(s, cam);
    // raw path: the horizontal (6,5,4)-(14,5,4) piece; rope path: crossing x = 12.
    const Eigen::Vector3d crossing =
        name == "raw_path" ? Eigen::Vector3d(10, 5, 4) : Eigen::Vector3d(12, 5, 1.5 + 5 * 0.625);
    const Eigen::Vector2d p = at(cam, crossing);
    int n = 0;
    for (int y = 0; y < kH; ++y) {
      n += colorDistance(pixel(im, static_cast<int>(p.x()), y), color) < 0.1F ? 1 : 0;
    }
    return n;
  };
  EXPECT_GT(thickness("rope_path", colors::kRopePath), thickness("raw_path", colors::kRawPath));
}

TEST(Renderer, MarkersAreLitSpheresOfTheirColour) {
  const Camera cam = sideCamera();
  Renderer r(smallOptions());
  for (const std::string name : {"home", "mission_end"}) {
    Scene s = test::roomScene();
    s.showOnly(name);
    const MarkerSet& m = name == "home" ? s.markers[1] : s.markers[0];
    const Image im = r.render(s, cam);
    const Eigen::Vector2d c = at(cam, m.points[0]);
    EXPECT_LE(colorDistance(pixelAt(im, c), m.color), 0.1F) << name;
    // Radius in pixels from the projection of a point on the sphere's rim.
    const double radius_px = (at(cam, m.points[0] + Eigen::Vector3d(m.radius_m, 0, 0)) - c).norm();
    EXPECT_GT(radius_px, 2.0);
    expectBackgroundAwayFrom(im, cam, {{m.points[0], m.points[0]}}, radius_px + 3.0);
    // Shading: the rim is darker than the centre.
    const Color rim = pixelAt(im, c + Eigen::Vector2d(0.0, 0.8 * radius_px));
    EXPECT_LT(rim.r + rim.g + rim.b, pixelAt(im, c).r + pixelAt(im, c).g + pixelAt(im, c).b);
  }
  Scene s = test::roomScene();
  s.showOnly("home");
  s.setVisible("mission_end", true);
  const Image both = r.render(s, cam);
  EXPECT_LE(colorDistance(pixelAt(both, at(cam, s.markers[0].points[0])), colors::kMissionEnd),
            0.1F);
  EXPECT_LE(colorDistance(pixelAt(both, at(cam, s.markers[1].points[0])), colors::kHome), 0.1F);
}

TEST(Renderer, CutAwayShowsThePathInsideTheStope) {
  const Camera cam = sideCamera();
  const Scene s = test::roomScene();
  for (CutAway cut : {CutAway::kBackFaces, CutAway::kNearHalf}) {
    Renderer r(smallOptions(cut));
    const Image im = r.render(s, cam);
    EXPECT_LE(colorDistance(pixelAt(im, at(cam, kRopePoint)), colors::kRopePath), 0.02F);
    EXPECT_GT(countNear(im, colors::kTreeA, 0.02F), 50);
    EXPECT_GT(countNear(im, colors::kTreeB, 0.02F), 50);
  }
  // Without the cut, the near wall hides the inside: only rock shows there.
  Renderer r(smallOptions(CutAway::kNone));
  const Image closed = r.render(s, cam);
  const Color c = pixelAt(closed, at(cam, kRopePoint));
  EXPECT_GT(colorDistance(c, colors::kRopePath), 0.2F);
  EXPECT_GT(colorDistance(c, colors::kBackground), 0.1F);
  EXPECT_EQ(countNear(closed, colors::kTreeA, 0.05F), 0);
  EXPECT_EQ(countNear(closed, colors::kTreeB, 0.05F), 0);
}

TEST(Renderer, OnTopLayersShowThroughClosedWalls) {
  const Camera cam = sideCamera();
  Scene s = test::roomScene();
  s.polylines[1].on_top = true;
  s.markers[1].on_top = true;
  Renderer r(smallOptions(CutAway::kNone));
  const Image im = r.render(s, cam);
  EXPECT_LE(colorDistance(pixelAt(im, at(cam, kRopePoint)), colors::kRopePath), 0.02F);
  EXPECT_LE(colorDistance(pixelAt(im, at(cam, s.markers[1].points[0])), colors::kHome), 0.1F);
  // The others stay behind the near wall.
  EXPECT_EQ(countNear(im, colors::kTreeA, 0.05F), 0);
  EXPECT_GT(colorDistance(pixelAt(im, at(cam, s.markers[0].points[0])), colors::kMissionEnd), 0.3F);
}

TEST(Renderer, CutAwayWorksWhateverTheWindingWithTheClipPlane) {
  const Camera cam = sideCamera();
  Scene s = test::roomScene();
  s.meshes[0].flipWinding();
  Renderer r(smallOptions(CutAway::kNearHalf));
  const Image im = r.render(s, cam);
  EXPECT_LE(colorDistance(pixelAt(im, at(cam, kRopePoint)), colors::kRopePath), 0.02F);
  // The far wall still shows (two-sided lighting), in rock colour.
  const Color back = pixelAt(im, at(cam, {4, 10, 6.5}));
  EXPECT_GT(back.r, back.b);
  EXPECT_GT(colorDistance(back, colors::kBackground), 0.1F);
}

TEST(Renderer, VoxelsAreShadedCubesCutByTheClipPlane) {
  const Camera cam = sideCamera();
  Scene s = test::roomScene();
  s.meshes.clear();
  s.voxels.push_back(test::voxelShell());
  Renderer r(smallOptions(CutAway::kBackFaces));
  const Image im = r.render(s, cam);
  EXPECT_LE(colorDistance(pixelAt(im, at(cam, kRopePoint)), colors::kRopePath), 0.02F);
  // The far voxel wall, where no other layer is drawn, in voxel colour.
  const Color back = pixelAt(im, at(cam, {4, 10, 6.5}));
  EXPECT_GT(back.b, back.r);
  EXPECT_GT(colorDistance(back, colors::kBackground), 0.1F);
  // Without the cut the near voxel wall hides the path.
  Renderer closed_renderer(smallOptions(CutAway::kNone));
  const Image closed = closed_renderer.render(s, cam);
  const Color c = pixelAt(closed, at(cam, kRopePoint));
  EXPECT_GT(c.b, c.r);
  EXPECT_EQ(countNear(closed, colors::kRopePath, 0.05F), 0);
  // Per-voxel colours are used.
  s.voxels[0].colors.assign(s.voxels[0].centers.size(), Color{1.0F, 0.0F, 0.0F});
  const Image red = r.render(s, cam);
  const Color rc = pixelAt(red, at(cam, {4, 10, 6.5}));
  EXPECT_GT(rc.r, 0.3F);
  EXPECT_GT(rc.r, 4.0F * std::max(rc.g, rc.b));  // red, with a little depth-cue fog
}

TEST(Renderer, MeshCropDrawsOnlyWhatLiesInsideTheBox) {
  const Camera cam = sideCamera();
  Scene s = test::roomScene();
  s.showOnly("stope");
  s.meshes[0].crop.extend(Eigen::Vector3d(-1, -1, -1));
  s.meshes[0].crop.extend(Eigen::Vector3d(10, 11, 9));
  Renderer r(smallOptions());
  const Image im = r.render(s, cam);
  // The far wall left of x = 10 is drawn, right of it is cropped away.
  EXPECT_GT(colorDistance(pixelAt(im, at(cam, {5, 10, 4})), colors::kBackground), 0.1F);
  EXPECT_LE(colorDistance(pixelAt(im, at(cam, {15, 10, 4})), colors::kBackground), 0.01F);
  // Lines and markers are not cropped.
  Scene all = test::roomScene();
  all.meshes[0].crop = s.meshes[0].crop;
  const Image with_paths = r.render(all, cam);
  EXPECT_LE(colorDistance(pixelAt(with_paths, at(cam, all.markers[1].points[0])), colors::kHome),
            0.1F);
  EXPECT_GT(countNear(with_paths, colors::kTreeB, 0.02F), 50);
}

TEST(Renderer, MarkersKeepTheirMinimumPixelRadius) {
  const Camera cam = sideCamera();
  Renderer r(smallOptions());
  Scene s = test::roomScene();
  s.showOnly("home");
  s.markers[1].radius_m = 0.01;  // far below a pixel at this distance
  const int tiny = countNear(r.render(s, cam), colors::kHome, 0.3F);
  EXPECT_LE(tiny, 2);
  s.markers[1].min_radius_px = 8.0F;
  const int kept = countNear(r.render(s, cam), colors::kHome, 0.3F);
  // A disc of 8 px radius has 201 pixels; its lit core is within the tolerance.
  EXPECT_GT(kept, 100);
  EXPECT_LT(kept, 220);
  // A radius in metres larger than the minimum wins.
  s.markers[1].radius_m = 1.5;
  EXPECT_GT(countNear(r.render(s, cam), colors::kHome, 0.3F), kept);
}

TEST(Renderer, SceneCutPlaneReplacesTheCutAway) {
  // The room's voxel shell from the top, coloured by height: without a cut the ceiling shows;
  // a cut plane keeping z <= 4 shows the floor.
  Scene s;
  s.voxels.push_back(test::voxelShell());
  s.voxels[0].colorByHeight({1.0F, 0.0F, 0.0F}, {0.0F, 0.0F, 1.0F});
  const Camera top = fitCamera(CameraPreset::kTop, s.bounds(), static_cast<double>(kW) / kH);
  Renderer r(smallOptions(CutAway::kNone));
  const Color ceiling = pixelAt(r.render(s, top), at(top, {10, 5, 8}));
  EXPECT_GT(ceiling.b, 3.0F * ceiling.r);
  s.cut_plane = Eigen::Vector4d(0, 0, -1, 4);
  const Image cut = r.render(s, top);
  const Color floor = pixelAt(cut, at(top, {10, 5, 0}));
  EXPECT_GT(floor.r, 3.0F * floor.b);
  // A mesh is clipped by it too (and not back-face culled): the room from the side, cut above
  // z = 4, shows its near wall's lower half and background above it.
  Scene room = test::roomScene();
  room.showOnly("stope");
  room.cut_plane = Eigen::Vector4d(0, 0, -1, 4);
  Renderer culling(smallOptions(CutAway::kBackFaces));
  const Camera cam = sideCamera();
  const Image side = culling.render(room, cam);
  EXPECT_GT(colorDistance(pixelAt(side, at(cam, {10, 0, 2})), colors::kBackground), 0.1F);
  EXPECT_LE(colorDistance(pixelAt(side, at(cam, {10, 0, 6})), colors::kBackground), 0.01F);
}

TEST(Renderer, SameSceneGivesTheSameBytes) {
  Scene s = test::roomScene();
  s.voxels.push_back(test::voxelShell());
  Renderer r1(smallOptions());
  const Image a = r1.render(s, CameraPreset::kOblique);
  const Image b = r1.render(s, CameraPreset::kOblique);
  Renderer r2(smallOptions());
  const Image c = r2.render(s, CameraPreset::kOblique);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
}

TEST(Renderer, SameBytesWhateverLlvmpipesThreadCount) {
  // llvmpipe reads LP_NUM_THREADS when the first context of a process is made: render in child
  // processes with 1 and 3 rasteriser threads and compare the files byte for byte.
  for (const char* threads : {"1", "3"}) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      setenv("LP_NUM_THREADS", threads, 1);
      Scene s = test::roomScene();
      s.voxels.push_back(test::voxelShell());
      Renderer r(smallOptions());
      savePng(r.render(s, CameraPreset::kOblique), std::string("threads_") + threads + ".png");
      _exit(0);
    }
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  const Image one = loadPng("threads_1.png");
  const Image three = loadPng("threads_3.png");
  EXPECT_EQ(one, three);
}

TEST(Renderer, VoxelSetTooWideForItsSizeIsRefused) {
  Scene s;
  VoxelSet v;
  v.name = "map";
  v.size_m = 0.1;
  v.centers = {{0, 0, 0}, {1e6, 0, 0}};
  s.voxels.push_back(v);
  Renderer r(smallOptions());
  const InputError e = expectInputError([&] { (void)r.render(s, CameraPreset::kTop); });
  EXPECT_EQ(e.field(), "map.size_m");
  EXPECT_EQ(e.value(), "0.1");
}

TEST(Renderer, BadOptionsNameTheField) {
  auto fieldOf = [](auto change) {
    RenderOptions o = smallOptions();
    change(o);
    return expectInputError([&] { Renderer r(o); }).field();
  };
  EXPECT_EQ(fieldOf([](RenderOptions& o) { o.width_px = 0; }), "width_px");
  EXPECT_EQ(fieldOf([](RenderOptions& o) { o.height_px = -5; }), "height_px");
  EXPECT_EQ(fieldOf([](RenderOptions& o) { o.supersample = 0; }), "supersample");
  EXPECT_EQ(fieldOf([](RenderOptions& o) { o.supersample = 5; }), "supersample");
  EXPECT_EQ(fieldOf([](RenderOptions& o) { o.clip_depth_fraction = 1.5; }), "clip_depth_fraction");
  EXPECT_EQ(fieldOf([](RenderOptions& o) { o.ambient = std::nanf(""); }), "ambient");
  EXPECT_EQ(fieldOf([](RenderOptions& o) { o.depth_cue = 1.0F; }), "depth_cue");
  EXPECT_EQ(fieldOf([](RenderOptions& o) { o.headlight = -1.0F; }), "headlight");
  // Larger than OSMesa can draw: refused before any allocation.
  EXPECT_EQ(fieldOf([](RenderOptions& o) {
              o.width_px = 100000;
              o.supersample = 4;
            }),
            "width_px");
}

TEST(Renderer, BadSceneOrCameraNamesTheField) {
  Renderer r(smallOptions());
  Scene s = test::roomScene();
  s.polylines[1].points[0].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(expectInputError([&] { (void)r.render(s, sideCamera()); }).field(),
            "rope_path.points[0]");
  Scene hidden = test::roomScene();
  hidden.showOnly("home");
  hidden.setVisible("home", false);
  EXPECT_EQ(expectInputError([&] { (void)r.render(hidden, CameraPreset::kTop); }).field(), "box");
  Camera cam = sideCamera();
  cam.target = cam.eye;
  EXPECT_EQ(expectInputError([&] { (void)r.render(test::roomScene(), cam); }).field(),
            "camera.target");
}

}  // namespace
}  // namespace rope::render
