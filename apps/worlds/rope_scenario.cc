// rope_scenario: helpers for writing scenario files. `check` lists every problem of a scenario's
// points and route against its mesh at once; `propose` writes a scenario for a mesh (home,
// mission_end and an exploration route in its largest free region) for the user to edit.
#include "mesh_flags.h"
#include "rope/sim/core/atomic_file.h"
#include "rope/sim/core/cli.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/mesh/mesh_world.h"
#include "rope/sim/scenario/scenario.h"
#include "rope/sim/scenario/scenario_check.h"
#include "rope/sim/scenario/scenario_proposal.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

namespace {

using namespace rope::sim;
namespace fs = std::filesystem;

std::string vec(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << "[" << p.x() << ", " << p.y() << ", " << p.z() << "]";
  return s.str();
}

// A clearance as measured: the check stops measuring at 4 x the required clearance.
std::string clearance(double c, double required) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << (c >= 4.0 * required ? ">= " : "") << c << " m";
  return s.str();
}

int runCheck(const std::string& file, bool json) {
  const Scenario parsed = parseScenario(file);
  const MeshWorld world = loadScenarioWorld(parsed);
  const ScenarioCheck check = checkScenario(parsed, world);
  if (json) {
    nlohmann::json j;
    j["file"] = parsed.file;
    j["ok"] = check.ok();
    j["required_clearance_m"] = check.required_clearance_m;
    j["required_point_clearance_m"] = check.required_point_clearance_m;
    const auto model = world.freeSpaceModel();
    j["free_space"] = {
        {"resolution_m", model.resolution_m},         {"components", model.components},
        {"free_components", model.free_components},   {"rock_components", model.rock_components},
        {"leaky_components", model.leaky_components}, {"free_volume_m3", model.free_volume_m3},
        {"leaky_volume_m3", model.leaky_volume_m3}};
    for (const auto& p : check.points) {
      nlohmann::json jp = {{"field", p.field},
                           {"point", {p.point.x(), p.point.y(), p.point.z()}},
                           {"in_bounds", p.in_bounds},
                           {"in_free_space", p.in_free_space},
                           {"clearance_m", p.clearance_m}};
      // null without a region (the distance is infinite)
      jp["region_clearance_m"] = std::isfinite(p.region_clearance_m)
                                     ? nlohmann::json(p.region_clearance_m)
                                     : nlohmann::json(nullptr);
      j["points"].push_back(jp);
    }
    for (const auto& s : check.segments) {
      j["segments"].push_back(
          {{"from", s.from}, {"to", s.to}, {"clearance_m", s.clearance_m}, {"free", s.free}});
    }
    j["problems"] = nlohmann::json::array();
    for (const auto& p : check.problems) {
      j["problems"].push_back({{"field", p.field}, {"value", p.value}, {"problem", p.problem}});
    }
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "scenario: " << parsed.file << "\nmesh: " << parsed.mesh
              << "\nrequired clearance (uav.radius_m + uav.safety_margin_m): "
              << check.required_clearance_m << " m; home and mission_end need "
              << check.required_point_clearance_m
              << " m from the mesh and the region's faces (the map's voxels added)\n";
    const auto model = world.freeSpaceModel();
    std::cout << "free space: " << model.free_components << " free component(s), "
              << std::lround(model.free_volume_m3) << " m^3 at " << model.resolution_m
              << " m voxels";
    if (model.leaky_components > 0) {
      std::cout << "; " << std::lround(model.leaky_volume_m3)
                << " m^3 open to the outside through openings no region closes (the winding "
                   "number answers there)";
    }
    std::cout << "\n\npoints:\n";
    for (const auto& p : check.points) {
      std::cout << "  " << std::left << std::setw(14) << p.field << vec(p.point) << "  clearance "
                << clearance(p.clearance_m, check.required_point_clearance_m)
                << (std::isfinite(p.region_clearance_m)
                        ? ", region " +
                              clearance(p.region_clearance_m, check.required_point_clearance_m)
                        : std::string())
                << (p.in_bounds ? "" : ", outside the mesh bounds")
                << (p.in_free_space ? "" : ", in rock") << "\n";
    }
    std::cout << "\nroute legs:\n";
    for (const auto& s : check.segments) {
      std::cout << "  " << s.from << " -> " << s.to << "  clearance "
                << clearance(s.clearance_m, check.required_point_clearance_m)
                << (s.free ? "" : "  BLOCKED") << "\n";
    }
    std::cout << "\n" << check.problems.size() << " problem(s)\n";
    for (const auto& p : check.problems) {
      std::cout << "  " << p.field << " " << p.value << ": " << p.problem << "\n";
    }
  }
  return check.ok() ? int{kExitOk} : int{kExitBadInput};
}

// The scenario's mesh_options: and region: blocks, for the options that differ from the defaults.
std::string meshBlocks(const Scenario& s) {
  std::ostringstream y;
  y << std::defaultfloat << std::setprecision(9);
  const MeshOptions& o = s.mesh_options;
  const MeshOptions d;
  if (!o.identity() || o.encloses != d.encloses) {
    y << "mesh_options:\n";
    if (o.up_axis != d.up_axis) y << "  up_axis: " << toString(o.up_axis) << "\n";
    if (o.flip_winding != d.flip_winding) {
      y << "  flip_winding: " << toString(o.flip_winding) << "\n";
    }
    if (o.scale != d.scale) y << "  scale: " << o.scale << "\n";
    if (o.min_component_triangles != d.min_component_triangles) {
      y << "  min_component_triangles: " << o.min_component_triangles << "\n";
    }
    if (o.encloses != d.encloses) y << "  encloses: " << toString(o.encloses) << "\n";
  }
  if (s.region) {
    const Eigen::AlignedBox3d& b = *s.region;
    const bool xy_open = !b.min().head<2>().allFinite() && !b.max().head<2>().allFinite();
    y << "region:\n";
    if (b.min().allFinite() && b.max().allFinite()) {
      y << "  min: " << vec(b.min()) << "\n  max: " << vec(b.max()) << "\n";
    } else if (xy_open) {
      if (std::isfinite(b.min().z())) y << "  floor_z: " << b.min().z() << "\n";
      if (std::isfinite(b.max().z())) y << "  ceiling_z: " << b.max().z() << "\n";
    } else {
      throw InputError("", "--region-min", "",
                       "a proposed region needs both corners (or only --floor-z / --ceiling-z)");
    }
  }
  return y.str();
}

void writeScenario(const std::string& out, const std::string& mesh_path, const MissionProposal& m,
                   double radius_m, double margin_m, double resolution_m,
                   const std::string& mesh_blocks) {
  const fs::path out_abs = fs::absolute(out).lexically_normal();
  const fs::path mesh_rel =
      fs::absolute(mesh_path).lexically_normal().lexically_relative(out_abs.parent_path());
  std::ostringstream y;
  y << "# Proposed by rope_scenario propose for " << fs::path(mesh_path).filename().string()
    << ": the largest free region (" << m.component_cells << " cells of " << m.cell_m
    << " m, about " << std::lround(m.component_volume_m3) << " m^3), its two ends farthest apart\n"
    << "# along the grid (" << std::fixed << std::setprecision(1) << m.grid_path_m
    << " m) as home and mission_end, and a route between them (" << m.route_length_m
    << " m). Edit freely;\n# `rope_scenario check` lists every problem of the points and the "
       "route.\n";
  for (const auto& w : m.warnings) y << "# warning: " << w << "\n";
  y << "mesh: " << mesh_rel.string() << "\n"
    << mesh_blocks << "home: " << vec(m.home) << "\n"
    << "mission_end: " << vec(m.mission_end) << "\n";
  if (!m.route.empty()) {
    y << "route:\n";
    for (const auto& p : m.route) y << "  - " << vec(p) << "\n";
  }
  y << std::defaultfloat << std::setprecision(6)
    << "lidar:\n  preset: os1-64\n  mount_tilt_deg: 90\n  mount_spin_rate_hz: 0.5\n"
    << "  noise_sigma_m: 0.01\n  dropout_probability: 0.0\n"
    << "uav:\n  radius_m: " << radius_m << "\n  safety_margin_m: " << margin_m
    << "\n  speed_mps: 1.5\n  max_speed_mps: 2.0\n  max_accel_mps2: 1.0\n"
    << "map:\n  resolution_m: " << resolution_m
    << "\n  unknown_is_blocked: true\n  max_clear_range_m: 20\n"
    << "  # returns farther than this are not mapped: the map follows the flown corridor\n"
    << "  max_range_m: 30\n"
    << "planner:\n  delta_m: 0.6\n  seed: 1\n  time_limit_s: 5\n";
  writeFileAtomically(out, [&](std::ostream& f) { f << y.str(); });
}

int runPropose(const std::string& mesh_path, const std::string& out, ProposalOptions options,
               double radius_m, double margin_m, double resolution_m, const MeshFlags& flags) {
  for (const auto& [v, flag] :
       {std::pair{radius_m, "--radius"}, std::pair{resolution_m, "--resolution"}}) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw InputError("", flag, std::to_string(v), "must be a positive finite number");
    }
  }
  if (!std::isfinite(margin_m) || margin_m < 0.0) {
    throw InputError("", "--margin", std::to_string(margin_m), "must be >= 0 and finite");
  }
  options.clearance_m = radius_m + margin_m;
  options.map_resolution_m = resolution_m;
  // The mesh as a scenario would load it, with the mesh option and region flags.
  Scenario scenario;
  scenario.mesh = fs::absolute(mesh_path).lexically_normal().string();
  flags.apply(scenario);
  MeshOptionsReport report;
  const MeshWorld world = loadScenarioWorld(scenario, &report);
  for (const auto& w : report.warnings) std::cout << "warning: " << w << "\n";
  MissionProposal m;
  {
    Progress progress("rope_scenario propose", 1.0);
    progress.update(0.0, "searching the free space");
    m = proposeMission(world, options);
    progress.update(1.0);
  }
  writeScenario(out, mesh_path, m, radius_m, margin_m, resolution_m, meshBlocks(scenario));
  std::cout << "wrote " << out << "\nhome: " << vec(m.home)
            << "\nmission_end: " << vec(m.mission_end) << "\nroute: " << m.route.size()
            << " waypoints, " << m.route_length_m << " m\nregion: " << m.component_cells
            << " cells of " << m.cell_m << " m (" << m.components << " regions in all), "
            << 100.0 * m.free_fraction << "% sampled in free space\n";
  for (const auto& w : m.warnings) std::cout << "warning: " << w << "\n";
  // The proposal must pass the same check as any scenario.
  std::cout << "\n";
  return runCheck(out, false);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Scenario helpers. `check FILE` lists every problem of a scenario's points and route "
      "against its mesh at once, with the clearance of each; `propose MESH --out FILE` writes a "
      "scenario for a mesh: home and mission_end at the two ends of its largest free region, "
      "and an exploration route between them, for you to edit."};
  app.require_subcommand(1);
  auto* check = app.add_subcommand("check", "check a scenario's points and route");
  std::string file;
  bool json = false;
  check->add_option("FILE", file, "scenario file (worlds/*.yaml)")->required();
  check->add_flag("--json", json, "print the check as JSON");

  auto* propose = app.add_subcommand("propose", "propose a scenario for a mesh");
  std::string mesh;
  std::string out;
  ProposalOptions options;
  double radius_m = 0.4;
  double margin_m = 0.2;
  double resolution_m = 0.2;
  propose->add_option("MESH", mesh, "mesh file (PLY, OBJ, STL, DAE, ...)")->required();
  propose->add_option("--out", out, "scenario file to write")->required();
  propose->add_option("--radius", radius_m, "uav.radius_m, metres")->capture_default_str();
  propose->add_option("--margin", margin_m, "uav.safety_margin_m, metres")->capture_default_str();
  propose->add_option("--resolution", resolution_m, "map.resolution_m, metres")
      ->capture_default_str();
  propose->add_option("--cell", options.cell_m, "free-space search grid cell, metres")
      ->capture_default_str();
  propose
      ->add_option("--extra-clearance", options.extra_clearance_m,
                   "room kept beyond radius + margin by the proposed points and legs, metres")
      ->capture_default_str();
  MeshFlags mesh_flags;
  mesh_flags.add(*propose);
  CLI11_PARSE(app, argc, argv);

  return runMain("rope_scenario", [&]() {
    if (check->parsed()) return runCheck(file, json);
    return runPropose(mesh, out, options, radius_m, margin_m, resolution_m, mesh_flags);
  });
}
