// The hierarchical winding number against the exact sum (brute force over every triangle) on
// closed, open and mis-wound meshes, and the exact sum against analytic values.
#include "rope/sim/mesh/winding_number.h"

#include "rope/sim/testing/mesh_shapes.h"
#include "rope/sim/mesh/mesh_inspection.h"
#include "rope/sim/mesh/mesh_options.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace rope::sim {
namespace {

using Eigen::Vector3d;

std::vector<Vector3d> randomPoints(const Vector3d& lo, const Vector3d& hi, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vector3d> out;
  for (int i = 0; i < n; ++i) {
    out.push_back(lo + (hi - lo).cwiseProduct(Vector3d{u(rng), u(rng), u(rng)}));
  }
  return out;
}

// Fast against exact at every point; returns the largest difference.
double maxError(const TriangleMesh& mesh, const std::vector<Vector3d>& points, double beta) {
  const FastWindingNumber fast(mesh, beta);
  double worst = 0.0;
  for (const auto& p : points)
    worst = std::max(worst, std::abs(fast(p) - windingNumberExact(mesh, p)));
  return worst;
}

TEST(WindingNumber, SolidAngleOfAnOctantIsHalfPi) {
  // The triangle (1,0,0) (0,1,0) (0,0,1) covers one octant seen from the origin: 4 pi / 8.
  const double omega =
      solidAngle(Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(0, 0, 1), Vector3d::Zero());
  EXPECT_NEAR(std::abs(omega), std::numbers::pi / 2.0, 1e-12);
  // Its normal (1,1,1) points away from the origin: the origin sees its back, positive.
  EXPECT_GT(omega, 0.0);
  EXPECT_NEAR(solidAngle(Vector3d(1, 0, 0), Vector3d(0, 0, 1), Vector3d(0, 1, 0), Vector3d::Zero()),
              -omega, 1e-12);
}

TEST(WindingNumber, ExactIsOneInsideAndZeroOutsideAClosedRoom) {
  const TriangleMesh room = test::gridBoxRoom(Vector3d(0, 0, 0), Vector3d(4, 3, 2), 3);
  EXPECT_NEAR(windingNumberExact(room, Vector3d(1, 1, 1)), 1.0, 1e-9);
  EXPECT_NEAR(windingNumberExact(room, Vector3d(3.9, 0.1, 1.9)), 1.0, 1e-9);
  EXPECT_NEAR(windingNumberExact(room, Vector3d(5, 1, 1)), 0.0, 1e-9);
  EXPECT_NEAR(windingNumberExact(room, Vector3d(-30, 20, 9)), 0.0, 1e-9);
  // Inside-out: -1 in the room.
  EXPECT_NEAR(windingNumberExact(test::flipped(room), Vector3d(1, 1, 1)), -1.0, 1e-9);
}

TEST(WindingNumber, ExactIsOneHalfAtTheCentreOfAHalfRoom) {
  // A cube without its top face, seen from the centre: five of six faces, 5/6.
  const TriangleMesh open = test::gridBoxRoom(Vector3d(-1, -1, -1), Vector3d(1, 1, 1), 2, 32u);
  EXPECT_NEAR(windingNumberExact(open, Vector3d::Zero()), 5.0 / 6.0, 1e-9);
}

TEST(WindingNumber, FastMatchesExactOnAClosedRoom) {
  const TriangleMesh room = test::gridBoxRoom(Vector3d(0, 0, 0), Vector3d(10, 6, 4), 12);
  const auto pts = randomPoints(Vector3d(-5, -5, -5), Vector3d(15, 11, 9), 400, 1);
  EXPECT_LT(maxError(room, pts, 2.0), 3e-2);
  EXPECT_LT(maxError(room, pts, 4.0), 3e-3);
}

TEST(WindingNumber, FastMatchesExactOnAnOpenTube) {
  // Open at both ends and without a roof over 10 < x < 20: points inside, near the openings, in
  // the roofless stretch and outside.
  const TriangleMesh t = test::tube(2.0, 30.0, 32, 60, {10.0, 20.0});
  const auto pts = randomPoints(Vector3d(-3, -3, -3), Vector3d(33, 3, 3), 600, 2);
  EXPECT_LT(maxError(t, pts, 2.0), 3e-2);
  EXPECT_LT(maxError(t, pts, 4.0), 5e-3);
  const FastWindingNumber fast(t);
  // Inside the tube the surface wraps the point almost fully: the open end 4 m away and the
  // roofless stretch 6 m away take little.
  EXPECT_GT(fast(Vector3d(4, 0, 0)), 0.85);
  // Just outside an open end, below one half; far outside, 0.
  EXPECT_LT(fast(Vector3d(-1.0, 0, 0)), 0.5);
  EXPECT_NEAR(fast(Vector3d(-40, 0, 0)), 0.0, 1e-3);
  // Above the axis in the roofless stretch, less than half the directions meet the tube.
  EXPECT_LT(fast(Vector3d(15, 0, 1.0)), 0.5);
}

TEST(WindingNumber, FastMatchesExactOnAMisWoundMeshAndOrientingRestoresIt) {
  TriangleMesh room = test::gridBoxRoom(Vector3d(0, 0, 0), Vector3d(8, 8, 4), 8);
  std::mt19937 rng(3);
  for (auto& t : room.triangles) {
    if (rng() % 4 == 0) std::swap(t[1], t[2]);  // a quarter turned round
  }
  const auto pts = randomPoints(Vector3d(-2, -2, -2), Vector3d(10, 10, 6), 300, 4);
  EXPECT_LT(maxError(room, pts, 2.0), 3e-2);
  // Mis-wound, the inside reads about 1/2: orientation has to come first.
  EXPECT_LT(std::abs(windingNumberExact(room, Vector3d(4, 4, 2))), 0.8);
  MeshOptions o;
  o.flip_winding = FlipWinding::kAuto;
  MeshOptionsReport report;
  const TriangleMesh fixed = applyMeshOptions(room, o, {Vector3d(4, 4, 2)}, &report);
  EXPECT_GT(report.reoriented_triangles, 0u);
  EXPECT_EQ(analyseTopology(fixed).inconsistent_edges, 0u);
  EXPECT_NEAR(windingNumberExact(fixed, Vector3d(4, 4, 2)), 1.0, 1e-6);
  EXPECT_NEAR(windingNumberExact(fixed, Vector3d(9, 4, 2)), 0.0, 1e-6);
}

TEST(WindingNumber, FastIsExactForNearPointsAndEmptyMeshes) {
  const TriangleMesh room = test::gridBoxRoom(Vector3d(0, 0, 0), Vector3d(2, 2, 2), 4);
  const FastWindingNumber fast(room);
  // 1 mm from a wall: the near nodes are summed exactly.
  EXPECT_NEAR(fast(Vector3d(0.001, 1, 1)), 1.0, 1e-2);
  EXPECT_NEAR(fast(Vector3d(-0.001, 1, 1)), 0.0, 1e-2);
  EXPECT_EQ(FastWindingNumber(TriangleMesh{})(Vector3d::Zero()), 0.0);
  EXPECT_THROW(FastWindingNumber(room, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace rope::sim
