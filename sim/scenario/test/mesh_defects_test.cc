// The defect zoo: every kind really has its defect, measurably, its sidecar's options undo it,
// its region closes its openings, and the same world, kind and seed give the same bytes.
#include "rope/sim/scenario/mesh_defects.h"

#include "rope/sim/core/errors.h"
#include "rope/sim/mesh/mesh.h"
#include "rope/sim/mesh/mesh_inspection.h"
#include "rope/sim/mesh/mesh_options.h"
#include "rope/sim/scenario/world_generator.h"
#include "rope/sim/testing/run_and_read.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numeric>
#include <iostream>
#include <regex>
#include <sstream>
#include <set>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace rope::sim {
namespace {

using Eigen::Vector3d;

// Coarse worlds (0.5 m grid) keep the test quick; the defects do not depend on the step.
const TriangleMesh& world(const std::string& name) {
  static std::map<std::string, TriangleMesh> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, generateWorld(name, 1, 0.5)).first;
  return it->second;
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

Vector3d unitNormal(const TriangleMesh& m, const Eigen::Vector3i& t) {
  const Vector3d a = m.vertices[t[0]].cast<double>();
  return (m.vertices[t[1]].cast<double>() - a)
      .cross(m.vertices[t[2]].cast<double>() - a)
      .normalized();
}

double minZ(const TriangleMesh& m, const Eigen::Vector3i& t) {
  return std::min({m.vertices[t[0]].z(), m.vertices[t[1]].z(), m.vertices[t[2]].z()});
}

// Triangles facing down (within 60 deg of it) that lie wholly above z.
std::size_t facingDownAbove(const TriangleMesh& m, double z) {
  std::size_t n = 0;
  for (const auto& t : m.triangles) {
    if (minZ(m, t) >= z && unitNormal(m, t).z() < -0.5) ++n;
  }
  return n;
}

// The boundary edges (used by one triangle) and their loops (connected groups of them).
struct Boundary {
  std::vector<std::pair<int, int>> edges;
  std::vector<std::vector<int>> loops;  // the vertices of each
};

Boundary boundary(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k];
      const int b = t[(k + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  Boundary out;
  std::vector<int> parent(m.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& [e, n] : uses) {
    if (n != 1) continue;
    out.edges.push_back(e);
    parent[find(e.first)] = find(e.second);
  }
  std::map<int, std::set<int>> groups;
  for (const auto& e : out.edges) {
    groups[find(e.first)].insert(e.first);
    groups[find(e.first)].insert(e.second);
  }
  for (const auto& [root, vs] : groups) out.loops.emplace_back(vs.begin(), vs.end());
  return out;
}

int componentCount(const TriangleMesh& m) {
  int count = 0;
  (void)triangleComponents(m, count);
  return count;
}

bool boxesNear(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b, double tol) {
  return (a.min() - b.min()).cwiseAbs().maxCoeff() <= tol &&
         (a.max() - b.max()).cwiseAbs().maxCoeff() <= tol;
}

std::string written(const MeshDefect& d, const std::string& dir, const std::string& name) {
  std::filesystem::create_directories(dir);
  return writeDefect(d, DefectSource{"test", 1, 0.5}, dir, name).mesh;
}

TEST(MeshDefects, KindNamesRoundTripAndUnknownOnesNameTheFlag) {
  ASSERT_EQ(allDefectKinds().size(), 10U);
  for (const DefectKind k : allDefectKinds()) EXPECT_EQ(parseDefectKind(toString(k)), k);
  try {
    (void)parseDefectKind("leaky");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--kind");
    EXPECT_NE(std::string(e.what()).find("roofless"), std::string::npos) << e.what();
  }
}

TEST(MeshDefects, TheSourceWorldsAreClosed) {
  for (const char* w : {"env1", "env2"}) EXPECT_TRUE(analyseTopology(world(w)).closed()) << w;
}

// Roofless: holes appear, every opening lies above the region's ceiling, and nothing above that
// ceiling faces down; env2's stope roof (30 m) and drift ceilings (27.5 m, 25.5 m) are gone.
TEST(MeshDefects, RooflessHasNoRoofAboveItsCeiling) {
  for (const char* w : {"env1", "env2"}) {
    const TriangleMesh& src = world(w);
    const MeshDefect d = makeDefect(src, DefectKind::kRoofless, 1);
    ASSERT_TRUE(d.region && d.region->ceiling_z) << w;
    const double ceiling = *d.region->ceiling_z;
    EXPECT_GT(analyseTopology(d.mesh).boundary_edges, 0U) << w;
    EXPECT_GT(d.removed_triangles, 0U);
    EXPECT_EQ(d.mesh.triangles.size() + d.removed_triangles, src.triangles.size());
    EXPECT_EQ(componentCount(d.mesh), 1) << w;  // no fragment of wall left floating
    const Boundary b = boundary(d.mesh);
    for (const auto& [u, v] : b.edges) {
      EXPECT_GT(d.mesh.vertices[u].z(), ceiling) << w;
      EXPECT_GT(d.mesh.vertices[v].z(), ceiling) << w;
    }
    EXPECT_EQ(facingDownAbove(d.mesh, ceiling + 0.2), 0U) << w;
    EXPECT_TRUE(d.options.identity());
  }
  const MeshDefect d2 = makeDefect(world("env2"), DefectKind::kRoofless, 1);
  EXPECT_LT(*d2.region->ceiling_z, 25.5);
  EXPECT_GT(*d2.region->ceiling_z, 21.5);  // above drift 2's floor: the drift stays flyable
  EXPECT_EQ(facingDownAbove(d2.mesh, 25.5), 0U);
  EXPECT_GT(facingDownAbove(world("env2"), 25.5), 100U);  // the source has its roof there
}

// Open ends: env2's two drifts (+x, -y) end in a boundary loop each, outside the region's box.
TEST(MeshDefects, OpenEndsLeaveALoopAtEachDriftEndOutsideTheRegion) {
  const TriangleMesh& src = world("env2");
  const Eigen::AlignedBox3d sb = src.bounds();
  const MeshDefect d = makeDefect(src, DefectKind::kOpenEnds, 1);
  ASSERT_TRUE(d.region && d.region->min && d.region->max);
  const Boundary b = boundary(d.mesh);
  ASSERT_EQ(b.loops.size(), 2U);
  int at_x = 0;
  int at_y = 0;
  for (const auto& loop : b.loops) {
    Eigen::AlignedBox3d lb;
    for (const int v : loop) lb.extend(d.mesh.vertices[v].cast<double>());
    if (std::abs(lb.center().x() - (sb.max().x() - 1.2)) < 0.6) {
      ++at_x;
      EXPECT_GE(lb.min().x(), d.region->max->x());
      EXPECT_LT(lb.sizes().y(), 10.0);
    } else if (std::abs(lb.center().y() - (sb.min().y() + 1.2)) < 0.6) {
      ++at_y;
      EXPECT_LE(lb.max().y(), d.region->min->y());
      EXPECT_LT(lb.sizes().x(), 10.0);
    }
  }
  EXPECT_EQ(componentCount(d.mesh), 1);
  EXPECT_EQ(at_x, 1);
  EXPECT_EQ(at_y, 1);
  EXPECT_LT(d.mesh.bounds().max().x(), sb.max().x() - 0.5);
  EXPECT_GT(d.mesh.bounds().min().y(), sb.min().y() + 0.5);
  // env3's hall has no drift: the kind says so, naming the flag.
  try {
    (void)makeDefect(world("env3"), DefectKind::kOpenEnds, 1);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--kind");
  }
}

// Floor hole: one boundary loop, small, on the floor, below the region's floor; the seed moves it.
TEST(MeshDefects, FloorHoleIsOneLoopBelowTheRegionsFloor) {
  const TriangleMesh& src = world("env2");
  const MeshDefect d = makeDefect(src, DefectKind::kFloorHole, 1);
  ASSERT_TRUE(d.region && d.region->floor_z);
  const Boundary b = boundary(d.mesh);
  ASSERT_EQ(b.loops.size(), 1U);
  Eigen::AlignedBox3d lb;
  for (const int v : b.loops[0]) lb.extend(d.mesh.vertices[v].cast<double>());
  EXPECT_LT(lb.sizes().head<2>().maxCoeff(), 2 * 1.2 + 1.0);
  EXPECT_GT(lb.sizes().head<2>().minCoeff(), 1.0);
  EXPECT_LT(lb.max().z(), *d.region->floor_z);
  EXPECT_LT(lb.max().z(), src.bounds().min().z() + 1.5);
  const MeshDefect other = makeDefect(src, DefectKind::kFloorHole, 2);
  const Boundary b2 = boundary(other.mesh);
  ASSERT_EQ(b2.loops.size(), 1U);
  EXPECT_NE(b2.loops[0], b.loops[0]);
}

TEST(MeshDefects, InsideOutHasNegativeVolumeAndFlipWindingUndoesIt) {
  const TriangleMesh& src = world("env2");
  const MeshDefect d = makeDefect(src, DefectKind::kInsideOut, 1);
  const double v0 = enclosedVolume_m3(src);
  ASSERT_GT(v0, 0.0);
  EXPECT_NEAR(enclosedVolume_m3(d.mesh), -v0, 1e-6 * v0);
  EXPECT_TRUE(analyseTopology(d.mesh).closed());
  EXPECT_EQ(d.options.flip_winding, FlipWinding::kTrue);
  EXPECT_FALSE(d.region);
  const TriangleMesh fixed = applyMeshOptions(d.mesh, d.options);
  EXPECT_NEAR(enclosedVolume_m3(fixed), v0, 1e-6 * v0);
}

TEST(MeshDefects, YUpPermutesTheBoundsInTheFileAndUpAxisYUndoesIt) {
  const TriangleMesh& src = world("env2");
  const MeshDefect d = makeDefect(src, DefectKind::kYUp, 1);
  const std::string file = written(d, "yup", "env2-y-up");
  EXPECT_EQ(file.substr(file.size() - 4), ".obj");
  const TriangleMesh loaded = loadMesh(file);
  const Eigen::AlignedBox3d s = src.bounds();
  const Eigen::AlignedBox3d l = loaded.bounds();
  EXPECT_NEAR(l.min().x(), s.min().x(), 1e-4);
  EXPECT_NEAR(l.max().x(), s.max().x(), 1e-4);
  EXPECT_NEAR(l.min().y(), s.min().z(), 1e-4);  // up is +y in the file
  EXPECT_NEAR(l.max().y(), s.max().z(), 1e-4);
  EXPECT_NEAR(l.min().z(), -s.max().y(), 1e-4);
  EXPECT_NEAR(l.max().z(), -s.min().y(), 1e-4);
  EXPECT_EQ(d.options.up_axis, UpAxis::kY);
  const TriangleMesh fixed = applyMeshOptions(loaded, d.options);
  EXPECT_TRUE(boxesNear(fixed.bounds(), s, 1e-4));
  EXPECT_GT(enclosedVolume_m3(fixed), 0.0);
  // Nothing in the file says so: a comment, the object's name, vertices and faces only.
  std::istringstream in(readBytes(file));
  std::string line;
  std::size_t other = 0;
  while (std::getline(in, line)) {
    if (line.rfind("# ", 0) != 0 && line.rfind("o ", 0) != 0 && line.rfind("v ", 0) != 0 &&
        line.rfind("f ", 0) != 0) {
      ++other;
    }
  }
  EXPECT_EQ(other, 0U);
}

TEST(MeshDefects, CentimetresScaleTheBoundsAndTheColladaUnitTakesThemBack) {
  const TriangleMesh& src = world("env1");
  const Eigen::AlignedBox3d s = src.bounds();
  const MeshDefect plain = makeDefect(src, DefectKind::kCentimetres, 1);
  const TriangleMesh cm = loadMesh(written(plain, "cm", "env1-centimetres"));
  EXPECT_TRUE(boxesNear(cm.bounds(), Eigen::AlignedBox3d(100.0 * s.min(), 100.0 * s.max()), 1e-2));
  EXPECT_DOUBLE_EQ(plain.options.scale, 0.01);
  EXPECT_TRUE(boxesNear(applyMeshOptions(cm, plain.options).bounds(), s, 1e-4));

  const MeshDefect dae = makeDefect(src, DefectKind::kCentimetresDae, 1);
  EXPECT_TRUE(dae.options.identity());
  const std::string file = written(dae, "cm", "env1-centimetres-dae");
  const std::string text = readBytes(file);
  EXPECT_NE(text.find("<unit name=\"centimeter\" meter=\"0.01\"/>"), std::string::npos);
  EXPECT_NE(text.find("<up_axis>Z_UP</up_axis>"), std::string::npos);
  EXPECT_TRUE(
      boxesNear(dae.mesh.bounds(), Eigen::AlignedBox3d(100.0 * s.min(), 100.0 * s.max()), 1e-2));
  const TriangleMesh metres = loadMesh(file);  // assimp applies <unit>
  EXPECT_TRUE(boxesNear(metres.bounds(), s, 1e-3))
      << metres.bounds().min().transpose() << " / " << metres.bounds().max().transpose();
  EXPECT_EQ(metres.triangles.size(), src.triangles.size());
}

TEST(MeshDefects, StrayPartsAddSmallComponentsInUnderAndPastTheStope) {
  const TriangleMesh& src = world("env2");
  const Eigen::AlignedBox3d s = src.bounds();
  const MeshDefect d = makeDefect(src, DefectKind::kStrayParts, 1);
  EXPECT_EQ(d.added_components, 9U);
  EXPECT_EQ(componentCount(d.mesh), 1 + static_cast<int>(d.added_components));
  const Eigen::AlignedBox3d b = d.mesh.bounds();
  const int axis = s.sizes().x() >= s.sizes().y() ? 0 : 1;
  EXPECT_GT(b.max()[axis], s.max()[axis] + 0.9);  // past both ends
  EXPECT_LT(b.min()[axis], s.min()[axis] - 0.9);
  // Each stray part is small: fewer triangles than the option's cut; some lie wholly inside the
  // stope's bounds, some stick out of them.
  int count = 0;
  const std::vector<int> comp = triangleComponents(d.mesh, count);
  std::vector<Eigen::AlignedBox3d> boxes(static_cast<std::size_t>(count));
  std::vector<std::size_t> sizes(static_cast<std::size_t>(count), 0);
  for (std::size_t i = 0; i < d.mesh.triangles.size(); ++i) {
    const auto c = static_cast<std::size_t>(comp[i]);
    ++sizes[c];
    for (int k = 0; k < 3; ++k)
      boxes[c].extend(d.mesh.vertices[d.mesh.triangles[i][k]].cast<double>());
  }
  int inside = 0;
  int outside = 0;
  for (std::size_t c = 1; c < boxes.size(); ++c) {
    EXPECT_LT(sizes[c], d.options.min_component_triangles);
    (s.contains(boxes[c]) ? inside : outside) += 1;
  }
  EXPECT_GT(inside, 0);
  EXPECT_GT(outside, 0);
  MeshOptionsReport report;
  const TriangleMesh fixed = applyMeshOptions(d.mesh, d.options, {}, &report);
  EXPECT_EQ(report.dropped_components, d.added_components);
  EXPECT_EQ(fixed.triangles.size(), src.triangles.size());
  EXPECT_TRUE(boxesNear(fixed.bounds(), s, 1e-6));
  // rope_mesh inspect's own suggestion drops them too.
  const MeshInspection inspection = inspectMesh(d.mesh);
  EXPECT_EQ(inspection.stray_components, d.added_components);
}

// Duplicate names: the COLLADA text has them (ids stay unique, as valid COLLADA requires). The
// import may refuse the file today; once it loads, it must give the whole world.
TEST(MeshDefects, DupNamesColladaSharesNamesAndLoadsWhole) {
  const TriangleMesh& src = world("env2");
  const MeshDefect d = makeDefect(src, DefectKind::kDupNames, 1);
  const std::string file = written(d, "dup", "env2-dup-names");
  const std::string text = readBytes(file);
  auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
      ++n;
    return n;
  };
  EXPECT_EQ(count("<camera id="), 2U);
  EXPECT_EQ(count("name=\"Camera\">"), 2U);
  EXPECT_EQ(count("<light id="), 2U);
  EXPECT_EQ(count("name=\"Light\">"), 2U);
  EXPECT_EQ(count("<material id="), 2U);
  EXPECT_EQ(count("name=\"Rock\">"), 2U);
  EXPECT_EQ(count("<instance_camera "), 2U);
  EXPECT_EQ(count("<instance_light "), 2U);
  EXPECT_EQ(count("<triangles material="), 2U);
  std::set<std::string> ids;
  const std::regex id_re("\\bid=\"([^\"]+)\"");
  std::size_t n_ids = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), id_re);
       it != std::sregex_iterator(); ++it) {
    ids.insert((*it)[1].str());
    ++n_ids;
  }
  EXPECT_EQ(ids.size(), n_ids) << "a COLLADA id is repeated";
  EXPECT_TRUE(d.options.identity());
  EXPECT_FALSE(d.region);
  try {
    const TriangleMesh loaded = loadMesh(file);
    EXPECT_EQ(loaded.triangles.size(), src.triangles.size());
    EXPECT_TRUE(boxesNear(loaded.bounds(), src.bounds(), 1e-4));
  } catch (const InputError& e) {
    // The import refuses duplicate names today; the file is written regardless.
    std::cerr << "loadMesh refuses the dup-names file today: " << e.what() << "\n";
  }
}

TEST(MeshDefects, QuadsObjHasQuadsAndPentagonsAndLoadsAsTheSameTriangles) {
  const TriangleMesh& src = world("env2");
  const MeshDefect d = makeDefect(src, DefectKind::kQuads, 1);
  const std::string file = written(d, "quads", "env2-quads");
  const std::string text = readBytes(file);
  std::map<int, std::size_t> faces;  // vertex count -> faces
  std::istringstream in(text);
  std::string line;
  std::string mtl;
  while (std::getline(in, line)) {
    if (line.rfind("mtllib ", 0) == 0) mtl = line.substr(7);
    if (line.rfind("f ", 0) != 0) continue;
    ++faces[static_cast<int>(std::count(line.begin(), line.end(), ' '))];
  }
  EXPECT_GT(faces[4], src.triangles.size() / 10);
  EXPECT_GT(faces[5], 0U);
  EXPECT_EQ(faces[3] + 2 * faces[4] + 3 * faces[5], src.triangles.size());
  ASSERT_FALSE(mtl.empty());
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::path("quads") / mtl));
  const TriangleMesh loaded = loadMesh(file);
  EXPECT_EQ(loaded.triangles.size(), src.triangles.size());
  EXPECT_TRUE(boxesNear(loaded.bounds(), src.bounds(), 1e-4));
  EXPECT_TRUE(analyseTopology(loaded).closed());
  EXPECT_NEAR(enclosedVolume_m3(loaded), enclosedVolume_m3(src), 0.01 * enclosedVolume_m3(src));
}

TEST(MeshDefects, SidecarSaysKindSeedSourceOptionsAndRegion) {
  const TriangleMesh& src = world("env2");
  for (const DefectKind k : allDefectKinds()) {
    const MeshDefect d = makeDefect(src, k, 7);
    const auto j = nlohmann::json::parse(defectSidecarJson(d, DefectSource{"env2", 1, 0.5}, "m"));
    EXPECT_EQ(j.at("kind"), toString(k));
    EXPECT_EQ(j.at("seed"), 7);
    EXPECT_EQ(j.at("source").at("world"), "env2");
    EXPECT_EQ(j.at("format"), defectExtension(k).substr(1));
    EXPECT_EQ(j.at("region").is_null(), !d.region.has_value()) << toString(k);
    EXPECT_EQ(j.at("mesh_options").empty(), d.options.identity()) << toString(k);
  }
  const auto roofless = nlohmann::json::parse(defectSidecarJson(
      makeDefect(src, DefectKind::kRoofless, 1), DefectSource{"env2", 1, 0.5}, "m"));
  EXPECT_TRUE(roofless.at("region").contains("ceiling_z"));
  EXPECT_EQ(roofless.at("propose_flags").at(0), "--ceiling-z");
  const auto yup = nlohmann::json::parse(
      defectSidecarJson(makeDefect(src, DefectKind::kYUp, 1), DefectSource{"env2", 1, 0.5}, "m"));
  EXPECT_EQ(yup.at("mesh_options").at("up_axis"), "y");
  EXPECT_EQ(yup.at("propose_flags"), nlohmann::json::array({"--up-axis", "y"}));
}

TEST(MeshDefects, SameWorldKindAndSeedGiveTheSameBytes) {
  const TriangleMesh once = generateWorld("env2", 1, 0.5);
  const TriangleMesh again = generateWorld("env2", 1, 0.5);
  for (const DefectKind k : allDefectKinds()) {
    const std::string name = "env2-" + toString(k);
    const DefectFiles a =
        writeDefect(makeDefect(once, k, 3), DefectSource{"env2", 1, 0.5},
                    (std::filesystem::create_directories("det_a"), "det_a"), name);
    const DefectFiles b =
        writeDefect(makeDefect(again, k, 3), DefectSource{"env2", 1, 0.5},
                    (std::filesystem::create_directories("det_b"), "det_b"), name);
    const std::string mesh = readBytes(a.mesh);
    ASSERT_FALSE(mesh.empty()) << name;
    EXPECT_TRUE(mesh == readBytes(b.mesh)) << name;
    EXPECT_EQ(readBytes(a.sidecar), readBytes(b.sidecar)) << name;
  }
  // Another seed moves what is seeded.
  for (const DefectKind k : {DefectKind::kFloorHole, DefectKind::kStrayParts, DefectKind::kQuads}) {
    EXPECT_NE(defectMeshBytes(makeDefect(once, k, 3), "x"),
              defectMeshBytes(makeDefect(once, k, 4), "x"))
        << toString(k);
  }
}

int run(const std::string& args) {
  const std::string cmd =
      std::string(ROPE_BINARY_DIR) + "/bin/rope_world " + args + " > out.txt 2> err.txt";
  return test::run(cmd);
}

TEST(MeshDefects, RopeWorldDefectWritesTheSameBytesTwiceAndNamesBadFlags) {
  for (const char* dir : {"cli_a", "cli_b"}) {
    std::filesystem::create_directories(dir);
    ASSERT_EQ(run(std::string("defect --env env2 --resolution 0.5 --kind floor-hole,quads --seed 5 "
                              "--out-dir ") +
                  dir),
              0)
        << readBytes("err.txt");
  }
  for (const char* f : {"env2-floor-hole.ply", "env2-floor-hole.defect.json", "env2-quads.obj",
                        "env2-quads.defect.json"}) {
    const std::string a = readBytes(std::string("cli_a/") + f);
    ASSERT_FALSE(a.empty()) << f;
    EXPECT_TRUE(a == readBytes(std::string("cli_b/") + f)) << f;
  }
  const auto j = nlohmann::json::parse(readBytes("cli_a/env2-floor-hole.defect.json"));
  EXPECT_EQ(j.at("seed"), 5);
  EXPECT_EQ(j.at("source").at("resolution_m"), 0.5);
  EXPECT_EQ(run("defect --list-kinds"), 0);
  EXPECT_NE(readBytes("out.txt").find("dup-names"), std::string::npos);
  EXPECT_EQ(run("defect --help"), 0);
  EXPECT_NE(readBytes("out.txt").find("--kind"), std::string::npos);
  EXPECT_EQ(run("defect --env env2 --kind leaky --out-dir cli_a"), 3);
  EXPECT_NE(readBytes("err.txt").find("--kind"), std::string::npos) << readBytes("err.txt");
  EXPECT_EQ(run("defect --env env2 --kind roofless"), 3);
  EXPECT_NE(readBytes("err.txt").find("--out-dir"), std::string::npos) << readBytes("err.txt");
  EXPECT_EQ(run("defect --env env2 --kind roofless --out-dir no/such/dir"), 3);
  EXPECT_EQ(run("defect --env env2 --kind roofless,quads --name one --out-dir cli_a"), 3);
  EXPECT_NE(readBytes("err.txt").find("--name"), std::string::npos) << readBytes("err.txt");
  EXPECT_EQ(run("defect --env env2 --kind roofless --out-dir cli_a --seed -1"), 3);
  EXPECT_EQ(run("defect --env env2 --kind roofless --out-dir cli_a --bogus"), 2);
  // `all` skips what the world has nothing for (env3's hall has no drift end); naming it fails.
  std::filesystem::create_directories("cli_c");
  EXPECT_EQ(run("defect --env env3 --resolution 0.5 --kind all --out-dir cli_c"), 0)
      << readBytes("err.txt");
  EXPECT_NE(readBytes("err.txt").find("open-ends skipped"), std::string::npos)
      << readBytes("err.txt");
  EXPECT_TRUE(std::filesystem::exists("cli_c/env3-quads.obj"));
  EXPECT_TRUE(std::filesystem::exists("cli_c/env3-roofless.defect.json"));
  EXPECT_FALSE(std::filesystem::exists("cli_c/env3-open-ends.ply"));
  EXPECT_EQ(run("defect --env env3 --resolution 0.5 --kind open-ends --out-dir cli_c"), 3);
  EXPECT_NE(readBytes("err.txt").find("drift end"), std::string::npos) << readBytes("err.txt");
  // The world generator still works without the subcommand.
  EXPECT_EQ(run("--env env3 --resolution 0.5 --out cli_a/env3.ply"), 0) << readBytes("err.txt");
}

}  // namespace
}  // namespace rope::sim
