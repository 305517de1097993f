// Closed-loop regressions: env1, env2 and env3 flown home with fixed seeds, checked against the
// true mesh, the world's return-length range and best-known cost, and golden renders.
#include "fly_outputs.h"

#include "golden.h"
#include "rope/planner_ompl/planner_registry.h"
#include "rope/render/renderer.h"
#include "rope/sim/flight/flight.h"
#include "rope/sim/scenario/scenario.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace rope::sim {
namespace {

struct WorldCase {
  std::string name;
  double min_return_m;  // the paper's range for the return path
  double max_return_m;
  std::uint64_t seed;
  double above_best_ratio;  // the first return plan's cost may exceed the best-known by this
};

std::ostream& operator<<(std::ostream& os, const WorldCase& c) { return os << c.name; }

double bestKnownCost(const std::string& world) {
  const std::string path = std::string(ROPE_SOURCE_DIR) + "/worlds/best_known/" + world + ".json";
  std::ifstream in(path);
  if (!in) return 0.0;
  const nlohmann::json j = nlohmann::json::parse(in);
  return j.at("cost_m").get<double>();
}

// Counts pixels close to a colour.
int countColor(const render::Image& img, render::Color c, int tolerance = 40) {
  int n = 0;
  const int r = static_cast<int>(c.r * 255), g = static_cast<int>(c.g * 255),
            b = static_cast<int>(c.b * 255);
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      const auto* p = img.at(x, y);
      if (std::abs(p[0] - r) <= tolerance && std::abs(p[1] - g) <= tolerance &&
          std::abs(p[2] - b) <= tolerance) {
        ++n;
      }
    }
  }
  return n;
}

class FlyRegression : public ::testing::TestWithParam<WorldCase> {};

TEST_P(FlyRegression, FliesHomeWithoutContactNearTheBestKnownCost) {
  const WorldCase& c = GetParam();
  const std::string yaml = std::string(ROPE_SOURCE_DIR) + "/worlds/" + c.name + ".yaml";
  LoadedScenario loaded = loadScenarioWithWorld(yaml);
  Scenario& scenario = loaded.scenario;
  scenario.planner.seed = c.seed;
  // The scenario's planner (planner.name): each committed world names the default rrt-rope.
  auto planner = planner::makePlanner(scenario.planner.name, {scenario.planner.delta_m, c.seed});
  FlightOptions options;
  options.seed = c.seed;
  options.plan_time_limit_s = scenario.planner.time_limit_s;
  Flight flight(scenario, loaded.world, *planner, options);
  CloudAccumulator cloud(scenario.map.resolution_m);
  const FlightReport report = flight.run({}, [&](const Sweep& s) { cloud.add(s); });
  const LidarCloud accumulated = cloud.result();

  EXPECT_TRUE(report.success) << report.failure;
  EXPECT_EQ(report.collisions, 0);
  EXPECT_GE(report.min_clearance_m, scenario.uav.radius_m);
  ASSERT_FALSE(report.plans.empty());
  const auto& first = report.plans.front().result;
  ASSERT_EQ(first.status, planner::PlannerStatus::kExact);
  const double cost = first.stats.cost_m;
  EXPECT_GE(cost, c.min_return_m);
  EXPECT_LE(cost, c.max_return_m);
  const double best = bestKnownCost(c.name);
  ASSERT_GT(best, 0.0) << "no best-known cost in worlds/best_known/" << c.name << ".json";
  EXPECT_LE(cost, c.above_best_ratio * best) << "best known " << best << " m";
  // The best-known was measured on rope_map's map (worlds/maps), not on the flight's own map, so
  // a flight may do slightly better; far better means the checker or the maps changed.
  EXPECT_GE(cost, 0.98 * best) << "far below the best known: rerun rope_bench_planner "
                                  "--update-best-known (worlds/best_known/README.md)";

  // The outputs, written under the build tree.
  const std::string out = std::string(ROPE_BINARY_DIR) + "/test_output/fly_regression/" + c.name;
  std::filesystem::create_directories(out);
  FlyRun run{scenario, loaded.world,          *planner, flight, report, accumulated,
             out,      scenario.planner.name, yaml};
  writeFlightOutputs(run, false);
  for (const char* f : {"metrics.json", "path.csv", "trajectory.csv", "map.bt", "cloud.pcd"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  }

  // Renders: each view matches its golden; and each layer, drawn alone over the stope, shows in
  // its own colour (in the full view the trees lie under the paths, which follow tree edges).
  render::RenderOptions ropt;
  ropt.width_px = 800;
  ropt.height_px = 600;
  render::Renderer renderer(ropt);
  const render::Scene scene = flightScene(run, false);
  for (const auto preset :
       {render::CameraPreset::kSide, render::CameraPreset::kTop, render::CameraPreset::kOblique}) {
    const render::Image image = renderer.render(scene, preset);
    const std::string view = c.name + "_" + render::toString(preset);
    EXPECT_GT(countColor(image, render::colors::kStope, 60), 5000) << view << ": stope";
    EXPECT_GT(countColor(image, render::colors::kRopePath, 30), 50) << view << ": rope path";
    const render::test::GoldenTolerance tol{4.0, 48, 0.03};
    EXPECT_TRUE(render::test::compareToGolden(image, view, tol,
                                              std::string(ROPE_SOURCE_DIR) + "/tests/golden"));
  }
  const struct {
    const char* layer;
    render::Color color;
  } layers[] = {
      {"tree_a", render::colors::kTreeA},     {"tree_b", render::colors::kTreeB},
      {"raw_path", render::colors::kRawPath}, {"rope_path", render::colors::kRopePath},
      {"home", render::colors::kHome},        {"mission_end", render::colors::kMissionEnd}};
  for (const auto& l : layers) {
    render::Scene alone = scene;
    for (const auto& other : layers) alone.setVisible(other.layer, other.layer == l.layer);
    const render::Image image = renderer.render(alone, render::CameraPreset::kOblique);
    EXPECT_GT(countColor(image, l.color, 30), 8) << c.name << ": layer " << l.layer;
  }
}

INSTANTIATE_TEST_SUITE_P(Worlds, FlyRegression,
                         // env3's doors and columns give several corridors home; on the flight's
                         // own map rrt-rope-fast mostly took a longer one (seeds 1-6: 45.53-47.08
                         // m). The default rrt-rope gave 45.05-45.54 m against the committed
                         // map's best-known 44.889 m (0.36-1.46% above; seed 2 0.36%).
                         ::testing::Values(WorldCase{"env1", 30.0, 40.0, 1, 1.03},
                                           WorldCase{"env2", 20.0, 30.0, 1, 1.03},
                                           WorldCase{"env3", 40.0, 50.0, 2, 1.015}),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace rope::sim
