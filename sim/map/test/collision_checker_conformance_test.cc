// The collision-checker conformance suite (planner/test/checker_conformance.h) on the
// simulation's checkers: the PlanningMap over an OctoMap, and the ground truth, the mesh in its
// Bullet world (MeshWorld), seen as a checker for a UAV sphere.

#include "checker_conformance.h"
#include "rope/sim/testing/test_meshes.h"

#include "rope/sim/mesh/mesh_world.h"
#include "rope/sim/map/planning_map.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <memory>
#include <utility>
#include <vector>

namespace rope::sim {
namespace {

using planner::Bounds;
using planner::CollisionChecker;
using planner::Vec3;
using planner::test::CheckerCase;
using planner::test::CheckerConformance;
using planner::test::ConformanceOptions;

// The ground-truth MeshWorld as a checker for a sphere of radius_m: free where the centre is in
// the free space and the sphere clear of the mesh; segments by the exact swept-sphere test that
// judges every flight; clearance the exact distance to the mesh and to the free region's faces,
// minus the radius.
class MeshChecker final : public CollisionChecker {
 public:
  MeshChecker(MeshWorld world, double radius_m) : world_(std::move(world)), radius_m_(radius_m) {
    const Eigen::AlignedBox3d r = world_.freeRegion();
    bounds_ = Bounds{r.min(), r.max()};
  }
  [[nodiscard]] Bounds bounds() const override { return bounds_; }
  [[nodiscard]] bool isFree(const Vec3& p) const override { return clearance_m(p) > 0.0; }
  [[nodiscard]] bool isSegmentFree(const Vec3& a, const Vec3& b) const override {
    return isFree(a) && isFree(b) && world_.sphereSweepFree(a, b, radius_m_);
  }
  [[nodiscard]] double clearance_m(const Vec3& p) const override {
    if (!bounds_.contains(p) || !world_.inFreeSpace(p)) return 0.0;
    const Vec3 to_faces = (p - bounds_.min_m).cwiseMin(bounds_.max_m - p);
    return std::min(world_.clearance_m(p), to_faces.minCoeff()) - radius_m_;
  }

 private:
  MeshWorld world_;
  double radius_m_;
  Bounds bounds_;
};

// A room 8 x 6 x 4 m with a floating block and a thin floating slab (closed boxes, each facing
// the free space).
std::shared_ptr<const CollisionChecker> meshRoom() {
  TriangleMesh m;
  addBox(m, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(8, 6, 4), true);
  addBox(m, Eigen::Vector3d(2, 2, 1), Eigen::Vector3d(4, 4, 3), false);
  addBox(m, Eigen::Vector3d(6, 0.5, 0.5), Eigen::Vector3d(6.3, 5.5, 3.5), false);
  return std::make_shared<MeshChecker>(MeshWorld(std::move(m)), 0.25);
}

// An OctoMap of a 6.4 m cube of known free voxels (0.2 m) with an occupied wall x in [3, 3.2]
// pierced by a 1.2 m window, and an occupied block; inflated by 0.3 + 0.35 m.
std::shared_ptr<const CollisionChecker> planningMap(bool unknown_is_blocked) {
  octomap::OcTree tree(0.2);
  const int n = 32;
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const double x = 0.2 * i + 0.1;
        const double y = 0.2 * j + 0.1;
        const double z = 0.2 * k + 0.1;
        const bool wall = x > 3.0 && x < 3.2 && !(y > 2.4 && y < 3.6 && z > 2.4 && z < 3.6);
        const bool block = x > 4.4 && x < 5.2 && y > 0.8 && y < 2.0 && z < 4.0;
        const bool unknown = i == 8 && j == 20;  // a column never seen
        if (unknown) continue;
        tree.updateNode(octomap::point3d(x, y, z), wall || block, false);
      }
    }
  }
  PlanningMapOptions o;
  o.radius_m = 0.3;
  o.margin_m = 0.35;
  o.unknown_is_blocked = unknown_is_blocked;
  return std::make_shared<PlanningMap>(tree, o);
}

std::vector<CheckerCase> simCheckers() {
  ConformanceOptions mesh;
  mesh.exact_clearance = true;
  mesh.points = 600;
  mesh.segments = 600;
  mesh.sample_step_m = 0.02;
  ConformanceOptions map;
  map.segments = 1000;
  map.blocked_radius = true;
  return {{"mesh_world_room", meshRoom, mesh},
          {"planning_map", [] { return planningMap(true); }, map},
          {"planning_map_unknown_free", [] { return planningMap(false); }, map}};
}

INSTANTIATE_TEST_SUITE_P(SimCheckers, CheckerConformance, ::testing::ValuesIn(simCheckers()),
                         [](const ::testing::TestParamInfo<CheckerCase>& info) {
                           return info.param.name;
                         });

}  // namespace
}  // namespace rope::sim
