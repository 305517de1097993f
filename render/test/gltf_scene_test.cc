#include "rope/render/gltf_scene.h"

#include "rope/render/errors.h"
#include "test_scenes.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <string>

namespace rope::render {
namespace {

using test::expectInputError;

std::uint32_t word(const std::vector<std::uint8_t>& b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | static_cast<std::uint32_t>(b[at + 1]) << 8 |
         static_cast<std::uint32_t>(b[at + 2]) << 16 | static_cast<std::uint32_t>(b[at + 3]) << 24;
}

// The GLB's JSON chunk, after checking the header and the chunk layout.
struct Glb {
  nlohmann::json json;
  std::vector<std::uint8_t> bin;
};

Glb parse(const std::vector<std::uint8_t>& b) {
  Glb g;
  EXPECT_GE(b.size(), 20U);
  EXPECT_EQ(word(b, 0), 0x46546C67U);
  EXPECT_EQ(word(b, 4), 2U);
  EXPECT_EQ(word(b, 8), b.size());
  const std::uint32_t json_len = word(b, 12);
  EXPECT_EQ(json_len % 4, 0U);
  EXPECT_EQ(word(b, 16), 0x4E4F534AU);
  g.json = nlohmann::json::parse(std::string(b.begin() + 20, b.begin() + 20 + json_len));
  const std::size_t bin_at = 20 + json_len;
  if (bin_at < b.size()) {
    const std::uint32_t bin_len = word(b, bin_at);
    EXPECT_EQ(word(b, bin_at + 4), 0x004E4942U);
    EXPECT_EQ(bin_at + 8 + bin_len, b.size());
    g.bin.assign(b.begin() + static_cast<std::ptrdiff_t>(bin_at + 8), b.end());
  }
  return g;
}

std::vector<float> floats(const Glb& g, int accessor) {
  const auto& a = g.json["accessors"][accessor];
  const auto& v = g.json["bufferViews"][a["bufferView"].get<int>()];
  const int comps = a["type"] == "VEC3" ? 3 : 1;
  std::vector<float> out(a["count"].get<std::size_t>() * comps);
  std::memcpy(out.data(), g.bin.data() + v["byteOffset"].get<std::size_t>(), out.size() * 4);
  return out;
}

const nlohmann::json& nodeNamed(const Glb& g, const std::string& name) {
  for (const auto& n : g.json["nodes"]) {
    if (n["name"] == name) return n;
  }
  ADD_FAILURE() << "no node " << name;
  static const nlohmann::json none;
  return none;
}

Scene missionScene() {
  Scene s;
  s.meshes.push_back(test::boxRoom());
  s.meshes.back().name = "stope";
  VoxelSet a;
  a.name = "map";
  a.size_m = 0.5;
  // A 2 x 2 x 2 block: its surface is six squares.
  for (int i = 0; i < 8; ++i)
    a.centers.emplace_back(0.25 + 0.5 * (i & 1), 0.25 + 0.5 * ((i >> 1) & 1),
                           0.25 + 0.5 * (i >> 2));
  VoxelSet big = a;
  big.size_m = 1.0;
  big.centers = {{5.5, 5.5, 0.5}};
  s.voxels = {a, big};
  s.lines.push_back(
      {"tree_a", {{{1, 1, 1}, {2, 2, 2}}, {{2, 2, 2}, {3, 1, 1}}}, colors::kTreeA, 2.0F});
  Polyline traj;
  traj.name = "trajectory";
  traj.color = colors::kTrajectory;
  traj.points = {{1, 1, 1}, {2, 1, 1}, {3, 2, 1}};
  s.polylines.push_back(traj);
  MarkerSet home;
  home.name = "home";
  home.points = {{1, 1, 1}};
  home.radius_m = 0.5;
  home.color = colors::kHome;
  s.markers.push_back(home);
  return s;
}

TEST(RenderVoxelSurface, MergesABlockIntoSixSquares) {
  VoxelSet v = missionScene().voxels.front();
  const TriangleMesh m = voxelSurface(v);
  EXPECT_EQ(m.triangles.size(), 12U);
  EXPECT_EQ(m.vertices.size(), 24U);
  // Winding: every face normal points out of the block (centre 0.5, 0.5, 0.5).
  for (const auto& t : m.triangles) {
    const Eigen::Vector3f a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    EXPECT_GT(n.dot((a + b + c) / 3.0F - Eigen::Vector3f(0.5F, 0.5F, 0.5F)), 0.0F);
    EXPECT_NEAR(n.norm(), 1.0F, 1e-5F);  // twice a half of a 1 m square
  }
  Box box;
  for (const auto& p : m.vertices) box.extend(p.cast<double>().eval());
  EXPECT_NEAR(box.min.x(), 0.0, 1e-6);
  EXPECT_NEAR(box.max.z(), 1.0, 1e-6);
}

TEST(RenderVoxelSurface, KeepsAnLShapeClosed) {
  VoxelSet v;
  v.size_m = 1.0;
  v.centers = {{0.5, 0.5, 0.5}, {1.5, 0.5, 0.5}, {0.5, 1.5, 0.5}};
  const TriangleMesh m = voxelSurface(v);
  // Area of the surface: 3 cubes share 2 faces: 18 - 4 = 14 unit squares.
  double area = 0.0;
  for (const auto& t : m.triangles) {
    area += 0.5 *
            (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
  }
  EXPECT_NEAR(area, 14.0, 1e-5);
  // Top and bottom are L-shaped: two rectangles each; the four sides of the L's outline: six
  // rectangles (two long, four short): 10 quads in all.
  EXPECT_EQ(m.triangles.size(), 20U);
}

TEST(RenderGltfScene, NamedNodesMaterialsAndModes) {
  const Scene s = missionScene();
  GltfOptions o;
  o.attributes.push_back({"trajectory", "_TIME", {0.0F, 1.0F, 2.5F}});
  o.scene_extras_json = R"({"flight":"test"})";
  const std::vector<std::uint8_t> bytes = encodeGlb(s, o);
  const Glb g = parse(bytes);
  const auto& j = g.json;
  EXPECT_EQ(j["asset"]["version"], "2.0");
  EXPECT_EQ(j["scenes"][0]["extras"]["flight"], "test");
  std::vector<std::string> names;
  for (const auto& n : j["nodes"]) names.push_back(n["name"]);
  EXPECT_EQ(names, (std::vector<std::string>{"stope", "map", "tree_a", "trajectory", "home"}));
  const auto mode = [&](const std::string& name) {
    return j["meshes"][nodeNamed(g, name)["mesh"].get<int>()]["primitives"][0]["mode"].get<int>();
  };
  EXPECT_EQ(mode("stope"), 4);
  EXPECT_EQ(mode("map"), 4);
  EXPECT_EQ(mode("tree_a"), 1);
  EXPECT_EQ(mode("trajectory"), 3);
  EXPECT_EQ(mode("home"), 4);
  // Both voxel sets in one primitive: 6 squares of the block + 6 of the big cube.
  const auto& map_prim = j["meshes"][nodeNamed(g, "map")["mesh"].get<int>()]["primitives"][0];
  EXPECT_EQ(j["accessors"][map_prim["indices"].get<int>()]["count"], 12 * 2 * 3);
  // Colours: the palette in extras, its linear value in baseColorFactor.
  const auto& traj_prim =
      j["meshes"][nodeNamed(g, "trajectory")["mesh"].get<int>()]["primitives"][0];
  const auto& mat = j["materials"][traj_prim["material"].get<int>()];
  EXPECT_EQ(mat["name"], "trajectory");
  EXPECT_NEAR(mat["extras"]["srgb"][2].get<double>(), colors::kTrajectory.b, 1e-6);
  EXPECT_NEAR(mat["pbrMetallicRoughness"]["baseColorFactor"][2].get<double>(),
              std::pow((colors::kTrajectory.b + 0.055) / 1.055, 2.4), 1e-5);
  EXPECT_TRUE(mat["extensions"].contains("KHR_materials_unlit"));
  // The positions, relative to the node's translation, and the time attribute.
  const auto& node = nodeNamed(g, "trajectory");
  const Eigen::Vector3d origin(node["translation"][0].get<double>(),
                               node["translation"][1].get<double>(),
                               node["translation"][2].get<double>());
  const std::vector<float> p = floats(g, traj_prim["attributes"]["POSITION"].get<int>());
  ASSERT_EQ(p.size(), 9U);
  EXPECT_NEAR(p[6] + origin.x(), 3.0, 1e-6);
  EXPECT_NEAR(p[7] + origin.y(), 2.0, 1e-6);
  const std::vector<float> t = floats(g, traj_prim["attributes"]["_TIME"].get<int>());
  EXPECT_EQ(t, (std::vector<float>{0.0F, 1.0F, 2.5F}));
  // POSITION accessors carry their bounds.
  const auto& pa = j["accessors"][traj_prim["attributes"]["POSITION"].get<int>()];
  EXPECT_NEAR(pa["max"][0].get<double>() + origin.x(), 3.0, 1e-6);
  // Every buffer view lies in the BIN chunk and starts 4-aligned.
  for (const auto& v : j["bufferViews"]) {
    EXPECT_EQ(v["byteOffset"].get<std::size_t>() % 4, 0U);
    EXPECT_LE(v["byteOffset"].get<std::size_t>() + v["byteLength"].get<std::size_t>(),
              g.bin.size());
  }
  // Same scene, same bytes.
  EXPECT_EQ(encodeGlb(s, o), bytes);
}

TEST(RenderGltfScene, RejectsBadAttributes) {
  const Scene s = missionScene();
  GltfOptions o;
  o.attributes.push_back({"nope", "_TIME", {0.0F}});
  EXPECT_EQ(expectInputError([&] { (void)encodeGlb(s, o); }).field(), "attributes.layer");
  o.attributes = {{"trajectory", "TIME", {0.0F, 1.0F, 2.0F}}};
  EXPECT_EQ(expectInputError([&] { (void)encodeGlb(s, o); }).field(), "attributes.semantic");
  o.attributes = {{"trajectory", "_TIME", {0.0F}}};
  EXPECT_EQ(expectInputError([&] { (void)encodeGlb(s, o); }).field(), "attributes.values");
  o.attributes.clear();
  o.marker_subdivisions = 9;
  EXPECT_EQ(expectInputError([&] { (void)encodeGlb(s, o); }).field(), "marker_subdivisions");
}

TEST(RenderGltfScene, AnEmptySceneIsAValidGlb) {
  const Glb g = parse(encodeGlb(Scene{}));
  EXPECT_EQ(g.json["asset"]["version"], "2.0");
  EXPECT_TRUE(g.json["nodes"].empty());
  EXPECT_TRUE(g.bin.empty());
}

}  // namespace
}  // namespace rope::render
