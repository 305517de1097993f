// loadMesh is as lenient as the viewers about what is not geometry (names of cameras and lights,
// instancing, missing material files, polygons) and as strict as before about damaged geometry.
// Every fixture is written here, into a temporary folder.
#include "rope/sim/mesh/mesh.h"

#include "rope/sim/core/cli.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/testing/run_and_read.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace rope::sim {
namespace {

using test::run;
using test::slurp;

namespace fs = std::filesystem;

// A folder of this test's own, emptied first.
std::string folder(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("mesh_import_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string write(const std::string& dir, const std::string& name, const std::string& bytes) {
  const std::string p = (fs::path(dir) / name).string();
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

// A COLLADA 1.4.1 document, Z up, with the given <unit>, libraries and visual-scene nodes.
std::string collada(const std::string& libraries, const std::string& nodes,
                    const std::string& unit = R"(<unit meter="1" name="meter"/>)") {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>)" +
         unit + R"(<up_axis>Z_UP</up_axis></asset>
)" + libraries +
         R"(
  <library_visual_scenes><visual_scene id="Scene" name="Scene">
)" + nodes +
         R"(
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#Scene"/></scene>
</COLLADA>
)";
}

// One <geometry> with the given positions (x y z ...) and one <triangles> per entry of `groups`
// (material symbol, vertex indices).
std::string geometry(const std::string& id, const std::string& name, const std::string& positions,
                     int vertices, const std::vector<std::pair<std::string, std::string>>& groups) {
  std::string g = R"(<geometry id=")" + id + R"(" name=")" + name + R"("><mesh>
  <source id=")" + id +
                  R"(-pos"><float_array id=")" + id + R"(-pos-array" count=")" +
                  std::to_string(3 * vertices) + R"(">)" + positions + R"(</float_array>
    <technique_common><accessor source="#)" +
                  id + R"(-pos-array" count=")" + std::to_string(vertices) + R"(" stride="3">
      <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
    </accessor></technique_common></source>
  <vertices id=")" +
                  id + R"(-vtx"><input semantic="POSITION" source="#)" + id + R"(-pos"/></vertices>
)";
  for (const auto& [material, indices] : groups) {
    const auto count = std::count(indices.begin(), indices.end(), ' ') / 3 + 1;
    g += R"(  <triangles count=")" + std::to_string(count) + R"(" material=")" + material +
         R"("><input semantic="VERTEX" source="#)" + id + R"(-vtx" offset="0"/><p>)" + indices +
         "</p></triangles>\n";
  }
  return g + "</mesh></geometry>\n";
}

std::string effectsAndMaterials() {
  std::string fx = "<library_effects>";
  for (const char* id : {"fx1", "fx2"}) {
    fx += std::string(R"(<effect id=")") + id +
          R"("><profile_COMMON><technique sid="common"><lambert><diffuse><color>0.5 0.5 0.5 1)"
          R"(</color></diffuse></lambert></technique></profile_COMMON></effect>)";
  }
  // Two materials with one name, as Blender writes two "Rock" materials of two imported models.
  return fx + R"(</library_effects>
<library_materials>
  <material id="mat1" name="Rock"><instance_effect url="#fx1"/></material>
  <material id="mat2" name="Rock"><instance_effect url="#fx2"/></material>
</library_materials>
)";
}

std::string camera(const std::string& id, const std::string& name, const std::string& znear,
                   const std::string& zfar) {
  return R"(<camera id=")" + id + R"(" name=")" + name +
         R"("><optics><technique_common><perspective><xfov>60</xfov>)"
         R"(<aspect_ratio>1.5</aspect_ratio><znear>)" +
         znear + "</znear><zfar>" + zfar +
         "</zfar></perspective></technique_common></optics></camera>";
}

std::string lightLibrary() {
  return R"(<library_lights>
  <light id="light1" name="Lamp"><technique_common><point><color>1 1 1</color></point></technique_common></light>
  <light id="light2" name="Lamp"><technique_common><point><color>1 1 1</color></point></technique_common></light>
</library_lights>
)";
}

// The lava-tube kind of file: two camera nodes with one name (COLLADA nodes without an id take
// their sid as name), one node holding two lights, two materials named "Rock", two geometries
// named "Rock", two other nodes sharing a name. 3 triangles in all.
std::string duplicateNamesDae() {
  const std::string libraries =
      "<library_cameras>" + camera("cam1", "Camera", "0.1", "100") +
      camera("cam2", "Camera", "0.1", "100") + "</library_cameras>\n" + lightLibrary() +
      effectsAndMaterials() + "<library_geometries>\n" +
      geometry("square", "Rock", "0 0 0 1 0 0 0 1 0 1 1 0", 4, {{"m1", "0 1 2"}, {"m2", "1 3 2"}}) +
      geometry("roof", "Rock", "0 0 3 1 0 3 0 1 3", 3, {{"m1", "0 1 2"}}) +
      "</library_geometries>\n";
  const std::string bind =
      R"(<bind_material><technique_common><instance_material symbol="m1" target="#mat1"/>)"
      R"(<instance_material symbol="m2" target="#mat2"/></technique_common></bind_material>)";
  const std::string nodes =
      R"(<node sid="Camera" name="Camera"><translate>0 -5 1</translate><instance_camera url="#cam1"/></node>
<node sid="Camera" name="Camera"><translate>0 5 1</translate><instance_camera url="#cam2"/></node>
<node id="Lamp" name="Lamp"><translate>0 0 2</translate><instance_light url="#light1"/><instance_light url="#light2"/></node>
<node sid="Box" name="Box"><instance_geometry url="#square">)" +
      bind + R"(</instance_geometry></node>
<node sid="Box" name="Box"><instance_geometry url="#roof">)" +
      bind + "</instance_geometry></node>";
  return collada(libraries, nodes);
}

bool hasWarning(const std::vector<std::string>& warnings, const std::string& text) {
  return std::any_of(warnings.begin(), warnings.end(),
                     [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

std::string joined(const std::vector<std::string>& warnings) {
  std::string s;
  for (const auto& w : warnings) s += "\n  " + w;
  return s;
}

// Each triangle as its three corners (rounded to mm, sorted), to compare with where it belongs.
using Corner = std::array<long, 3>;
std::multiset<std::set<Corner>> trianglesAsCorners(const TriangleMesh& mesh) {
  std::multiset<std::set<Corner>> out;
  for (const auto& t : mesh.triangles) {
    std::set<Corner> corners;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& v = mesh.vertices[t[k]];
      corners.insert(
          {std::lround(v.x() * 1000), std::lround(v.y() * 1000), std::lround(v.z() * 1000)});
    }
    out.insert(corners);
  }
  return out;
}

std::set<Corner> corners(const std::vector<std::array<double, 3>>& points) {
  std::set<Corner> out;
  for (const auto& p : points) {
    out.insert({std::lround(p[0] * 1000), std::lround(p[1] * 1000), std::lround(p[2] * 1000)});
  }
  return out;
}

double area_m2(const TriangleMesh& mesh) {
  double a = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d p = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d q = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d r = mesh.vertices[t[2]].cast<double>();
    a += 0.5 * (q - p).cross(r - p).norm();
  }
  return a;
}

// Loads a file that must fail, and returns the error (a failure when it loads).
InputError loadError(const std::string& path) {
  try {
    (void)loadMesh(path);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << path << " loaded";
  return InputError(path, "", "", "loaded");
}

TEST(MeshImport, DuplicateCameraLightMaterialAndNodeNamesLoadWithWarnings) {
  const std::string dir = folder("names");
  const std::string path = write(dir, "lava_tube.dae", duplicateNamesDae());
  std::vector<std::string> warnings{"stale"};
  const TriangleMesh mesh = loadMesh(path, &warnings);
  // The square (two triangles, two materials named "Rock") and the roof.
  EXPECT_EQ(mesh.triangles.size(), 3U);
  const Eigen::AlignedBox3d box = mesh.bounds();
  EXPECT_NEAR(box.min().z(), 0.0, 1e-6);
  EXPECT_NEAR(box.max().z(), 3.0, 1e-6);
  EXPECT_NEAR(area_m2(mesh), 1.5, 1e-6);
  // Each renaming is said once; names nobody's validation checks (materials, meshes, nodes that
  // place no camera or light) are left as they are and not mentioned.
  EXPECT_TRUE(hasWarning(warnings, "2 cameras named 'Camera' renamed 'Camera', 'Camera.1'"))
      << joined(warnings);
  EXPECT_TRUE(hasWarning(warnings, "2 nodes named 'Camera' renamed 'Camera', 'Camera.1'"))
      << joined(warnings);
  EXPECT_TRUE(hasWarning(warnings, "2 lights named 'Lamp' renamed 'Lamp', 'Lamp.1'"))
      << joined(warnings);
  EXPECT_EQ(warnings.size(), 3U) << joined(warnings);
  EXPECT_FALSE(hasWarning(warnings, "stale"));
  EXPECT_FALSE(hasWarning(warnings, "Rock"));
  EXPECT_FALSE(hasWarning(warnings, "Box"));

  // The existing signature is unchanged, and loads the same mesh.
  EXPECT_EQ(loadMesh(path).triangles.size(), 3U);
}

TEST(MeshImport, ACameraAssimpRefusesIsIgnoredWithTheReason) {
  const std::string dir = folder("bad_camera");
  // The far clip plane before the near one: assimp's validation refuses the file for it.
  const std::string path =
      write(dir, "backwards_camera.dae",
            collada("<library_cameras>" + camera("cam1", "Camera", "10", "1") +
                        "</library_cameras>\n" + "<library_geometries>\n" +
                        geometry("tri", "tri", "0 0 0 1 0 0 0 1 0", 3, {{"m", "0 1 2"}}) +
                        "</library_geometries>\n",
                    R"(<node id="Camera"><instance_camera url="#cam1"/></node>
<node id="Tri"><instance_geometry url="#tri"/></node>)"));
  std::vector<std::string> warnings;
  const TriangleMesh mesh = loadMesh(path, &warnings);
  EXPECT_EQ(mesh.triangles.size(), 1U);
  ASSERT_EQ(warnings.size(), 1U) << joined(warnings);
  EXPECT_EQ(warnings[0].rfind("the file's cameras ignored (assimp refused them: aiCamera::", 0), 0U)
      << warnings[0];
}

TEST(MeshImport, InstancedGeometryAppearsOncePerNodeWithItsTransform) {
  const std::string dir = folder("instances");
  // One triangle, placed by a <matrix> (row-major: x + 10) and by <translate> and <rotate>
  // (90 degrees about z, then moved to (0, 20, 5)).
  const std::string path = write(
      dir, "instanced.dae",
      collada(
          "<library_geometries>\n" +
              geometry("tri", "tri", "0 0 0 1 0 0 0 1 0", 3, {{"m", "0 1 2"}}) +
              "</library_geometries>\n",
          R"(<node id="A"><matrix>1 0 0 10 0 1 0 0 0 0 1 0 0 0 0 1</matrix><instance_geometry url="#tri"/></node>
<node id="B"><translate>0 20 5</translate><rotate>0 0 1 90</rotate><instance_geometry url="#tri"/></node>)"));
  std::vector<std::string> warnings;
  const TriangleMesh mesh = loadMesh(path, &warnings);
  ASSERT_EQ(mesh.triangles.size(), 2U);
  const std::multiset<std::set<Corner>> expected = {
      corners({{10, 0, 0}, {11, 0, 0}, {10, 1, 0}}),
      corners({{0, 20, 5}, {0, 21, 5}, {-1, 20, 5}}),
  };
  EXPECT_EQ(trianglesAsCorners(mesh), expected);
  EXPECT_TRUE(warnings.empty()) << joined(warnings);
}

TEST(MeshImport, ColladaUnitScalesToMetres) {
  const std::string dir = folder("unit");
  const std::string libraries =
      "<library_geometries>\n" +
      geometry("tri", "tri", "100 0 0 0 200 0 0 0 300", 3, {{"m", "0 1 2"}}) +
      "</library_geometries>\n";
  const std::string nodes = R"(<node id="Tri"><instance_geometry url="#tri"/></node>)";
  const TriangleMesh cm =
      loadMesh(write(dir, "centimetres.dae",
                     collada(libraries, nodes, R"(<unit meter="0.01" name="centimeter"/>)")));
  ASSERT_EQ(cm.triangles.size(), 1U);
  EXPECT_EQ(trianglesAsCorners(cm),
            (std::multiset<std::set<Corner>>{corners({{1, 0, 0}, {0, 2, 0}, {0, 0, 3}})}));
  // The same file in metres is 100 times larger.
  const TriangleMesh m = loadMesh(write(dir, "metres.dae", collada(libraries, nodes)));
  EXPECT_NEAR(m.bounds().max().z(), 300.0, 1e-3);
  EXPECT_NEAR(cm.bounds().max().z(), 3.0, 1e-5);
}

TEST(MeshImport, ObjPolygonsAreTriangulatedAndAMissingMaterialFileIsAWarning) {
  const std::string dir = folder("obj");
  // A unit square and a convex pentagon of 2.5 m^2, with a material from a library that is not
  // there.
  const std::string obj =
      "mtllib missing.mtl\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
      "v 2 0 0\nv 3 0 0\nv 3.5 1 0\nv 2.5 2 0\nv 1.5 1 0\n"
      "usemtl Rock\n"
      "f 1 2 3 4\n"
      "f 5 6 7 8 9\n";
  const std::string path = write(dir, "polygons.obj", obj);
  std::vector<std::string> warnings;
  const TriangleMesh mesh = loadMesh(path, &warnings);
  EXPECT_EQ(mesh.triangles.size(), 5U);  // 2 + 3
  EXPECT_NEAR(area_m2(mesh), 3.5, 1e-6);
  ASSERT_EQ(warnings.size(), 1U) << joined(warnings);
  EXPECT_EQ(warnings[0], "material file 'missing.mtl' not found: materials ignored");

  // With the library there, no warning and the same triangles.
  write(dir, "missing.mtl", "newmtl Rock\nKd 0.5 0.5 0.5\n");
  const TriangleMesh with = loadMesh(path, &warnings);
  EXPECT_EQ(with.triangles.size(), 5U);
  EXPECT_TRUE(warnings.empty()) << joined(warnings);
}

TEST(MeshImport, DamagedFilesAreOneInputErrorNamingTheFile) {
  const std::string dir = folder("damaged");
  const std::string ply_ascii =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 7\n";
  const std::string dae_bad_index = collada(
      "<library_geometries>\n" + geometry("tri", "tri", "0 0 0 1 0 0 0 1 0", 3, {{"m", "0 1 7"}}) +
          "</library_geometries>\n",
      R"(<node id="Tri"><instance_geometry url="#tri"/></node>)");
  const std::string dae = duplicateNamesDae();
  for (const auto& [name, bytes] : {
           std::pair<std::string, std::string>{"index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"},
           {"index.ply", ply_ascii},
           {"index.dae", dae_bad_index},
           {"truncated.dae", dae.substr(0, dae.size() / 2)},
           // The cameras that share a name take the lenient path; the bad index still fails it.
           {"names_and_index.dae",
            std::string(dae).replace(dae.find("<p>1 3 2</p>"), 12, "<p>1 3 9</p>")},
           {"garbage.dae", std::string("\x01\x02\x7f garbage \xff\xfe <not xml")},
           {"garbage.ply", std::string("ply\nformat binary_little_endian 1.0\n\x01\x02")},
       }) {
    const std::string path = write(dir, name, bytes);
    const InputError e = loadError(path);
    EXPECT_EQ(e.file(), path) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  // The face index out of range is still found by assimp's validation, before post-processing.
  const InputError ply = loadError(dir + "/index.ply");
  EXPECT_NE(std::string(ply.what()).find("out of range"), std::string::npos) << ply.what();
}

TEST(MeshImport, RopeMeshInspectPrintsTheImportWarnings) {
  const std::string dir = folder("inspect");
  const std::string path = write(dir, "lava_tube.dae", duplicateNamesDae());
  const std::string bin = std::string(ROPE_BINARY_DIR) + "/bin/rope_mesh";
  ASSERT_EQ(run(bin + " inspect " + path + " --json > " + dir + "/out.json"),
            static_cast<int>(kExitOk));
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/out.json"));
  ASSERT_TRUE(j.contains("import_warnings"));
  const auto warnings = j["import_warnings"].get<std::vector<std::string>>();
  EXPECT_EQ(warnings.size(), 3U);
  EXPECT_TRUE(hasWarning(warnings, "2 cameras named 'Camera' renamed")) << joined(warnings);
  EXPECT_EQ(j["triangles"].get<std::size_t>(), 3U);

  ASSERT_EQ(run(bin + " inspect " + path + " > " + dir + "/out.txt"), static_cast<int>(kExitOk));
  const std::string text = slurp(dir + "/out.txt");
  EXPECT_NE(text.find("warning: 2 cameras named 'Camera' renamed 'Camera', 'Camera.1'\n"),
            std::string::npos)
      << text;

  // A mesh without anything to say has an empty list.
  const std::string plain = write(dir, "plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  ASSERT_EQ(run(bin + " inspect " + plain + " --json > " + dir + "/plain.json"),
            static_cast<int>(kExitOk));
  EXPECT_EQ(nlohmann::json::parse(slurp(dir + "/plain.json"))["import_warnings"],
            nlohmann::json::array());
}

}  // namespace
}  // namespace rope::sim
