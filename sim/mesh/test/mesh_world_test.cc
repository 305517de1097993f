#include "rope/sim/mesh/mesh_world.h"

#include "rope/sim/core/atomic_file.h"
#include "rope/sim/testing/mesh_shapes.h"
#include "rope/sim/testing/test_meshes.h"
#include "rope/sim/core/errors.h"

#include <btBulletCollisionCommon.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace rope::sim {
namespace {

using Eigen::Vector3d;

// Orients every triangle so that its normal points towards `inside` (the free space of a convex
// room).
void orientTowards(TriangleMesh& mesh, const Vector3d& inside) {
  for (auto& t : mesh.triangles) {
    const Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Vector3d c = mesh.vertices[t[2]].cast<double>();
    const Vector3d n = (b - a).cross(c - a);
    if (n.dot(inside - (a + b + c) / 3.0) < 0.0) std::swap(t[1], t[2]);
  }
}

// A closed box room [0, size], normals facing inwards.
TriangleMesh boxRoom(const Vector3d& size) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? size.x() : 0.0, (i & 2) ? size.y() : 0.0,
                            (i & 4) ? size.z() : 0.0);
  }
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  orientTowards(m, size / 2.0);
  return m;
}

// A sphere of the given radius around the origin: a subdivided icosahedron, normals inwards.
TriangleMesh sphereRoom(double radius, int subdivisions) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                             {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                             {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& p : v) p.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      const int id = static_cast<int>(v.size()) - 1;
      mid[key] = id;
      return id;
    };
    std::vector<Eigen::Vector3i> g;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]);
      const int b = midpoint(tri[1], tri[2]);
      const int c = midpoint(tri[2], tri[0]);
      g.emplace_back(tri[0], a, c);
      g.emplace_back(tri[1], b, a);
      g.emplace_back(tri[2], c, b);
      g.emplace_back(a, b, c);
    }
    f = g;
  }
  TriangleMesh m;
  for (const auto& p : v) m.vertices.push_back((p * radius).cast<float>());
  m.triangles = f;
  orientTowards(m, Vector3d::Zero());
  return m;
}

// Brute-force oracles over every triangle, double precision.
double bruteRay(const TriangleMesh& m, const Vector3d& from, const Vector3d& to) {
  double best = std::numeric_limits<double>::infinity();
  const Vector3d d = to - from;
  for (const auto& t : m.triangles) {
    const Vector3d a = m.vertices[t[0]].cast<double>();
    const Vector3d b = m.vertices[t[1]].cast<double>();
    const Vector3d c = m.vertices[t[2]].cast<double>();
    const Vector3d e1 = b - a;
    const Vector3d e2 = c - a;
    const Vector3d p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-15) continue;
    const Vector3d s = from - a;
    const double u = s.dot(p) / det;
    const Vector3d q = s.cross(e1);
    const double w = d.dot(q) / det;
    const double f = e2.dot(q) / det;
    if (u < 0 || w < 0 || u + w > 1 || f < 0 || f > 1) continue;
    best = std::min(best, f * d.norm());
  }
  return best;
}

double bruteClearance(const TriangleMesh& m, const Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : m.triangles) {
    const Vector3d a = m.vertices[t[0]].cast<double>();
    const Vector3d b = m.vertices[t[1]].cast<double>();
    const Vector3d c = m.vertices[t[2]].cast<double>();
    // Dense barycentric sampling would be inexact: use the plane/edge decomposition instead.
    const Vector3d n = (b - a).cross(c - a).normalized();
    const Vector3d proj = p - n * n.dot(p - a);
    const double s0 = (b - a).cross(proj - a).dot(n);
    const double s1 = (c - b).cross(proj - b).dot(n);
    const double s2 = (a - c).cross(proj - c).dot(n);
    if (s0 >= 0 && s1 >= 0 && s2 >= 0) {
      best = std::min(best, std::abs(n.dot(p - a)));
      continue;
    }
    for (const auto& [s, e] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
      const Vector3d d = e - s;
      const double u = std::clamp((p - s).dot(d) / d.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (s + d * u - p).norm());
    }
  }
  return best;
}

double boxDistance(const Vector3d& size, const Vector3d& p) {
  // Distance from p to the surface of the box [0, size].
  const Vector3d lo = -p;
  const Vector3d hi = p - size;
  const Vector3d outside = lo.cwiseMax(hi).cwiseMax(0.0);
  if (outside.squaredNorm() > 0.0) return outside.norm();
  return std::min(p.minCoeff(), (size - p).minCoeff());
}

std::string writeFile(const std::string& name, const std::string& text) {
  std::ofstream(name, std::ios::binary) << text;
  return name;
}

const Vector3d kRoom(10.0, 6.0, 4.0);

TEST(MeshWorld, BoundsAndAccessors) {
  const MeshWorld w(boxRoom(kRoom));
  EXPECT_EQ(w.mesh().triangles.size(), 12U);
  EXPECT_TRUE(w.bounds().min().isApprox(Vector3d::Zero()));
  EXPECT_TRUE(w.bounds().max().isApprox(kRoom));
  EXPECT_EQ(w.collisionWorld().getNumCollisionObjects(), 1);
  EXPECT_EQ(w.shape().getMeshInterface()->getNumSubParts(), 1);
}

TEST(MeshWorld, CastRayBoxExactDistanceAndInwardNormal) {
  const MeshWorld w(boxRoom(kRoom));
  const Vector3d from(2.0, 1.5, 1.0);
  const auto hx = w.castRay(from, from + Vector3d(100, 0, 0));
  ASSERT_TRUE(hx);
  EXPECT_NEAR(hx->distance_m, 8.0, 1e-4);
  EXPECT_TRUE(hx->normal.isApprox(Vector3d(-1, 0, 0), 1e-9));
  EXPECT_NEAR(hx->point.x(), 10.0, 1e-4);
  const auto hz = w.castRay(from, from + Vector3d(0, 0, -30));
  ASSERT_TRUE(hz);
  EXPECT_NEAR(hz->distance_m, 1.0, 1e-4);
  EXPECT_TRUE(hz->normal.isApprox(Vector3d(0, 0, 1), 1e-9));
  EXPECT_FALSE(w.castRay(from, from + Vector3d(0.5, 0.5, 0.5)));  // too short to reach a wall

  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.2, 0.8);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    const Vector3d p{u(rng) * kRoom.x(), u(rng) * kRoom.y(), u(rng) * kRoom.z()};
    const Vector3d d = Vector3d{g(rng), g(rng), g(rng)}.normalized();
    double exact = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      if (d[k] > 0) exact = std::min(exact, (kRoom[k] - p[k]) / d[k]);
      if (d[k] < 0) exact = std::min(exact, -p[k] / d[k]);
    }
    const auto hit = w.castRay(p, p + 50.0 * d);
    ASSERT_TRUE(hit) << i;
    EXPECT_NEAR(hit->distance_m, exact, 1e-4) << i;
    EXPECT_LT(hit->normal.dot(d), 0.0) << i;  // seen from inside, walls face the ray
  }
}

TEST(MeshWorld, CastRaySphereMatchesBruteForce) {
  const TriangleMesh mesh = sphereRoom(5.0, 3);
  const MeshWorld w(mesh);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    const Vector3d p{u(rng), u(rng), u(rng)};
    const Vector3d d = Vector3d{g(rng), g(rng), g(rng)}.normalized();
    const auto hit = w.castRay(p, p + 20.0 * d);
    ASSERT_TRUE(hit) << i;
    EXPECT_NEAR(hit->distance_m, bruteRay(mesh, p, p + 20.0 * d), 1e-4) << i;
    EXPECT_NEAR(hit->point.norm(), 5.0, 0.1) << i;  // on the faceted sphere
  }
}

TEST(MeshWorld, ClearanceExactInBoxAndSphere) {
  const MeshWorld box(boxRoom(kRoom));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 1.3);
  for (int i = 0; i < 1000; ++i) {
    const Vector3d p{u(rng) * kRoom.x(), u(rng) * kRoom.y(), u(rng) * kRoom.z()};
    EXPECT_NEAR(box.clearance_m(p), boxDistance(kRoom, p), 1e-9) << p.transpose();
  }
  EXPECT_DOUBLE_EQ(box.clearance_m(Vector3d(5, 3, 2), 0.5), 0.5);  // nothing within 0.5 m
  EXPECT_NEAR(box.clearance_m(Vector3d(5, 3, 2), 2.5), 2.0, 1e-12);

  const TriangleMesh mesh = sphereRoom(5.0, 3);
  const MeshWorld sphere(mesh);
  std::uniform_real_distribution<double> v(-7.0, 7.0);
  for (int i = 0; i < 300; ++i) {
    const Vector3d p{v(rng), v(rng), v(rng)};
    EXPECT_NEAR(sphere.clearance_m(p), bruteClearance(mesh, p), 1e-9) << p.transpose();
  }
}

TEST(MeshWorld, InFreeSpace) {
  const MeshWorld box(boxRoom(kRoom));
  EXPECT_TRUE(box.inFreeSpace(Vector3d(5, 3, 2)));
  EXPECT_TRUE(box.inFreeSpace(Vector3d(0.01, 0.01, 0.01)));
  EXPECT_FALSE(box.inFreeSpace(Vector3d(-0.01, 3, 2)));
  EXPECT_FALSE(box.inFreeSpace(Vector3d(50, 3, 2)));
  EXPECT_FALSE(box.inFreeSpace(Vector3d(std::nan(""), 3, 2)));

  const MeshWorld sphere(sphereRoom(5.0, 3));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> v(-5.0, 5.0);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vector3d p{v(rng), v(rng), v(rng)};
    const double r = p.norm();
    if (r > 4.85 && r < 5.05) continue;  // between the facets and the true sphere
    ++checked;
    EXPECT_EQ(sphere.inFreeSpace(p), r < 4.85) << p.transpose();
  }
  EXPECT_GT(checked, 1000);
}

TEST(MeshWorld, SphereSweepFree) {
  const MeshWorld w(boxRoom(kRoom));
  const double r = 0.5;
  EXPECT_TRUE(w.sphereSweepFree({1, 1, 1}, {9, 5, 3}, r));
  EXPECT_TRUE(w.sphereSweepFree({1, 1, 1}, {1, 1, 1}, r));        // a point
  EXPECT_TRUE(w.sphereSweepFree({0.51, 3, 2}, {9.49, 3, 2}, r));  // just clear at both ends
  EXPECT_FALSE(w.sphereSweepFree({0.49, 3, 2}, {5, 3, 2}, r));    // grazes the x = 0 wall
  EXPECT_FALSE(w.sphereSweepFree({5, 3, 2}, {5, 3, 3.6}, r));     // reaches the ceiling
  EXPECT_FALSE(w.sphereSweepFree({5, 3, 2}, {15, 3, 2}, r));      // through the wall
  EXPECT_FALSE(w.sphereSweepFree({-5, 3, 2}, {-5, 4, 2}, r));     // all in rock
  EXPECT_FALSE(w.sphereSweepFree({1, 1, 1}, {9, 5, 3}, -1.0));    // bad radius
  // A segment parallel to a wall at distance exactly above / below the radius.
  EXPECT_TRUE(w.sphereSweepFree({1, 0.6, 2}, {9, 0.6, 2}, 0.59));
  EXPECT_FALSE(w.sphereSweepFree({1, 0.6, 2}, {9, 0.6, 2}, 0.61));
  EXPECT_NEAR(w.segmentClearance_m({1, 0.6, 2}, {9, 0.6, 2}), 0.6, 1e-12);
  EXPECT_NEAR(w.segmentClearance_m({1, 1, 1}, {9, 5, 3}), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(w.segmentClearance_m({3, 3, 2}, {4, 3, 2}, 0.5), 0.5);

  // Against the clearance of dense samples in a sphere: a sweep is free iff no sample is closer.
  const MeshWorld s(sphereRoom(5.0, 2));
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> v(-4.0, 4.0);
  for (int i = 0; i < 100; ++i) {
    const Vector3d a{v(rng), v(rng), v(rng)};
    const Vector3d b{v(rng), v(rng), v(rng)};
    double min_c = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 2000; ++k)
      min_c = std::min(min_c, s.clearance_m(a + (b - a) * k / 2000.0));
    const double seg = s.segmentClearance_m(a, b);
    EXPECT_LE(seg, min_c + 1e-9);
    EXPECT_GE(seg, min_c - 0.01 * (b - a).norm());
    if (min_c > 0.3) {
      EXPECT_EQ(s.sphereSweepFree(a, b, min_c - 0.02), s.inFreeSpace(a));
      EXPECT_FALSE(s.sphereSweepFree(a, b, min_c + 1e-6));
    }
  }
}

TEST(MeshWorld, ASegmentThroughAnOpeningIsNotFree) {
  // Straight through the tunnel between the U's arms: 1 m from the mesh, no triangle crossed,
  // but out of the free space from the tunnel's mouth at x = 2 on.
  const MeshWorld u(uDriftWithATunnel());
  const Vector3d a(1, 2, 2);
  const Vector3d b(11, 2, 2);
  EXPECT_TRUE(u.inFreeSpace(a));
  EXPECT_TRUE(u.inFreeSpace(b));
  EXPECT_FALSE(u.inFreeSpace(Vector3d(6, 2, 2)));
  EXPECT_NEAR(u.segmentClearance_m(a, b), 1.0, 1e-6);
  EXPECT_FALSE(u.sweepTouchesMesh(a, b, 0.5));
  EXPECT_FALSE(u.sphereSweepFree(a, b, 0.5));
  const auto out = u.firstPointOutside(a, b, 0.1);
  ASSERT_TRUE(out.has_value());
  EXPECT_GT(out->x(), 1.8);  // at the mouth, where |w| passes 1/2
  EXPECT_LT(out->x(), 2.4);
  EXPECT_NEAR(out->y(), 2.0, 1e-12);
  // Round the U the same sweep is free.
  EXPECT_TRUE(u.sphereSweepFree(a, {1, 6.5, 2}, 0.5));
  EXPECT_TRUE(u.sphereSweepFree({1, 6.5, 2}, {11, 6.5, 2}, 0.5));
  EXPECT_FALSE(u.firstPointOutside(a, {1, 6.5, 2}, 0.1).has_value());
  // Out of a region's box without meeting the mesh: both ends are asked.
  const MeshWorld capped(boxRoom(kRoom),
                         Eigen::AlignedBox3d(Vector3d(-1, -1, -1), Vector3d(20, 20, 3)));
  EXPECT_TRUE(capped.sphereSweepFree({5, 3, 1}, {5, 3, 2.4}, 0.5));
  EXPECT_FALSE(capped.sphereSweepFree({5, 3, 1}, {5, 3, 3.2}, 0.3));
  const auto up = capped.firstPointOutside({5, 3, 1}, {5, 3, 3.2}, 0.05);
  ASSERT_TRUE(up.has_value());
  EXPECT_GT(up->z(), 3.0);
  EXPECT_LT(up->z(), 3.06);
  // Bad input: the first point.
  EXPECT_TRUE(u.firstPointOutside(a, b, 0.0).has_value());
  EXPECT_TRUE(u.firstPointOutside(Vector3d(NAN, 0, 0), b, 0.1).has_value());
}

TEST(MeshWorld, ConcurrentQueriesMatchSerial) {
  const MeshWorld w(sphereRoom(5.0, 3));
  std::vector<Vector3d> origins;
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> v(-3.0, 3.0);
  for (int i = 0; i < 2000; ++i) origins.push_back(Vector3d{v(rng), v(rng), v(rng)});
  auto run = [&](std::size_t begin, std::size_t end, std::vector<double>& out) {
    for (std::size_t i = begin; i < end; ++i) {
      const auto hit = w.castRay(origins[i], origins[i] * 10.0 + Vector3d(0.1, 0.2, 0.3));
      out[i] = (hit ? hit->distance_m : -1.0) + w.clearance_m(origins[i]) +
               (w.inFreeSpace(origins[i]) ? 100.0 : 0.0);
    }
  };
  std::vector<double> serial(origins.size());
  std::vector<double> parallel(origins.size());
  run(0, origins.size(), serial);
  std::vector<std::thread> threads;
  const std::size_t n = 4;
  for (std::size_t t = 0; t < n; ++t) {
    threads.emplace_back(run, t * origins.size() / n, (t + 1) * origins.size() / n,
                         std::ref(parallel));
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(serial, parallel);
}

TEST(MeshWorld, MoveKeepsWorking) {
  MeshWorld a(boxRoom(kRoom));
  MeshWorld b = std::move(a);
  ASSERT_TRUE(b.castRay({5, 3, 2}, {5, 3, 20}));
  MeshWorld c(sphereRoom(2.0, 1));
  c = std::move(b);
  EXPECT_NEAR(c.clearance_m({5, 3, 2}), 2.0, 1e-12);
  btCollisionWorld::ClosestRayResultCallback cb(btVector3(5, 3, 2), btVector3(5, 3, 20));
  c.collisionWorld().rayTest(btVector3(5, 3, 2), btVector3(5, 3, 20), cb);
  ASSERT_TRUE(cb.hasHit());
  EXPECT_NEAR(cb.m_hitPointWorld.z(), 4.0, 1e-4);
}

TEST(MeshWorld, RejectsBadMeshes) {
  EXPECT_THROW(MeshWorld(TriangleMesh{}), InputError);
  TriangleMesh bad = boxRoom(kRoom);
  bad.triangles[3][1] = 8;
  EXPECT_THROW(MeshWorld{bad}, InputError);
  TriangleMesh nan = boxRoom(kRoom);
  nan.vertices[2].x() = std::nanf("");
  EXPECT_THROW(MeshWorld{nan}, InputError);
}

// ---- loading and saving ----------------------------------------------------------------------

TEST(LoadMesh, PlyRoundTripIsExactAndDeterministic) {
  const TriangleMesh m = sphereRoom(3.0, 2);
  savePly(m, "sphere_a.ply");
  savePly(m, "sphere_b.ply");
  std::ifstream fa("sphere_a.ply", std::ios::binary);
  std::ifstream fb("sphere_b.ply", std::ios::binary);
  const std::string a((std::istreambuf_iterator<char>(fa)), {});
  const std::string b((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.substr(0, 36), "ply\nformat binary_little_endian 1.0\n");
  const TriangleMesh back = loadMesh("sphere_a.ply");
  ASSERT_EQ(back.triangles.size(), m.triangles.size());
  ASSERT_EQ(back.vertices.size(), m.vertices.size());
  // Same triangles (as vertex positions) in the same order and winding.
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(back.vertices[back.triangles[i][k]], m.vertices[m.triangles[i][k]]);
    }
  }
  EXPECT_THROW(savePly(m, "no_such_dir/x.ply"), OutputError);
}

const char* kCubeObj = R"(# unit cube 0..1, faces towards the inside
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 2 3 4
f 5 8 7 6
f 1 5 6 2
f 2 6 7 3
f 3 7 8 4
f 4 8 5 1
)";

TEST(LoadMesh, ObjQuadsAreTriangulatedAndJoined) {
  const TriangleMesh m = loadMesh(writeFile("cube.obj", kCubeObj));
  EXPECT_EQ(m.triangles.size(), 12U);
  EXPECT_EQ(m.vertices.size(), 8U);
  EXPECT_TRUE(m.bounds().max().isApprox(Vector3d(1, 1, 1)));
  const MeshWorld w(m);
  EXPECT_TRUE(w.inFreeSpace({0.5, 0.5, 0.5}));
}

TEST(LoadMesh, StlAscii) {
  const std::string stl = R"(solid t
facet normal 0 0 1
 outer loop
  vertex 0 0 0
  vertex 2 0 0
  vertex 0 3 5
 endloop
endfacet
facet normal 0 0 1
 outer loop
  vertex 2 0 0
  vertex 2 3 0
  vertex 0 3 5
 endloop
endfacet
endsolid t
)";
  const TriangleMesh m = loadMesh(writeFile("two.stl", stl));
  EXPECT_EQ(m.triangles.size(), 2U);
  EXPECT_EQ(m.vertices.size(), 4U);  // identical vertices joined
  EXPECT_TRUE(m.bounds().max().isApprox(Vector3d(2, 3, 5)));
}

std::string dae(const std::string& unit, const std::string& up) {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="u" meter=")" +
         unit + R"("/><up_axis>)" + up + R"(</up_axis></asset>
  <library_geometries>
    <geometry id="g"><mesh>
      <source id="p"><float_array id="pa" count="9">0 0 0  100 0 0  0 200 300</float_array>
        <technique_common><accessor source="#pa" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n">
    <translate>10 0 0</translate>
    <instance_geometry url="#g"/>
  </node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
}

TEST(LoadMesh, ColladaUnitAndUpAxis) {
  // Centimetres, Z up: the file's (0,200,300) is (0,2,3) m, node translated by 10 cm in x.
  const TriangleMesh z = loadMesh(writeFile("z_up_cm.dae", dae("0.01", "Z_UP")));
  ASSERT_EQ(z.triangles.size(), 1U);
  EXPECT_TRUE(z.bounds().min().isApprox(Vector3d(0.1, 0, 0), 1e-6)) << z.bounds().min();
  EXPECT_TRUE(z.bounds().max().isApprox(Vector3d(1.1, 2, 3), 1e-6)) << z.bounds().max();
  // Y up: the file's y (200 cm) is our z, the file's z (300 cm) is our -y.
  const TriangleMesh y = loadMesh(writeFile("y_up_cm.dae", dae("0.01", "Y_UP")));
  ASSERT_EQ(y.triangles.size(), 1U);
  EXPECT_TRUE(y.bounds().min().isApprox(Vector3d(0.1, -3, 0), 1e-6)) << y.bounds().min();
  EXPECT_TRUE(y.bounds().max().isApprox(Vector3d(1.1, 0, 2), 1e-6)) << y.bounds().max();
  // Metres.
  const TriangleMesh m = loadMesh(writeFile("z_up_m.dae", dae("1", "Z_UP")));
  EXPECT_TRUE(m.bounds().max().isApprox(Vector3d(110, 200, 300), 1e-6)) << m.bounds().max();
}

void expectInputError(const std::string& path, const std::string& needle) {
  try {
    (void)loadMesh(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
  }
}

TEST(LoadMesh, Errors) {
  expectInputError("does_not_exist.ply", "not found");
  expectInputError(writeFile("garbage.ply", "ply\nthis is not a ply file\n"), "end_header");
  expectInputError(writeFile("empty.obj", ""), "");
  expectInputError(writeFile("no_faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), "");
  TriangleMesh nan = sphereRoom(1.0, 0);
  nan.vertices[4].y() = std::nanf("");
  savePly(nan, "nan.ply");
  expectInputError("nan.ply", "not finite");
  std::filesystem::create_directories("a_directory.ply");
  expectInputError("a_directory.ply", "directory");
  EXPECT_THROW((void)MeshWorld::load("does_not_exist.ply"), InputError);
}

TEST(MeshWorld, FreeSpaceHoldsInTheMiddleOfAnOpenDrift) {
  // A drift open at both ends: every point 0.9-1.1 m from the wall along it is free (the
  // five-ray vote of old failed here: rays out of the open ends found no wall to vote), points
  // in the rock around it and beyond its open ends are not.
  const MeshWorld world(test::tube(2.0, 40.0, 48, 80));
  for (double x = 1.0; x <= 39.0; x += 0.5) {
    for (double a = 0.0; a < 6.28; a += 0.7) {
      const double r = 0.9 + 0.2 * std::fmod(x * 7.0, 1.0);
      const Vector3d p(x, r * std::cos(a), r * std::sin(a));
      EXPECT_TRUE(world.inFreeSpace(p)) << p.transpose() << " w " << world.windingNumber(p);
    }
    EXPECT_FALSE(world.inFreeSpace(Vector3d(x, 0, 2.1)));  // in the rock, beyond the wall
  }
  EXPECT_FALSE(world.inFreeSpace(Vector3d(-0.5, 0, 0)));  // out of the bounds
  // Inside-out, the same: |w| > 1/2.
  const MeshWorld flipped(test::flipped(test::tube(2.0, 40.0, 48, 80)));
  EXPECT_TRUE(flipped.inFreeSpace(Vector3d(20, 0.5, -0.5)));
  EXPECT_NEAR(flipped.windingNumber(Vector3d(20, 0, 0)), -world.windingNumber(Vector3d(20, 0, 0)),
              1e-9);
}

TEST(MeshWorld, TheRegionClosesAnOpenMine) {
  const Eigen::AlignedBox3d region(Vector3d(5, -10, -1.5), Vector3d(35, 10, 10));
  const MeshWorld world(test::tube(2.0, 40.0, 48, 80), region);
  EXPECT_TRUE(world.hasRegion());
  EXPECT_TRUE(world.freeRegion().isApprox(
      Eigen::AlignedBox3d(Vector3d(5, -2, -1.5), Vector3d(35, 2, 2)), 1e-5));
  EXPECT_TRUE(world.inFreeSpace(Vector3d(20, 0, 0)));
  EXPECT_FALSE(world.inFreeSpace(Vector3d(3, 0, 0)));      // in the drift, outside the region
  EXPECT_FALSE(world.inFreeSpace(Vector3d(20, 0, -1.8)));  // below the region's floor
  EXPECT_FALSE(MeshWorld(test::tube(2.0, 40.0, 8, 4)).hasRegion());
  EXPECT_THROW(MeshWorld(test::tube(2.0, 40.0, 8, 4),
                         Eigen::AlignedBox3d(Vector3d(1, 1, 1), Vector3d(0, 0, 0))),
               InputError);
}

TEST(MeshWorld, SweepTouchesMeshIsTheContactTestAlone) {
  const MeshWorld world(test::tube(2.0, 40.0, 48, 80));
  // Out of the open end without touching: no contact (that is leaving, not touching).
  EXPECT_FALSE(world.sweepTouchesMesh(Vector3d(38, 0, 0), Vector3d(45, 0, 0), 0.4));
  EXPECT_FALSE(world.sphereSweepFree(Vector3d(45, 0, 0), Vector3d(38, 0, 0), 0.4));
  // Through the wall: contact.
  EXPECT_TRUE(world.sweepTouchesMesh(Vector3d(20, 0, 0), Vector3d(20, 0, 3), 0.1));
  EXPECT_TRUE(world.sweepTouchesMesh(Vector3d(20, 0, 1.7), Vector3d(21, 0, 1.7), 0.4));
}

TEST(MeshWorld, SolidBodiesInOpenSpaceWithARegion) {
  // A pillar standing on nothing, wound outwards (facing the free space around it), in a region.
  const TriangleMesh pillar =
      test::flipped(test::gridBoxRoom(Vector3d(4, 4, 0), Vector3d(6, 6, 3), 2));
  const Eigen::AlignedBox3d region(Vector3d(0, 0, 0), Vector3d(10, 10, 3));
  const MeshWorld world(pillar, region, MeshEncloses::kRock);
  EXPECT_TRUE(world.freeRegion().isApprox(region));
  EXPECT_TRUE(world.inFreeSpace(Vector3d(2, 2, 1.5)));
  EXPECT_FALSE(world.inFreeSpace(Vector3d(5, 5, 1.5)));  // in the pillar
  EXPECT_FALSE(world.inFreeSpace(Vector3d(2, 2, 3.5)));  // above the region
  // The same mesh read as a cavity is free only inside the pillar.
  const MeshWorld cavity(pillar);
  EXPECT_TRUE(cavity.inFreeSpace(Vector3d(5, 5, 1.5)));
}

}  // namespace
}  // namespace rope::sim
