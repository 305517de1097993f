// planViews on synthetic mines: a long flat drift network, a tall stope and a tiny mission in a
// huge mesh. Checks measurable properties of the renders (how much of the image the mission
// spans, marker pixels, whether a view is a strip, whether the map panel shows every drift),
// and against the whole-mesh framing they replace.
#include "rope/render/view_plan.h"

#include "rope/render/errors.h"
#include "rope/render/renderer.h"
#include "golden.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

namespace rope::render {
namespace {

using test::colorDistance;
using test::countNear;
using test::expectInputError;
using test::pixel;

constexpr int kW = 320;
constexpr int kH = 240;
constexpr double kAspect = static_cast<double>(kW) / kH;

RenderOptions smallOptions() {
  RenderOptions o;
  o.width_px = kW;
  o.height_px = kH;
  o.supersample = 2;
  return o;
}

Box box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Box b;
  b.extend(lo);
  b.extend(hi);
  return b;
}

// A cavity made of 1 m cells: the faces between free and rock cells, wound to face the free
// cell (a closed mesh of the union, however the cells are arranged).
class CellCavity {
 public:
  CellCavity(int nx, int ny, int nz)
      : n_(nx, ny, nz), free_(static_cast<std::size_t>(nx) * ny * nz, 0) {}
  void carve(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi) {  // [lo, hi)
    for (int i = lo.x(); i < hi.x(); ++i) {
      for (int j = lo.y(); j < hi.y(); ++j) {
        for (int k = lo.z(); k < hi.z(); ++k) free_[index(i, j, k)] = 1;
      }
    }
  }
  [[nodiscard]] bool isFree(int i, int j, int k) const {
    if (i < 0 || j < 0 || k < 0 || i >= n_.x() || j >= n_.y() || k >= n_.z()) return false;
    return free_[index(i, j, k)] != 0;
  }
  [[nodiscard]] TriangleMesh mesh() const {
    TriangleMesh m;
    m.name = "stope";
    forEachWall([&](const Eigen::Vector3i& c, int axis, int sign) {
      // The quad on the cell's face towards `sign` along `axis`, facing back into the cell.
      const Eigen::Vector3f centre = c.cast<float>() + Eigen::Vector3f::Constant(0.5F);
      Eigen::Vector3f u = Eigen::Vector3f::Zero();
      Eigen::Vector3f v = Eigen::Vector3f::Zero();
      u[(axis + 1) % 3] = 1.0F;
      v[(axis + 2) % 3] = 1.0F;
      if (sign > 0) std::swap(u, v);  // u x v must point to -sign (into the cell)
      Eigen::Vector3f o = centre - 0.5F * (u + v);
      o[axis] += 0.5F * static_cast<float>(sign);
      test::addGridQuad(m, o, u, v, 1);
    });
    m.computeNormals();
    return m;
  }
  // The rock cells next to the cavity, as a mapper would mark them occupied.
  [[nodiscard]] VoxelSet walls() const {
    VoxelSet v;
    v.name = "map";
    v.size_m = 1.0;
    std::vector<Eigen::Vector3i> seen;
    forEachWall([&](const Eigen::Vector3i& c, int axis, int sign) {
      Eigen::Vector3i r = c;
      r[axis] += sign;
      seen.push_back(r);
    });
    std::sort(seen.begin(), seen.end(), [](const auto& a, const auto& b) {
      return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
    });
    seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
    for (const auto& r : seen) {
      v.centers.push_back(r.cast<double>() + Eigen::Vector3d::Constant(0.5));
    }
    return v;
  }

 private:
  [[nodiscard]] std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * n_.y() + j) * n_.x() + i;
  }
  template <typename F>
  void forEachWall(F f) const {
    for (int k = 0; k < n_.z(); ++k) {
      for (int j = 0; j < n_.y(); ++j) {
        for (int i = 0; i < n_.x(); ++i) {
          if (!isFree(i, j, k)) continue;
          const Eigen::Vector3i c(i, j, k);
          for (int axis = 0; axis < 3; ++axis) {
            for (int sign : {-1, 1}) {
              Eigen::Vector3i nb = c;
              nb[axis] += sign;
              if (!isFree(nb.x(), nb.y(), nb.z())) f(c, axis, sign);
            }
          }
        }
      }
    }
  }
  Eigen::Vector3i n_;
  std::vector<char> free_;
};

// A mission drawn into a world: trees, paths, trajectory and markers, as rope_fly draws them.
struct Mine {
  Scene scene;   // mesh + mission layers
  VoxelSet map;  // the mapped walls
  Box world;
  Box mission;
};

void addMission(Mine& mine, const std::vector<Eigen::Vector3d>& path,
                const std::vector<Eigen::Vector3d>& trajectory) {
  Scene& s = mine.scene;
  LineSet a;
  a.name = "tree_a";
  a.color = colors::kTreeA;
  LineSet b;
  b.name = "tree_b";
  b.color = colors::kTreeB;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    (i % 2 == 0 ? a : b).segments.emplace_back(path[i], path[i + 1]);
  }
  s.lines = {a, b};
  Polyline traj;
  traj.name = "trajectory";
  traj.color = colors::kTrajectory;
  traj.width_px = 2.0F;
  traj.points = trajectory;
  Polyline rope;
  rope.name = "rope_path";
  rope.color = colors::kRopePath;
  rope.width_px = 5.0F;
  rope.points = path;
  s.polylines = {traj, rope};
  MarkerSet home;
  home.name = "home";
  home.color = colors::kHome;
  home.radius_m = 0.6;
  home.min_radius_px = 6.0F;
  home.on_top = true;
  home.points = {path.back()};
  MarkerSet end = home;
  end.name = "mission_end";
  end.color = colors::kMissionEnd;
  end.points = {path.front()};
  s.markers = {end, home};
  for (const auto& p : path) mine.mission.extend(p);
  for (const auto& p : trajectory) mine.mission.extend(p);
}

// 200 x 56 x 6 m: three drifts along x joined by two cross-cuts, the third drift 2 m higher.
Mine flatMine() {
  CellCavity c(200, 60, 6);
  c.carve({0, 2, 0}, {200, 6, 4});
  c.carve({0, 28, 0}, {200, 32, 4});
  c.carve({0, 54, 2}, {200, 58, 6});
  c.carve({40, 2, 1}, {44, 58, 5});
  c.carve({150, 2, 1}, {154, 58, 5});
  Mine mine;
  mine.scene.meshes.push_back(c.mesh());
  mine.map = c.walls();
  mine.world = mine.scene.meshes[0].bounds();
  // Mission end at the far cross-cut's top, home at the near one's foot: 110 x 52 m.
  addMission(mine, {{152, 56, 4}, {152, 30, 3}, {42, 30, 2.5}, {42, 4, 2}},
             {{42, 4, 2}, {42, 56, 3.5}, {152, 56, 4}, {152, 30, 3}, {42, 30, 2.5}, {42, 4, 2}});
  return mine;
}

// A 20 x 20 x 120 m stope, flown from its foot to a drift near its top.
Mine tallStope() {
  Mine mine;
  TriangleMesh m;
  m.name = "stope";
  test::addBoxRoom(m, {0, 0, 0}, {20, 20, 120}, 8);
  m.computeNormals();
  mine.scene.meshes.push_back(m);
  mine.map.size_m = 1.0;
  mine.map.name = "map";
  test::addVoxelShell(mine.map, {0, 0, 0}, {20, 20, 120});
  mine.world = mine.scene.meshes[0].bounds();
  addMission(mine, {{10, 10, 112}, {12, 8, 70}, {8, 12, 30}, {10, 10, 3}},
             {{10, 10, 3},
              {8, 12, 30},
              {12, 8, 70},
              {10, 10, 112},
              {12, 8, 70},
              {8, 12, 30},
              {10, 10, 3}});
  return mine;
}

// A 12 m mission near the floor of a 1000 x 800 x 150 m cavity.
Mine tinyMissionInHugeMesh() {
  Mine mine;
  TriangleMesh m;
  m.name = "stope";
  test::addBoxRoom(m, {0, 0, 0}, {1000, 800, 150}, 20);
  m.computeNormals();
  mine.scene.meshes.push_back(m);
  mine.world = mine.scene.meshes[0].bounds();
  addMission(mine, {{110, 104, 3}, {106, 100, 2}, {100, 100, 1.5}},
             {{100, 100, 1.5}, {106, 101, 2}, {110, 104, 3}, {106, 100, 2}, {100, 100, 1.5}});
  // The mapper saw the floor around the mission.
  mine.map.name = "map";
  mine.map.size_m = 1.0;
  for (int i = 92; i < 118; ++i) {
    for (int j = 92; j < 112; ++j) mine.map.centers.emplace_back(i + 0.5, j + 0.5, -0.5);
  }
  return mine;
}

// Applies the plan's crop to the meshes.
Scene cropped(Scene s, const ViewPlan& plan) {
  for (auto& m : s.meshes) m.crop = plan.crop;
  return s;
}

struct Extent {
  int pixels = 0;  // non-background pixels
  int width = 0;   // of their bounding box
  int height = 0;
};

Extent nonBackground(const Image& im) {
  Extent e;
  int x0 = im.width();
  int x1 = -1;
  int y0 = im.height();
  int y1 = -1;
  for (int y = 0; y < im.height(); ++y) {
    for (int x = 0; x < im.width(); ++x) {
      if (colorDistance(pixel(im, x, y), colors::kBackground) <= 0.03F) continue;
      ++e.pixels;
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
  }
  e.width = x1 >= x0 ? x1 - x0 + 1 : 0;
  e.height = y1 >= y0 ? y1 - y0 + 1 : 0;
  return e;
}

// The projected bounding box of `b`'s corners, clamped to the image, as fractions of its width
// and height.
Eigen::Vector2d projectedSpan(const Camera& cam, const Box& b) {
  Eigen::Vector2d lo(1e9, 1e9);
  Eigen::Vector2d hi(-1e9, -1e9);
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1) ? b.max.x() : b.min.x(), (i & 2) ? b.max.y() : b.min.y(),
                                 (i & 4) ? b.max.z() : b.min.z());
    Eigen::Vector2d px;
    EXPECT_TRUE(test::project(cam, corner, kW, kH, px));
    lo = lo.cwiseMin(px);
    hi = hi.cwiseMax(px);
  }
  lo = lo.cwiseMax(Eigen::Vector2d::Zero());
  hi = hi.cwiseMin(Eigen::Vector2d(kW, kH));
  return {(hi.x() - lo.x()) / kW, (hi.y() - lo.y()) / kH};
}

int markerPixels(const Image& im, const Color& c) { return countNear(im, c, 0.3F); }

// Keeps a render for review under the build tree: <build>/test_output/view_plan/<name>.png.
void keep(const Image& im, const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(ROPE_BINARY_DIR) / "test_output" / "view_plan";
  std::filesystem::create_directories(dir);
  savePng(im, (dir / (name + ".png")).string());
}

TEST(RenderClassifyShape, FlatTallAndCompact) {
  EXPECT_EQ(classifyShape(box({0, 0, 0}, {200, 60, 6})), WorldShape::kFlat);
  EXPECT_EQ(classifyShape(box({0, 0, 0}, {110, 36, 8})), WorldShape::kFlat);
  EXPECT_EQ(classifyShape(box({0, 0, 0}, {20, 20, 120})), WorldShape::kTall);
  EXPECT_EQ(classifyShape(box({0, 0, 0}, {20, 10, 8})), WorldShape::kCompact);
  // Thin but not along the vertical: a wall-like world is not "flat".
  EXPECT_EQ(classifyShape(box({0, 0, 0}, {200, 6, 60})), WorldShape::kCompact);
  EXPECT_EQ(toString(WorldShape::kFlat), "flat");
  EXPECT_EQ(expectInputError([] { (void)classifyShape(Box{}); }).field(), "box");
  EXPECT_EQ(expectInputError([] {
              (void)classifyShape(box({0, 0, 0}, {1, 1, 1}), 1.5);
            }).field(),
            "ratio");
}

TEST(RenderPlanViews, FramesTheMissionAndItsMappedSurroundingsNotTheWorld) {
  const Mine mine = tinyMissionInHugeMesh();
  const ViewPlan plan = planViews(mine.world, mine.mission, mine.map.bounds());
  EXPECT_EQ(plan.shape, WorldShape::kFlat);  // 150 m high, 800 m wide
  EXPECT_TRUE(plan.frame.contains(mine.mission));
  // The mission grown by the context (a quarter of its 10 m extent) and pad_m (1), no more.
  EXPECT_TRUE(mine.mission.grown(3.5 + 1e-9).contains(plan.frame));
  // The mapped floor around the mission is in the frame.
  EXPECT_LE(plan.frame.min.z(), -1.0 + 1e-9);
  EXPECT_FALSE(plan.crop.empty());
  EXPECT_TRUE(plan.crop.contains(plan.frame));
  ASSERT_EQ(plan.views.size(), 3U);
  EXPECT_EQ(plan.views[0].slot, "side");
  EXPECT_EQ(plan.views[1].slot, "top");
  EXPECT_EQ(plan.views[2].slot, "oblique");
  EXPECT_EQ(plan.map.slot, "map");
  // A mission over the whole world needs no crop.
  const Mine room_mine = [] {
    Mine m;
    m.world = box({0, 0, 0}, {20, 10, 8});
    m.mission = box({1, 1, 1}, {19, 9, 7});
    return m;
  }();
  const ViewPlan whole = planViews(room_mine.world, room_mine.mission, room_mine.world);
  EXPECT_TRUE(whole.crop.empty());
  EXPECT_TRUE(room_mine.world.grown(1.0 + 1e-9).contains(whole.frame));
}

TEST(RenderPlanViews, BadInputNamesTheField) {
  const Box w = box({0, 0, 0}, {10, 10, 10});
  EXPECT_EQ(expectInputError([] { (void)planViews(Box{}, Box{}, Box{}); }).field(), "world");
  Box nan_box = w;
  nan_box.max.x() = std::nan("");
  EXPECT_EQ(expectInputError([&] { (void)planViews(w, nan_box, Box{}); }).field(), "mission");
  auto fieldOf = [&](auto change) {
    ViewPlanOptions o;
    change(o);
    return expectInputError([&] { (void)planViews(w, Box{}, Box{}, o); }).field();
  };
  EXPECT_EQ(fieldOf([](ViewPlanOptions& o) { o.aspect = 0.0; }), "aspect");
  EXPECT_EQ(fieldOf([](ViewPlanOptions& o) { o.context_m = -1.0; }), "context_m");
  EXPECT_EQ(fieldOf([](ViewPlanOptions& o) { o.context_fraction = 0.0; }), "context_fraction");
  EXPECT_EQ(fieldOf([](ViewPlanOptions& o) { o.pad_m = std::nan(""); }), "pad_m");
  EXPECT_EQ(fieldOf([](ViewPlanOptions& o) { o.shape_ratio = 1.0; }), "shape_ratio");
  EXPECT_EQ(fieldOf([](ViewPlanOptions& o) { o.raised_side_elevation_deg = 90.0; }),
            "raised_side_elevation_deg");
  EXPECT_EQ(fieldOf([](ViewPlanOptions& o) { o.map_cut_fraction = 0.0; }), "map_cut_fraction");
}

TEST(RenderPlanViews, FlatMineViewsAreNotStripsAndFrameTheMission) {
  Mine mine = flatMine();
  ViewPlanOptions o;
  o.aspect = kAspect;
  const ViewPlan plan = planViews(mine.world, mine.mission, mine.map.bounds(), o);
  ASSERT_EQ(plan.shape, WorldShape::kFlat);
  Renderer r(smallOptions());

  // What the whole-mesh framing gave: the level side view is a strip a few pixels high.
  const Image old_side = r.render(mine.scene, CameraPreset::kSide);
  keep(old_side, "flat_whole_mesh_side");
  const Extent old_extent = nonBackground(old_side);
  EXPECT_LT(old_extent.height, kH / 10) << "the level side view of a flat mine is a strip";

  const Scene s = cropped(mine.scene, plan);
  for (const PlannedView& v : plan.views) {
    const Image im = r.render(s, v.camera);
    keep(im, "flat_" + v.slot);
    const Extent e = nonBackground(im);
    EXPECT_GT(e.height, kH * 35 / 100) << v.slot << " (" << v.caption << ") is a strip";
    EXPECT_GT(e.width, kW * 75 / 100) << v.slot;
    EXPECT_GT(e.pixels, kW * kH / 10) << v.slot;
    const Eigen::Vector2d span = projectedSpan(v.camera, mine.mission);
    EXPECT_GT(std::max(span.x(), span.y()), 0.65) << v.slot << ": the mission fills the frame";
    EXPECT_GT(span.x() * span.y(), 0.2) << v.slot;
    EXPECT_GT(markerPixels(im, colors::kHome), 40) << v.slot;
    EXPECT_GT(markerPixels(im, colors::kMissionEnd), 40) << v.slot;
    EXPECT_GT(countNear(im, colors::kRopePath, 0.05F), 100) << v.slot;
  }
  EXPECT_NE(plan.views[0].caption.find("raised"), std::string::npos);
}

TEST(RenderPlanViews, FlatMineMapPanelShowsEveryDrift) {
  Mine mine = flatMine();
  ViewPlanOptions o;
  o.aspect = kAspect;
  const ViewPlan plan = planViews(mine.world, mine.mission, mine.map.bounds(), o);
  Scene s;
  s.voxels.push_back(mine.map);
  ASSERT_TRUE(plan.map_cut_plane.has_value());
  s.cut_plane = plan.map_cut_plane;
  Renderer r(smallOptions());
  const Image im = r.render(s, plan.map.camera);
  keep(im, "flat_map");
  // Each drift's floor, halfway along it and at both ends, shows voxel colour (the ceiling
  // above it is cut away, nothing is clipped by a near-half plane).
  int shown = 0;
  for (const double y : {4.0, 30.0, 56.0}) {
    const double floor_z = y > 50 ? 1.5 : -0.5;
    for (const double x : {10.0, 100.0, 190.0}) {
      Eigen::Vector2d px;
      ASSERT_TRUE(test::project(plan.map.camera, {x, y, floor_z}, kW, kH, px));
      ASSERT_TRUE(px.x() >= 0 && px.x() < kW && px.y() >= 0 && px.y() < kH) << x << " " << y;
      const Color c = pixel(im, static_cast<int>(px.x()), static_cast<int>(px.y()));
      const bool voxel = c.b > c.r && colorDistance(c, colors::kBackground) > 0.1F;
      shown += voxel ? 1 : 0;
      EXPECT_TRUE(voxel) << "drift floor at x " << x << " y " << y;
    }
  }
  EXPECT_EQ(shown, 9);
  // The mapped mine spans the panel's width.
  const Extent now = nonBackground(im);
  EXPECT_GT(now.width, kW * 85 / 100);
  EXPECT_GT(now.pixels, kW * kH / 12);
}

TEST(RenderPlanViews, TallStopeFramesTheMission) {
  Mine mine = tallStope();
  ViewPlanOptions o;
  o.aspect = kAspect;
  const ViewPlan plan = planViews(mine.world, mine.mission, mine.map.bounds(), o);
  EXPECT_EQ(plan.shape, WorldShape::kTall);
  EXPECT_NE(plan.views[0].caption.find("side view"), std::string::npos);
  EXPECT_EQ(plan.views[0].caption.find("raised"), std::string::npos);
  // Looking down the shaft would show a small square: the "top" slot holds the other side view.
  EXPECT_NE(plan.views[1].caption.find("side view"), std::string::npos);
  EXPECT_LT(std::abs(plan.views[1].camera.forward().z()), 1e-9);
  Renderer r(smallOptions());
  const Scene s = cropped(mine.scene, plan);
  for (const PlannedView& v : plan.views) {
    const Image im = r.render(s, v.camera);
    keep(im, "tall_" + v.slot);
    const Eigen::Vector2d span = projectedSpan(v.camera, mine.mission);
    EXPECT_GT(std::max(span.x(), span.y()), 0.6) << v.slot;
    EXPECT_GT(markerPixels(im, colors::kHome), 40) << v.slot;
    EXPECT_GT(markerPixels(im, colors::kMissionEnd), 40) << v.slot;
    EXPECT_GT(nonBackground(im).pixels, kW * kH / 10) << v.slot;
  }
  // The map panel is the whole mapped stope, from the oblique direction with the renderer's cut.
  EXPECT_FALSE(plan.map_cut_plane.has_value());
  const Eigen::Vector2d map_span = projectedSpan(plan.map.camera, mine.map.bounds());
  EXPECT_GT(map_span.y(), 0.8);
}

TEST(RenderPlanViews, TinyMissionInAHugeMeshFillsTheFrameWithVisibleMarkers) {
  Mine mine = tinyMissionInHugeMesh();
  Renderer r(smallOptions());
  // What the whole-mesh framing gave: the mission is a speck and the markers vanish.
  Scene old_scene = mine.scene;
  for (auto& m : old_scene.markers) m.min_radius_px = 0.0F;
  const Camera old_cam = fitCamera(CameraPreset::kOblique, old_scene.bounds(), kAspect);
  const Image old_im = r.render(old_scene, old_cam);
  keep(old_im, "tiny_whole_mesh_oblique");
  const Eigen::Vector2d old_span = projectedSpan(old_cam, mine.mission);
  EXPECT_LT(std::max(old_span.x(), old_span.y()), 0.03);
  EXPECT_EQ(markerPixels(old_im, colors::kHome), 0);

  ViewPlanOptions o;
  o.aspect = kAspect;
  const ViewPlan plan = planViews(mine.world, mine.mission, mine.map.bounds(), o);
  const Scene s = cropped(mine.scene, plan);
  for (const PlannedView& v : plan.views) {
    const Image im = r.render(s, v.camera);
    keep(im, "tiny_" + v.slot);
    const Eigen::Vector2d span = projectedSpan(v.camera, mine.mission);
    EXPECT_GT(std::max(span.x(), span.y()), 0.3) << v.slot;  // whole mesh: under 0.03
    EXPECT_GT(markerPixels(im, colors::kHome), 40) << v.slot;
    EXPECT_GT(markerPixels(im, colors::kMissionEnd), 40) << v.slot;
    EXPECT_GT(countNear(im, colors::kRopePath, 0.05F), 100) << v.slot;
  }
  // Markers keep their pixel size however far the camera: the same marker framed 100 times
  // farther away has about as many pixels.
  Scene far = s;
  far.meshes.clear();
  far.showOnly("home");
  const Camera near_cam = plan.views[2].camera;
  Camera far_cam = near_cam;
  far_cam.eye = near_cam.target + 100.0 * (near_cam.eye - near_cam.target);
  far_cam.far_m = 200.0 * near_cam.far_m;
  far_cam.near_m = 50.0 * near_cam.near_m;
  const int near_px = markerPixels(r.render(far, near_cam), colors::kHome);
  const int far_px = markerPixels(r.render(far, far_cam), colors::kHome);
  EXPECT_GT(far_px, 40);
  EXPECT_LE(far_px, near_px);
}

TEST(RenderPlanViews, FlatMineViewsMatchTheirGoldens) {
  // The raised side view, the top view and the map panel of the drift network; regenerate with
  // ROPE_UPDATE_GOLDEN=1 after an intended change and look at the PNGs.
  Mine mine = flatMine();
  ViewPlanOptions o;
  o.aspect = kAspect;
  const ViewPlan plan = planViews(mine.world, mine.mission, mine.map.bounds(), o);
  Renderer r(smallOptions());
  const Scene s = cropped(mine.scene, plan);
  EXPECT_TRUE(test::compareToGolden(r.render(s, plan.views[0].camera), "flat_mine_side"));
  EXPECT_TRUE(test::compareToGolden(r.render(s, plan.views[1].camera), "flat_mine_top"));
  Scene map;
  map.voxels.push_back(mine.map);
  map.voxels[0].colorByHeight({0.16F, 0.26F, 0.55F}, {0.62F, 0.86F, 1.0F});
  map.polylines = mine.scene.polylines;
  map.markers = mine.scene.markers;
  map.cut_plane = plan.map_cut_plane;
  EXPECT_TRUE(test::compareToGolden(r.render(map, plan.map.camera), "flat_mine_map"));
}

TEST(RenderPlanViews, SameInputGivesTheSamePlanAndBytes) {
  Mine mine = flatMine();
  const ViewPlan a = planViews(mine.world, mine.mission, mine.map.bounds());
  const ViewPlan b = planViews(mine.world, mine.mission, mine.map.bounds());
  ASSERT_EQ(a.views.size(), b.views.size());
  for (std::size_t i = 0; i < a.views.size(); ++i) {
    EXPECT_EQ(a.views[i].camera.eye, b.views[i].camera.eye);
    EXPECT_EQ(a.views[i].caption, b.views[i].caption);
  }
  Renderer r(smallOptions());
  const Scene s = cropped(mine.scene, a);
  EXPECT_EQ(r.render(s, a.views[0].camera), r.render(s, b.views[0].camera));
}

}  // namespace
}  // namespace rope::render
