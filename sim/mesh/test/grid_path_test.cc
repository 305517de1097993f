#include "rope/sim/mesh/grid_path.h"

#include "rope/sim/core/errors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace rope::sim {
namespace {

using Eigen::Vector3d;

// A closed prism room: a counter-clockwise polygon (given with its triangulation) from z = 0 to
// z = height, every triangle facing the inside.
TriangleMesh prism(const std::vector<Eigen::Vector2d>& poly,
                   const std::vector<Eigen::Vector3i>& fan, double height, TriangleMesh mesh = {}) {
  const int base = static_cast<int>(mesh.vertices.size());
  const int n = static_cast<int>(poly.size());
  for (const auto& p : poly) mesh.vertices.emplace_back(p.x(), p.y(), 0.0F);
  for (const auto& p : poly) mesh.vertices.emplace_back(p.x(), p.y(), static_cast<float>(height));
  for (const auto& t : fan) {
    mesh.triangles.emplace_back(base + t[0], base + t[1], base + t[2]);              // floor, up
    mesh.triangles.emplace_back(base + n + t[0], base + n + t[2], base + n + t[1]);  // roof, down
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    // Wall i -> j of a CCW polygon: the inside is on the left.
    mesh.triangles.emplace_back(base + i, base + n + j, base + j);
    mesh.triangles.emplace_back(base + i, base + n + i, base + n + j);
  }
  return mesh;
}

TriangleMesh lCorridor() {
  return prism({{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}},
               {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}}, 3.0);
}

// Shortest path for a disc of radius r wrapped around the corner c, in the plane, when the rock
// lies inside the smaller angle P-c-G (so the path goes round the reflex side).
double aroundCorner(const Eigen::Vector2d& p, const Eigen::Vector2d& g, const Eigen::Vector2d& c,
                    double r) {
  const double dp = (p - c).norm();
  const double dg = (g - c).norm();
  const double angle = 2.0 * M_PI - std::acos((p - c).normalized().dot((g - c).normalized()));
  const double arc = angle - std::acos(r / dp) - std::acos(r / dg);
  return std::sqrt(dp * dp - r * r) + std::sqrt(dg * dg - r * r) + r * arc;
}

TEST(GridPath, PrismIsClosedAndFacesInside) {
  const TriangleMesh m = lCorridor();
  EXPECT_TRUE(analyseTopology(m).closed());
  EXPECT_NEAR(enclosedVolume_m3(m), (40.0 + 24.0) * 3.0, 1e-9);
  const MeshWorld w(m);
  EXPECT_TRUE(w.inFreeSpace({2, 9, 1.5}));
  EXPECT_FALSE(w.inFreeSpace({6, 6, 1.5}));
}

TEST(GridPath, StraightLineWhenInSight) {
  const MeshWorld w(lCorridor());
  const GridPath p = shortestPath(w, {1, 1, 1.5}, {9, 3, 1.5}, 0.5, 0.25);
  ASSERT_TRUE(p.found);
  EXPECT_EQ(p.points.size(), 2U);
  EXPECT_DOUBLE_EQ(p.length_m, std::hypot(8.0, 2.0));
}

TEST(GridPath, LCorridorWithinPointTwoPercentOfTheAnalyticOptimum) {
  const MeshWorld w(lCorridor());
  const double r = 0.5;
  const Vector3d start(9, 2, 1.5);
  const Vector3d goal(2, 9, 1.5);
  const double optimum = aroundCorner({9, 2}, {2, 9}, {4, 4}, r);
  for (double cell : {0.25, 0.2}) {
    std::vector<Vector3d> pts;
    const double len = shortestPathLength(w, start, goal, r, cell, &pts);
    EXPECT_GE(len, optimum - 1e-9) << cell;
    EXPECT_LE(len, optimum * 1.002) << cell << ": " << len << " vs " << optimum;
    std::printf("[ path     ] cell %.2f: %.4f m, optimum %.4f m\n", cell, len, optimum);
    ASSERT_GE(pts.size(), 3U);
    EXPECT_EQ(pts.front(), start);
    EXPECT_EQ(pts.back(), goal);
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      EXPECT_TRUE(w.sphereSweepFree(pts[i], pts[i + 1], r)) << i;
    }
  }
}

TEST(GridPath, DisconnectedRoomsHaveNoPath) {
  TriangleMesh two = prism({{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{0, 1, 2}, {0, 2, 3}}, 3.0);
  two = prism({{6, 0}, {10, 0}, {10, 4}, {6, 4}}, {{0, 1, 2}, {0, 2, 3}}, 3.0, two);
  const MeshWorld w(two);
  const GridPath p = shortestPath(w, {2, 2, 1.5}, {8, 2, 1.5}, 0.5, 0.25);
  EXPECT_FALSE(p.found);
  EXPECT_TRUE(std::isinf(shortestPathLength(w, {2, 2, 1.5}, {8, 2, 1.5}, 0.5, 0.25)));
}

TEST(GridPath, BadInput) {
  const MeshWorld w(lCorridor());
  auto field = [&](const Vector3d& s, const Vector3d& g, double r, double cell) {
    try {
      (void)shortestPath(w, s, g, r, cell);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  EXPECT_EQ(field({6, 6, 1.5}, {2, 9, 1.5}, 0.5, 0.25), "start");  // in rock
  EXPECT_EQ(field({9, 2, 1.5}, {2, 9, 0.2}, 0.5, 0.25), "goal");   // too close to the floor
  EXPECT_EQ(field({9, 2, 1.5}, {2, 9, 1.5}, 0.5, 0.0), "cell_m");
  EXPECT_EQ(field({9, 2, 1.5}, {2, 9, 1.5}, -1.0, 0.25), "clearance_m");
  EXPECT_EQ(field({std::nan(""), 2, 1.5}, {2, 9, 1.5}, 0.5, 0.25), "start");
}

}  // namespace
}  // namespace rope::sim
