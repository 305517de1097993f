// rope_mesh inspect's up-axis hint, the file's own tag and the suggestion that repeats the flags:
// rope's stopes (closed and roofless, as they face and inside out) turned to each of the six axes,
// COLLADA files tagged Z_UP and Y_UP, and the DARPA SubT tiles of ../shared/meshes when present.
#include "rope/sim/mesh/mesh.h"
#include "rope/sim/scenario/mesh_defects.h"
#include "rope/sim/mesh/mesh_inspection.h"
#include "rope/sim/mesh/mesh_options.h"

#include "rope/sim/testing/mesh_shapes.h"
#include "rope/sim/core/cli.h"
#include "rope/sim/testing/run_and_read.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <utility>

namespace rope::sim {
namespace {

using test::run;
using test::slurp;

using Eigen::Vector3d;

const std::string kBin = std::string(ROPE_BINARY_DIR) + "/bin/";
const std::string kSubtTiles = std::string(ROPE_SOURCE_DIR) + "/../shared/meshes/subt-tiles/";

const UpAxis kAxes[] = {UpAxis::kX,      UpAxis::kY,      UpAxis::kZ,
                        UpAxis::kMinusX, UpAxis::kMinusY, UpAxis::kMinusZ};

const TriangleMesh& stope(const std::string& name) {
  static std::map<std::string, TriangleMesh> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    it = cache.emplace(name, loadMesh(std::string(ROPE_SOURCE_DIR) + "/meshes/" + name + ".ply"))
             .first;
  }
  return it->second;
}

// The mesh turned so that `up` is its up axis: mesh_options.up_axis = up turns it back.
TriangleMesh turnedTo(const TriangleMesh& zUp, UpAxis up) {
  TriangleMesh m = zUp;
  const Eigen::Matrix3f r = upAxisRotation(up).transpose().cast<float>();
  for (auto& v : m.vertices) v = r * v;
  return m;
}

// env1, env2, env3, closed and roofless, facing the free space and inside out, turned to each
// axis: the hint names the axis that undoes the turn, and whether the mesh faces the rock.
TEST(MeshUpAxis, StopesTurnedToEveryAxisAreCalledRight) {
  for (const char* env : {"env1", "env2", "env3"}) {
    const TriangleMesh& closed = stope(env);
    const TriangleMesh roofless = makeDefect(closed, DefectKind::kRoofless, 1).mesh;
    for (const auto& [variant, source] :
         {std::pair<std::string, const TriangleMesh*>{"closed", &closed},
          {"roofless", &roofless}}) {
      for (const bool inside_out : {false, true}) {
        const TriangleMesh base = inside_out ? test::flipped(*source) : *source;
        for (const UpAxis up : kAxes) {
          const std::string what = std::string(env) + " " + variant +
                                   (inside_out ? " inside out" : "") + " turned to " + toString(up);
          const MeshInspection r = inspectMesh(turnedTo(base, up), "turned.ply");
          const UpAxisHint& h = r.up_axis_hint;
          ASSERT_TRUE(h.axis.has_value()) << what << ": " << h.reason;
          EXPECT_EQ(*h.axis, up) << what << ": " << h.reason;
          EXPECT_EQ(h.inside_out, inside_out) << what << ": " << h.reason;
          EXPECT_GE(h.confidence, 0.5) << what;
          // The suggestion undoes the turn and the winding.
          EXPECT_EQ(r.suggested.up_axis, up) << what;
          EXPECT_EQ(r.up_axis_disagrees, up != UpAxis::kZ) << what;
          // (An open mesh whose signed volume cannot tell may get flip_winding: auto, which
          // orients it by the scenario's points; a mesh that faces the free space is never
          // reversed outright.)
          if (inside_out) {
            EXPECT_NE(r.suggested.flip_winding, FlipWinding::kFalse) << what;
          } else {
            EXPECT_NE(r.suggested.flip_winding, FlipWinding::kTrue) << what;
            if (r.closed) {
              EXPECT_EQ(r.suggested.flip_winding, FlipWinding::kFalse) << what;
            }
          }
          // Per-axis evidence is reported: the floors of the recommended axis face it.
          const UpAxisEvidence& e = h.axes[static_cast<std::size_t>(up)];
          EXPECT_EQ(e.axis, up);
          EXPECT_GT(e.sign, 0.0) << what;
          EXPECT_GT(e.score, h.axes[static_cast<std::size_t>((static_cast<int>(up) + 3) % 6)].score)
              << what;
        }
      }
    }
  }
}

// A closed box room is the same upside down: the vertical is told (flat), the sign is not, and
// nothing is suggested for the up axis.
TEST(MeshUpAxis, ASymmetricBoxSaysItCannotTellTheSign) {
  const TriangleMesh side = test::gridBoxRoom(Vector3d(0, 0, 0), Vector3d(20, 4, 10), 2);
  const MeshInspection r = inspectMesh(side, "mine.stl");
  EXPECT_FALSE(r.up_axis_hint.axis.has_value()) << r.up_axis_hint.reason;
  ASSERT_TRUE(r.up_axis_hint.vertical.has_value());
  EXPECT_EQ(*r.up_axis_hint.vertical, 1);
  EXPECT_NE(r.up_axis_hint.reason.find("cannot be told"), std::string::npos)
      << r.up_axis_hint.reason;
  EXPECT_EQ(r.suggested.up_axis, UpAxis::kZ);
  bool said = false;
  for (const auto& f : r.findings) said = said || f.find("up_axis: y or -y") != std::string::npos;
  EXPECT_TRUE(said);
}

// A roofless room (floor and walls, open at the top) as COLLADA text, `up` its up axis in the
// file's coordinates ('y' or 'z'), tagged `tag` (empty: no <up_axis>).
void writeRooflessDae(const std::string& path, char up, const std::string& tag) {
  const TriangleMesh room = test::gridBoxRoom(Vector3d(0, 0, 0), Vector3d(20, 12, 4), 4, 32u);
  std::ostringstream pos, idx;
  for (const auto& v : room.vertices) {
    // The room is Z up; for a Y-up file, (x, y, z) -> (x, z, -y) puts its floor's normal on +y.
    if (up == 'y') {
      pos << v.x() << ' ' << v.z() << ' ' << -v.y() << ' ';
    } else {
      pos << v.x() << ' ' << v.y() << ' ' << v.z() << ' ';
    }
  }
  for (const auto& t : room.triangles) idx << t[0] << ' ' << t[1] << ' ' << t[2] << ' ';
  std::ofstream out(path);
  out << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
      << "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
      << "  <asset>\n    <unit name=\"meter\" meter=\"1\"/>\n"
      << (tag.empty() ? "" : "    <up_axis>" + tag + "</up_axis>\n") << "  </asset>\n"
      << "  <library_geometries><geometry id=\"g\" name=\"g\"><mesh>\n"
      << "    <source id=\"p\"><float_array id=\"pa\" count=\"" << 3 * room.vertices.size() << "\">"
      << pos.str() << "</float_array>\n"
      << "      <technique_common><accessor source=\"#pa\" count=\"" << room.vertices.size()
      << "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
      << "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
      << "    <vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>\n"
      << "    <triangles count=\"" << room.triangles.size() << "\"><input semantic=\"VERTEX\" "
      << "source=\"#v\" offset=\"0\"/><p>" << idx.str() << "</p></triangles>\n"
      << "  </mesh></geometry></library_geometries>\n"
      << "  <library_visual_scenes><visual_scene id=\"s\"><node id=\"n\"><instance_geometry "
      << "url=\"#g\"/></node></visual_scene></library_visual_scenes>\n"
      << "  <scene><instance_visual_scene url=\"#s\"/></scene>\n</COLLADA>\n";
}

bool anyFinding(const MeshInspection& r, const std::string& text) {
  for (const auto& f : r.findings) {
    if (f.find(text) != std::string::npos) return true;
  }
  return false;
}

// The file's tag is what the file says; the hint is what the data says after loadMesh.
TEST(MeshUpAxis, ColladaTagIsReportedAsTheFileWritesIt) {
  // Tagged Z_UP and Z up: loadMesh keeps it, nothing to fix.
  writeRooflessDae("roofless_zup_right.dae", 'z', "Z_UP");
  MeshInspection r = inspectMesh(loadMesh("roofless_zup_right.dae"), "roofless_zup_right.dae");
  EXPECT_EQ(r.file_tag.format, "COLLADA");
  EXPECT_EQ(r.file_tag.up_axis, "Z_UP");
  ASSERT_TRUE(r.file_tag.unit_m.has_value());
  EXPECT_DOUBLE_EQ(*r.file_tag.unit_m, 1.0);
  EXPECT_EQ(r.file_tag.unit_name, "meter");
  ASSERT_TRUE(r.up_axis_hint.axis.has_value()) << r.up_axis_hint.reason;
  EXPECT_EQ(*r.up_axis_hint.axis, UpAxis::kZ);
  EXPECT_EQ(r.suggested.up_axis, UpAxis::kZ);

  // The user's case: tagged Z_UP, but the data is Y up (its floor faces +y after loading). The
  // tag is reported as Z_UP, and up_axis: y (not -y, which turns it upside down) is suggested.
  writeRooflessDae("roofless_zup_wrong.dae", 'y', "Z_UP");
  r = inspectMesh(loadMesh("roofless_zup_wrong.dae"), "roofless_zup_wrong.dae");
  EXPECT_EQ(r.file_tag.up_axis, "Z_UP");
  ASSERT_TRUE(r.up_axis_hint.axis.has_value()) << r.up_axis_hint.reason;
  EXPECT_EQ(*r.up_axis_hint.axis, UpAxis::kY);
  EXPECT_EQ(r.suggested.up_axis, UpAxis::kY);
  EXPECT_TRUE(anyFinding(r, "<up_axis>Z_UP</up_axis>"));
  EXPECT_FALSE(anyFinding(r, "Y_UP"));
  // With the suggestion applied the floor is at the bottom, facing +z.
  MeshOptions o;
  o.up_axis = r.suggested.up_axis;
  const TriangleMesh fixed = applyMeshOptions(loadMesh("roofless_zup_wrong.dae"), o);
  r = inspectMesh(fixed);
  ASSERT_TRUE(r.up_axis_hint.axis.has_value());
  EXPECT_EQ(*r.up_axis_hint.axis, UpAxis::kZ);
  EXPECT_NEAR(r.up_axis_hint.axes[2].up_facing_height, 0.0, 1e-5);  // the floor, at the bottom

  // Tagged Y_UP and Y up: loadMesh turns it Z up; the tag is Y_UP.
  writeRooflessDae("roofless_yup.dae", 'y', "Y_UP");
  r = inspectMesh(loadMesh("roofless_yup.dae"), "roofless_yup.dae");
  EXPECT_EQ(r.file_tag.up_axis, "Y_UP");
  ASSERT_TRUE(r.up_axis_hint.axis.has_value());
  EXPECT_EQ(*r.up_axis_hint.axis, UpAxis::kZ);

  // No tag: said so (COLLADA's default is Y_UP, which loadMesh follows).
  writeRooflessDae("roofless_untagged.dae", 'y', "");
  r = inspectMesh(loadMesh("roofless_untagged.dae"), "roofless_untagged.dae");
  EXPECT_TRUE(r.file_tag.can_tag);
  EXPECT_TRUE(r.file_tag.up_axis.empty());
  // OBJ, PLY and STL carry no tag.
  EXPECT_FALSE(readMeshFileTag("mine.obj").can_tag);
  EXPECT_EQ(readMeshFileTag("mine.ply").format, "PLY");
  EXPECT_TRUE(readMeshFileTag("mine.ply").up_axis.empty());
}

// The suggested block repeats every mesh-option and region flag inspect was run with, merged
// with what it recommends.
TEST(MeshUpAxis, SuggestionRepeatsTheGivenFlags) {
  // env1 turned to y and written as PLY: inspect with --up-axis -y (wrong sign), a scale, region
  // flags and a component filter.
  savePly(turnedTo(stope("env1"), UpAxis::kY), "env1_y.ply");
  ASSERT_EQ(run(kBin + "rope_mesh inspect env1_y.ply --json --up-axis y --mesh-scale 1 "
                       "--floor-z -0.5 --ceiling-z 17 --min-component-triangles 5 "
                       "> given.json 2> given.err"),
            kExitOk)
      << slurp("given.err");
  nlohmann::json j = nlohmann::json::parse(slurp("given.json"));
  EXPECT_EQ(j["up_axis_hint"]["axis"], "z") << j["up_axis_hint"].dump();
  EXPECT_EQ(j["suggested"]["mesh_options"]["up_axis"], "y");
  EXPECT_EQ(j["suggested"]["mesh_options"]["min_component_triangles"], 5);
  const std::string yaml = j["suggested_yaml"].get<std::string>();
  EXPECT_NE(yaml.find("up_axis: y"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("min_component_triangles: 5"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("floor_z: -0.50"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("ceiling_z: 17.00"), std::string::npos) << yaml;
  const std::string flags = j["suggested_flags"].get<std::string>();
  EXPECT_NE(flags.find("--up-axis y"), std::string::npos) << flags;
  EXPECT_NE(flags.find("--floor-z -0.50"), std::string::npos) << flags;
  EXPECT_NE(flags.find("--ceiling-z 17.00"), std::string::npos) << flags;
  EXPECT_NE(flags.find("--min-component-triangles 5"), std::string::npos) << flags;

  // The wrong sign given: the hint (on the turned mesh) says -z, composed with the given -y
  // into the file's y.
  ASSERT_EQ(run(kBin + "rope_mesh inspect env1_y.ply --json --up-axis -y --mesh-scale 2 "
                       "--region-min -1,-1,-1 --region-max 100,40,40 > wrong.json 2> wrong.err"),
            kExitOk)
      << slurp("wrong.err");
  j = nlohmann::json::parse(slurp("wrong.json"));
  EXPECT_EQ(j["up_axis_hint"]["axis"], "-z") << j["up_axis_hint"].dump();
  EXPECT_EQ(j["suggested"]["mesh_options"]["up_axis"], "y");
  EXPECT_EQ(j["suggested"]["mesh_options"]["scale"], 2.0);
  const std::string y2 = j["suggested_yaml"].get<std::string>();
  EXPECT_NE(y2.find("scale: 2"), std::string::npos) << y2;
  EXPECT_NE(y2.find("region:"), std::string::npos) << y2;
  // The given box, turned 180 deg about x with the up axis: z from -40 to 1, y from -40 to 1.
  EXPECT_NE(y2.find("min: [-1.0, -40.0, -40.0]"), std::string::npos) << y2;
  EXPECT_NE(y2.find("max: [100.0, 1.0, 1.0]"), std::string::npos) << y2;

  // A mesh with nothing to fix still repeats the flags given.
  savePly(stope("env3"), "env3_given.ply");
  ASSERT_EQ(run(kBin + "rope_mesh inspect env3_given.ply --json --floor-z 0.1 --encloses "
                       "free_space --mesh-scale 1.5 > env3.json 2> env3.err"),
            kExitOk)
      << slurp("env3.err");
  j = nlohmann::json::parse(slurp("env3.json"));
  const std::string y3 = j["suggested_yaml"].get<std::string>();
  EXPECT_NE(y3.find("scale: 1.5"), std::string::npos) << y3;
  EXPECT_NE(y3.find("floor_z: 0.10"), std::string::npos) << y3;
  EXPECT_EQ(y3.find("up_axis"), std::string::npos) << y3;

  // The text output shows the per-axis evidence and the file's tag.
  ASSERT_EQ(run(kBin + "rope_mesh inspect env1_y.ply > text.txt 2> text.err"), kExitOk);
  const std::string text = slurp("text.txt");
  EXPECT_NE(text.find("file_tag: none (PLY has no up-axis tag)"), std::string::npos) << text;
  EXPECT_NE(text.find("up_axis_hint: y (confidence"), std::string::npos) << text;
  EXPECT_NE(text.find("as flags: --up-axis y"), std::string::npos) << text;
}

// The DARPA SubT tiles (../shared/meshes/subt-tiles, read in place): the OBJ tiles are Y up with
// nothing in the file to say so, the COLLADA tile says Z_UP and is.
TEST(MeshUpAxis, SubtTilesAreCalledRight) {
  if (!std::filesystem::is_directory(kSubtTiles)) {
    GTEST_SKIP() << "skipped: ../shared/meshes not present";
  }
  for (const auto& [tile, up] : {std::pair<const char*, UpAxis>{"3way.obj", UpAxis::kY},
                                 {"cavecap.obj", UpAxis::kY},
                                 {"caveelevation.obj", UpAxis::kY},
                                 {"cavestraight02.obj", UpAxis::kY},
                                 {"cavecorner02.dae", UpAxis::kZ}}) {
    const std::string file = kSubtTiles + tile;
    const MeshInspection r = inspectMesh(loadMesh(file), file);
    const UpAxisHint& h = r.up_axis_hint;
    ASSERT_TRUE(h.axis.has_value()) << tile << ": " << h.reason;
    EXPECT_EQ(*h.axis, up) << tile << ": " << h.reason;
    EXPECT_EQ(r.suggested.up_axis, up) << tile;
    if (std::string(tile).ends_with(".dae")) {
      EXPECT_EQ(r.file_tag.up_axis, "Z_UP") << tile;
    } else {
      EXPECT_FALSE(r.file_tag.can_tag) << tile;
    }
  }
}

}  // namespace
}  // namespace rope::sim
