#include "fly_outputs.h"

#include "fly_format.h"

#include "viewer_assets.h"

#include "rope/render/camera.h"
#include "rope/render/image.h"
#include "rope/render/renderer.h"
#include "rope/render/report.h"
#include "rope/sim/core/atomic_file.h"
#include "rope/sim/core/errors.h"

#include <chrono>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

namespace rope::sim {
namespace {

using fly::deltaText;
using fly::firstPlan;
using fly::fixed;
using fly::join;

void writeCsv(const std::string& path, const std::string& header,
              const std::function<void(std::ostream&)>& rows) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out << header << '\n' << std::setprecision(9);
    rows(out);
  });
}

// render::savePng through a temporary, its failures as OutputError.
void savePngAtomically(const render::Image& image, const std::string& path) {
  writeFileAtomicallyByName(path, [&](const std::string& temp) {
    try {
      render::savePng(image, temp);
    } catch (const std::exception& e) {
      throw OutputError(path, e.what());
    }
    return true;
  });
}

// trajectory.csv, path.csv (when the first plan is exact), map.bt and cloud.pcd.
void writeTables(const FlyRun& run) {
  const FlightReport& r = run.report;
  writeCsv(join(run.out_dir, "trajectory.csv"), "t,x,y,z", [&](std::ostream& out) {
    for (const auto& s : r.trajectory) {
      out << s.time_s << ',' << s.position.x() << ',' << s.position.y() << ',' << s.position.z()
          << '\n';
    }
  });
  const PlanAttempt* plan = firstPlan(r);
  const std::string path_csv = join(run.out_dir, "path.csv");
  if (plan != nullptr && plan->result.status == planner::PlannerStatus::kExact) {
    writeCsv(path_csv, "x,y,z", [&](std::ostream& out) {
      for (const auto& p : plan->result.path) out << p.x() << ',' << p.y() << ',' << p.z() << '\n';
    });
  } else {
    removeStaleOutputs(run.out_dir, {"path.csv"});
  }
  run.flight.mapper().save(join(run.out_dir, "map.bt"));

  if (!run.cloud.empty()) savePcd(run.cloud, join(run.out_dir, "cloud.pcd"));
}

void writeMetrics(const std::string& dir, const nlohmann::json& metrics) {
  writeFileAtomically(join(dir, "metrics.json"),
                      [&](std::ostream& out) { out << metrics.dump(2) << '\n'; });
}

// scene.glb and viewer.html; the glb is freed before the renders.
void writeSceneFiles(const FlyRun& run, const nlohmann::json& metrics) {
  const std::vector<std::uint8_t> glb = flightGlb(run);
  writeFileAtomically(join(run.out_dir, "scene.glb"), [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(glb.data()), static_cast<std::streamsize>(glb.size()));
  });
  if (viewer_assets::available()) {
    // Cut before the file is opened: a template lacking a marker leaves no viewer.html.
    const auto text = fly::viewerTemplate();
    writeFileAtomically(join(run.out_dir, "viewer.html"),
                        [&](std::ostream& out) { fly::writeViewerHtml(out, text, glb, metrics); });
  } else {
    removeStaleOutputs(run.out_dir, {"viewer.html"});
    std::cerr << "rope_fly: warning: no viewer.html: this build found no three.js "
                 "(libjs-three)\n";
  }
}

// render_<slot>.png for each planned view and render_map.png, each with the mesh's credit.
std::vector<render::ReportView> renderViews(const FlyRun& run, render::Renderer& renderer,
                                            const FlightViews& fv, const std::string& credit) {
  std::vector<render::ReportView> views;
  for (const render::PlannedView& v : fv.plan.views) {
    render::Image image = renderer.render(fv.scene, v.camera);
    render::stampCredit(image, credit);
    savePngAtomically(image, join(run.out_dir, "render_" + v.slot + ".png"));
    views.push_back({v.caption, std::move(image)});
  }
  render::Image map_image = renderer.render(fv.map_scene, fv.plan.map.camera);
  render::stampCredit(map_image, credit);
  savePngAtomically(map_image, join(run.out_dir, "render_map.png"));
  views.push_back({fv.plan.map.caption, std::move(map_image)});
  return views;
}

// The report's lines of figures; the render time is taken as the last lines are written.
std::vector<render::ReportLine> reportLines(const FlyRun& run, const nlohmann::json& j,
                                            const FlightViews& fv,
                                            std::chrono::steady_clock::time_point t0) {
  const FlightReport& r = run.report;
  std::vector<render::ReportLine> lines;
  lines.push_back({"world", j["world"].get<std::string>()});
  lines.push_back({"result", r.success ? "landed at home" : "FAILED (metrics.json: failure)"});
  lines.push_back({"planner", run.planner_name});
  lines.push_back({"seed", std::to_string(run.scenario.planner.seed)});
  lines.push_back({"delta", deltaText(run, firstPlan(r))});
  lines.push_back({"return path cost", fixed(j["path_cost_m"].get<double>(), 2) + " m"});
  if (j.contains("cost_above_best_known")) {
    lines.push_back(
        {"above best known", fixed(100.0 * j["cost_above_best_known"].get<double>(), 2) + " %"});
  }
  lines.push_back({"first path cost", fixed(j["path_cost_found_m"].get<double>(), 2) + " m"});
  lines.push_back({"find / shorten", fixed(1e3 * j["plan_find_s"].get<double>(), 2) + " / " +
                                         fixed(1e3 * j["plan_shorten_s"].get<double>(), 2) +
                                         " ms"});
  lines.push_back({"replans", std::to_string(r.replans)});
  lines.push_back({"min clearance", fixed(j["min_clearance_m"].get<double>(), 3) + " m (radius " +
                                        fixed(run.scenario.uav.radius_m, 2) + " m)"});
  lines.push_back({"contacts", std::to_string(r.collisions)});
  lines.push_back({"flown home", fixed(r.return_length_m, 2) + " m"});
  lines.push_back({"mission time", fixed(r.flight_time_s, 1) + " s simulated, " +
                                       fixed(r.timing.wall_s, 1) + " s wall"});
  lines.push_back({"map", fixed(j["map"]["resolution_m"].get<double>(), 2) + " m, " +
                              std::to_string(r.sweeps) + " sweeps"});
  const Eigen::Vector3d world_size = run.world.mesh().bounds().sizes();
  lines.push_back({"world shape", render::toString(fv.plan.shape) + ", " +
                                      fixed(world_size.x(), 0) + " x " + fixed(world_size.y(), 0) +
                                      " x " + fixed(world_size.z(), 0) + " m"});
  const double render_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The map insertion runs beside the lidar: the line says the two times overlap.
  lines.push_back(render::lidarMapWallLine(r.timing.lidar_s, r.timing.mapping_s));
  lines.push_back({"wall: plan / render", fixed(r.timing.planning_s + r.timing.planning_map_s, 2) +
                                              " / " + fixed(render_s, 1) + " s"});
  return lines;
}

}  // namespace

void checkHomeOverride(const MeshWorld& world, const Scenario& scenario,
                       const Eigen::Vector3d& home) {
  const std::string value = fly::xyz(home);
  if (!world.bounds().contains(home)) {
    throw InputError("", "--home", value, "is outside the mesh bounds");
  }
  if (!world.inFreeSpace(home)) throw InputError("", "--home", value, "is inside the rock");
  const double c = world.clearance_m(home);
  if (c < scenario.clearance_m()) {
    throw InputError("", "--home", value,
                     "is " + fixed(c, 3) +
                         " m from the mesh, closer than the UAV radius plus "
                         "margin (" +
                         fixed(scenario.clearance_m(), 3) + " m)");
  }
}

void writeFlightOutputs(const FlyRun& run, bool render_images) {
  writeTables(run);
  nlohmann::json metrics = flightMetrics(run);
  writeMetrics(run.out_dir, metrics);
  writeSceneFiles(run, metrics);
  if (!render_images) return;

  const auto t0 = std::chrono::steady_clock::now();
  render::Renderer renderer;
  const FlightViews fv = flightViews(
      run, static_cast<double>(renderer.options().width_px) / renderer.options().height_px);
  // A public mesh is credited on every image that shows it (meshes/README.md).
  const std::string credit = meshCredit(run.scenario.mesh);
  std::vector<render::ReportView> views = renderViews(run, renderer, fv, credit);
  std::vector<render::ReportLine> lines = reportLines(run, metrics, fv, t0);
  render::Report sheet;
  sheet.title = "rope: return to home, " + metrics["world"].get<std::string>();
  sheet.views = std::move(views);
  sheet.lines = std::move(lines);
  sheet.legend = render::fig4Legend();
  sheet.legend.push_back({"flown trajectory", render::colors::kTrajectory});
  render::Image report = render::composeReport(sheet);
  render::stampCredit(report, credit, 22.0);
  savePngAtomically(report, join(run.out_dir, "report.png"));
  metrics["timing_s"]["render"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  writeMetrics(run.out_dir, metrics);
}

void removeFlightOutputs(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return;
  removeStaleOutputs(dir, {"metrics.json", "path.csv", "trajectory.csv", "map.bt", "cloud.pcd",
                           "render_side.png", "render_top.png", "render_oblique.png",
                           "render_map.png", "report.png", "scene.glb", "viewer.html"});
}

void writeFailureMetrics(const std::string& dir, const std::string& world_path,
                         const std::string& failure, int exit_code) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return;
  nlohmann::json j;
  j["success"] = false;
  j["failure"] = failure;
  j["exit_code"] = exit_code;
  j["world"] = std::filesystem::path(world_path).stem().string();
  j["world_file"] = world_path;
  writeFileAtomically(join(dir, "metrics.json"),
                      [&](std::ostream& out) { out << j.dump(2) << '\n'; });
}

void printSummary(const FlyRun& run, std::ostream& out) {
  const FlightReport& r = run.report;
  const nlohmann::json j = flightMetrics(run);
  out << "world " << j["world"].get<std::string>() << ", planner " << run.planner_name << ", seed "
      << run.scenario.planner.seed << ", delta " << deltaText(run, firstPlan(r)) << '\n';
  if (const std::string credit = meshCredit(run.scenario.mesh); !credit.empty()) {
    out << "mesh " << credit << '\n';
  }
  for (const PlanAttempt& a : r.plans) {
    if (!a.delta_selection) continue;
    out << (a.delta_selection->by_model ? "delta model at t = " : "delta search at t = ")
        << fixed(a.sim_time_s, 1) << " s:";
    for (const planner::DeltaCandidate& c : a.delta_selection->candidates) {
      out << ' ' << fixed(c.delta_m, 2) << " m ";
      if (!c.ran) {
        out << "not run;";
      } else if (c.status != planner::PlannerStatus::kExact) {
        out << planner::toString(c.status) << ';';
      } else {
        out << fixed(c.cost_m, 3) << " m in " << fixed(1e3 * c.time_s, 2) << " ms;";
      }
    }
    out << " chose "
        << (a.delta_selection->chosen >= 0 ? fixed(a.delta_selection->chosen_delta_m, 2) + " m"
                                           : std::string("none"))
        << " (" << fixed(1e3 * a.solve_s, 2) << " ms in all)\n";
  }
  out << (r.success ? "success" : "FAILED: " + r.failure) << '\n';
  out << "return path cost " << fixed(j["path_cost_m"].get<double>(), 3) << " m, flown "
      << fixed(r.return_length_m, 3) << " m, replans " << r.replans << '\n';
  out << "find " << fixed(1e3 * j["plan_find_s"].get<double>(), 3) << " ms, shorten "
      << fixed(1e3 * j["plan_shorten_s"].get<double>(), 3) << " ms, solve "
      << fixed(1e3 * j["plan_solve_s"].get<double>(), 3) << " ms";
  if (!j["g_t_s"].is_null()) {
    out << ", g_t " << fixed(j["g_t_s"].get<double>(), 3) << " s (v "
        << fixed(run.scenario.uav.max_speed_mps, 2) << " m/s)";
  }
  out << '\n';
  out << "min clearance " << fixed(j["min_clearance_m"].get<double>(), 3) << " m, contacts "
      << r.collisions << ", left region " << r.left_region << '\n';
  out << "mission " << fixed(r.flight_time_s, 1) << " s simulated in " << fixed(r.timing.wall_s, 2)
      << " s wall (" << fixed(j["real_time_factor"].get<double>(), 2) << "x real time): lidar "
      << fixed(r.timing.lidar_s, 2) << " s, mapping " << fixed(r.timing.mapping_s, 2)
      << " s, planning map " << fixed(r.timing.planning_map_s, 2) << " s, planning "
      << fixed(r.timing.planning_s, 3) << " s, truth " << fixed(r.timing.truth_s, 2) << " s\n";
  out << "outputs in " << run.out_dir << '\n';
}

}  // namespace rope::sim
