#pragma once
// Command-line overrides of a scenario's mesh options and region (scenario.h, mesh_options.h),
// shared by the binaries that load scenarios: --up-axis, --flip-winding, --mesh-scale,
// --min-component-triangles, --region-min, --region-max, --floor-z, --ceiling-z.

#include "rope/sim/core/cli.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/scenario/scenario.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstddef>
#include <iostream>
#include <limits>
#include <optional>
#include <string>

namespace rope::sim {

struct MeshFlags {
  std::string up_axis;
  std::string flip_winding;
  std::optional<double> scale;
  std::optional<std::size_t> min_component_triangles;
  std::string region_min;
  std::string region_max;
  std::optional<double> floor_z;
  std::optional<double> ceiling_z;
  std::string encloses;

  void add(CLI::App& app) {
    app.add_option(
        "--up-axis", up_axis,
        "the mesh's axis that is up: x, y, z, -x, -y, -z (overrides mesh_options.up_axis)");
    app.add_option("--flip-winding", flip_winding,
                   "auto, true or false (overrides mesh_options.flip_winding)");
    app.add_option("--mesh-scale", scale, "metres per mesh unit (overrides mesh_options.scale)");
    app.add_option("--min-component-triangles", min_component_triangles,
                   "drop mesh components with fewer triangles (overrides "
                   "mesh_options.min_component_triangles)");
    app.add_option("--encloses", encloses,
                   "free_space or rock: which side of the mesh is free (mesh_options.encloses)");
    app.add_option("--region-min", region_min, "x,y,z: the region's lowest corner (region.min)");
    app.add_option("--region-max", region_max, "x,y,z: the region's highest corner (region.max)");
    app.add_option("--floor-z", floor_z, "space below this height is rock (region.floor_z)");
    app.add_option("--ceiling-z", ceiling_z, "space above this height is rock (region.ceiling_z)");
  }

  // Applies the flags to a parsed scenario. @throws InputError naming the flag.
  void apply(Scenario& s) const {
    if (!up_axis.empty()) s.mesh_options.up_axis = parseUpAxis(up_axis, "", "--up-axis");
    if (!flip_winding.empty()) {
      s.mesh_options.flip_winding = parseFlipWinding(flip_winding, "", "--flip-winding");
    }
    if (scale) {
      if (!std::isfinite(*scale) || *scale <= 0.0) {
        throw InputError("", "--mesh-scale", std::to_string(*scale), "must be positive and finite");
      }
      s.mesh_options.scale = *scale;
    }
    if (min_component_triangles) s.mesh_options.min_component_triangles = *min_component_triangles;
    if (!encloses.empty()) s.mesh_options.encloses = parseMeshEncloses(encloses, "", "--encloses");
    const bool any_region = !region_min.empty() || !region_max.empty() || floor_z || ceiling_z;
    if (!any_region) return;
    const double inf = std::numeric_limits<double>::infinity();
    Eigen::AlignedBox3d box = s.region.value_or(
        Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-inf), Eigen::Vector3d::Constant(inf)));
    if (!region_min.empty()) box.min() = parseVec3(region_min, "--region-min");
    if (!region_max.empty()) box.max() = parseVec3(region_max, "--region-max");
    for (const auto& [value, flag] :
         {std::pair{floor_z, "--floor-z"}, {ceiling_z, "--ceiling-z"}}) {
      if (value && !std::isfinite(*value)) {
        throw InputError("", flag, std::to_string(*value), "must be finite");
      }
    }
    if (floor_z) box.min().z() = *floor_z;
    if (ceiling_z) box.max().z() = *ceiling_z;
    for (int k = 0; k < 3; ++k) {
      if (!(box.min()[k] < box.max()[k])) {
        throw InputError("", "--region-min", region_min,
                         std::string("the region is empty along ") + static_cast<char>('x' + k));
      }
    }
    s.region = box;
  }
};

// Prints what the mesh options warn about, one line each, on stderr.
inline void printMeshWarnings(const std::string& prog, const LoadedScenario& loaded) {
  for (const std::string& w : loaded.mesh_report.warnings) {
    std::cerr << prog << ": warning: " << loaded.scenario.mesh << ": " << w << '\n';
  }
}

}  // namespace rope::sim
