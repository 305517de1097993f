// inspectMesh on generated meshes, and `rope_mesh inspect --json` on one written to disk.
#include "rope/sim/mesh/mesh_inspection.h"

#include "rope/sim/testing/mesh_shapes.h"
#include "rope/sim/core/cli.h"
#include "rope/sim/testing/run_and_read.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <sys/wait.h>

namespace rope::sim {
namespace {

using test::run;
using test::slurp;

using Eigen::Vector3d;

const std::string kBin = std::string(ROPE_BINARY_DIR) + "/bin/";

// An inside-out 20 x 10 x 4 room (a flat mine, Z up) with a stray 1 m cube of 12 triangles.
TriangleMesh insideOutRoomWithStray() {
  TriangleMesh m = test::flipped(test::gridBoxRoom(Vector3d(0, 0, 0), Vector3d(20, 10, 4), 4));
  const TriangleMesh cube = test::gridBoxRoom(Vector3d(30, 0, 0), Vector3d(31, 1, 1), 1);
  const int base = static_cast<int>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), cube.vertices.begin(), cube.vertices.end());
  for (const auto& t : cube.triangles) m.triangles.push_back(t + Eigen::Vector3i::Constant(base));
  return m;
}

TEST(MeshInspection, ClosedGoodRoomHasNoFindings) {
  const TriangleMesh room = test::gridBoxRoom(Vector3d(0, 0, 0), Vector3d(20, 10, 15), 2);
  const MeshInspection r = inspectMesh(room);
  EXPECT_EQ(r.triangles, 6u * 8u);
  EXPECT_EQ(r.vertices, 6u * 9u);
  EXPECT_EQ(r.welded_vertices, 6u * 9u - 8u * 2u - 12u * 1u);  // shared corners and edge points
  EXPECT_TRUE(r.closed);
  ASSERT_EQ(r.components.size(), 1u);
  EXPECT_NEAR(r.components[0].area_m2, 2 * (200 + 300 + 150), 1e-6);
  EXPECT_NEAR(r.signed_volume_m3, 3000.0, 1e-3);
  EXPECT_NEAR(r.signed_volume_corner_m3, 3000.0, 1e-3);
  EXPECT_EQ(r.orientation, MeshOrientation::kFacesFreeSpace);
  EXPECT_FALSE(r.thinnest_axis.has_value());  // not flat
  EXPECT_TRUE(r.findings.empty());
  EXPECT_TRUE(suggestedYaml(r).empty());
}

// A mine drawn in centimetres or millimetres, with nothing in the file to say so: its passages are
// hundreds or thousands of units wide, and inspect suggests the scale (and scales its region).
TEST(MeshInspection, PassagesHundredsOfUnitsWideSuggestAScale) {
  const TriangleMesh room = test::gridBoxRoom(Vector3d(0, 0, 0), Vector3d(20, 6, 4), 4, 32u);
  const MeshInspection metres = inspectMesh(room);
  ASSERT_TRUE(metres.passage_width.has_value());
  EXPECT_GE(*metres.passage_width, 4.0 - 1e-6);
  EXPECT_LE(*metres.passage_width, 20.0 + 1e-6);
  EXPECT_EQ(metres.suggested.scale, 1.0);
  for (const auto& [factor, scale] : {std::pair{100.0, 0.01}, std::pair{1000.0, 0.001}}) {
    TriangleMesh big = room;
    for (auto& v : big.vertices) v *= static_cast<float>(factor);
    const MeshInspection r = inspectMesh(big);
    ASSERT_TRUE(r.passage_width.has_value());
    EXPECT_NEAR(*r.passage_width, *metres.passage_width * factor, 1e-3 * factor);
    EXPECT_EQ(r.suggested.scale, scale) << factor;
    // The suggested region (the mesh is open) is in metres again.
    ASSERT_TRUE(r.suggest_region);
    EXPECT_NEAR(r.suggested_region.max().x(), 20.0, 0.2) << factor;
    EXPECT_NE(suggestedFlags(r).find("--mesh-scale"), std::string::npos);
  }
  // Given a scale, inspect does not suggest another.
  InspectionGiven given;
  given.options.scale = 0.01;
  TriangleMesh scaled = room;  // as applyMeshOptions returns it: already in metres
  EXPECT_EQ(inspectMesh(scaled, {}, given).suggested.scale, 0.01);
}

TEST(MeshInspection, FindsInsideOutStrayComponentsAndAWrongUpAxis) {
  MeshInspection r = inspectMesh(insideOutRoomWithStray(), "room.ply");
  ASSERT_EQ(r.components.size(), 2u);
  EXPECT_EQ(r.components[0].triangles, 192u);
  EXPECT_EQ(r.components[1].triangles, 12u);
  EXPECT_TRUE(
      r.components[1].bounds.isApprox(Eigen::AlignedBox3d(Vector3d(30, 0, 0), Vector3d(31, 1, 1))));
  EXPECT_EQ(r.orientation, MeshOrientation::kFacesRock);
  EXPECT_EQ(r.stray_components, 1u);
  EXPECT_EQ(r.suggested.flip_winding, FlipWinding::kTrue);
  EXPECT_EQ(r.suggested.min_component_triangles, 13u);
  EXPECT_EQ(r.thinnest_axis, 'z');
  EXPECT_FALSE(r.up_axis_disagrees);
  const std::string yaml = suggestedYaml(r);
  EXPECT_NE(yaml.find("flip_winding: true"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("min_component_triangles: 13"), std::string::npos) << yaml;

  // Stood on its side (the thin axis now y): a closed box is the same either way up, so the
  // vertical is named and the sign left open (mesh_up_axis_test.cc has meshes that tell it).
  TriangleMesh side = test::gridBoxRoom(Vector3d(0, 0, 0), Vector3d(20, 4, 10), 2);
  r = inspectMesh(side, "mine.stl");
  EXPECT_TRUE(r.up_axis_disagrees);
  EXPECT_EQ(r.suggested.up_axis, UpAxis::kZ);
  ASSERT_TRUE(r.up_axis_hint.vertical.has_value());
  EXPECT_EQ(*r.up_axis_hint.vertical, 1);
  EXPECT_FALSE(r.up_axis_hint.axis.has_value());
}

TEST(MeshInspection, AnOpenMeshGetsARegionAndAutoWinding) {
  const TriangleMesh t = test::tube(2.0, 30.0, 16, 10);
  const MeshInspection r = inspectMesh(t);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.topology.boundary_edges, 32u);
  EXPECT_TRUE(r.suggest_region);
  // The bounds rounded inwards, 5 to 15 cm inside, so that the open ends lie outside the region.
  EXPECT_TRUE(r.bounds.contains(r.suggested_region));
  EXPECT_TRUE(r.suggested_region.contains(Eigen::AlignedBox3d(
      r.bounds.min() + Vector3d::Constant(0.151), r.bounds.max() - Vector3d::Constant(0.151))));
  EXPECT_GT(r.suggested_region.min().x(), r.bounds.min().x() + 0.049);
  EXPECT_LT(r.suggested_region.max().x(), r.bounds.max().x() - 0.049);
  // A straight tube's area vectors sum to zero, so its signed volume (pi r^2 L) does not depend
  // on the reference point: the orientation is told although the ends are open.
  EXPECT_EQ(r.orientation, MeshOrientation::kFacesFreeSpace);
  EXPECT_NEAR(r.signed_volume_m3, r.signed_volume_corner_m3, 1e-2 * r.signed_volume_m3);
  EXPECT_EQ(r.suggested.flip_winding, FlipWinding::kFalse);
  EXPECT_NE(suggestedYaml(r).find("region:"), std::string::npos);

  // A floor alone encloses nothing: the orientation is left to flip_winding: auto.
  const TriangleMesh floor = test::gridBoxRoom(Vector3d(0, 0, 0), Vector3d(10, 10, 3), 2, 47u);
  const MeshInspection f = inspectMesh(floor);
  EXPECT_EQ(f.orientation, MeshOrientation::kUndetermined);
  EXPECT_EQ(f.suggested.flip_winding, FlipWinding::kAuto);
}

TEST(MeshInspection, RopeMeshInspectJson) {
  savePly(insideOutRoomWithStray(), "stray_room.ply");
  ASSERT_EQ(run(kBin + "rope_mesh inspect stray_room.ply --json --point 10,5,2 --point 40,5,2 "
                       "> inspect.json 2> inspect.err"),
            kExitOk)
      << slurp("inspect.err");
  const nlohmann::json j = nlohmann::json::parse(slurp("inspect.json"));
  EXPECT_EQ(j["triangles"], 204);
  EXPECT_EQ(j["component_count"], 2);
  EXPECT_EQ(j["components"][1]["triangles"], 12);
  EXPECT_EQ(j["closed"], true);  // two closed, consistently wound components
  EXPECT_EQ(j["orientation"], "faces-rock");
  EXPECT_EQ(j["inside_out"], true);
  EXPECT_EQ(j["thinnest_axis"], "z");
  EXPECT_EQ(j["suggested"]["mesh_options"]["flip_winding"], "true");
  EXPECT_EQ(j["suggested"]["mesh_options"]["min_component_triangles"], 13);
  EXPECT_NEAR(j["extents_m"][0].get<double>(), 31.0, 1e-6);
  ASSERT_EQ(j["points"].size(), 2u);
  EXPECT_NEAR(j["points"][0]["winding_number"].get<double>(), -1.0, 1e-2);
  EXPECT_EQ(j["points"][0]["free"], true);  // |w| > 1/2 whatever the winding
  EXPECT_EQ(j["points"][1]["free"], false);

  // With the suggested options applied, nothing is left to fix.
  ASSERT_EQ(run(kBin + "rope_mesh inspect stray_room.ply --json --flip-winding true "
                       "--min-component-triangles 13 > fixed.json 2> fixed.err"),
            kExitOk)
      << slurp("fixed.err");
  const nlohmann::json f = nlohmann::json::parse(slurp("fixed.json"));
  EXPECT_EQ(f["orientation"], "faces-free-space");
  EXPECT_EQ(f["component_count"], 1);
  EXPECT_EQ(f["closed"], true);
  EXPECT_TRUE(f["findings"].empty()) << f["findings"].dump();
  EXPECT_EQ(f["options_applied"]["dropped_triangles"], 12);

  // Bad input: a missing file and a bad flag value are bad input (3), no subcommand is usage (2).
  EXPECT_EQ(run(kBin + "rope_mesh inspect missing.ply > /dev/null 2> missing.err"), kExitBadInput);
  EXPECT_NE(slurp("missing.err").find("missing.ply"), std::string::npos);
  EXPECT_EQ(run(kBin + "rope_mesh inspect stray_room.ply --up-axis w > /dev/null 2> axis.err"),
            kExitBadInput);
  EXPECT_NE(slurp("axis.err").find("--up-axis"), std::string::npos);
  EXPECT_EQ(run(kBin + "rope_mesh > /dev/null 2>&1"), kExitUsage);
  EXPECT_EQ(run(kBin + "rope_mesh inspect --help > help.txt 2>&1"), kExitOk);
  EXPECT_NE(slurp("help.txt").find("--json"), std::string::npos);
}

}  // namespace
}  // namespace rope::sim
