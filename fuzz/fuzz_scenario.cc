// libFuzzer harness: rope::sim::parseScenario on arbitrary bytes as a scenario YAML file.
//
// The file lies next to an (empty) `mesh.ply`, so inputs that name `mesh: mesh.ply` get past the
// mesh-existence check into the lidar, uav, map and planner sections (parseScenario does not open
// the mesh). Contract checked: the parser either returns a scenario whose values are inside their
// documented ranges or throws rope::sim::InputError; any other exception, crash, leak or undefined
// behaviour is a finding.

#include "fuzz_input_file.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/scenario/scenario.h"

#include <cmath>
#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string mesh = rope::fuzz::writeInput("mesh.ply", nullptr, 0);
  const std::string path = rope::fuzz::writeInput("scenario.yaml", data, size);
  try {
    const rope::sim::Scenario s = rope::sim::parseScenario(path);
    ROPE_FUZZ_CHECK(s.home.allFinite() && s.mission_end.allFinite());
    for (const auto& p : s.route) ROPE_FUZZ_CHECK(p.allFinite());
    ROPE_FUZZ_CHECK(s.lidar.mount_tilt_deg >= 0.0 && s.lidar.mount_tilt_deg <= 90.0);
    ROPE_FUZZ_CHECK(s.lidar.dropout_probability >= 0.0 && s.lidar.dropout_probability <= 1.0);
    ROPE_FUZZ_CHECK(s.lidar.noise_sigma_m >= 0.0 && std::isfinite(s.lidar.noise_sigma_m));
    ROPE_FUZZ_CHECK(s.uav.radius_m > 0.0 && s.uav.speed_mps > 0.0);
    ROPE_FUZZ_CHECK(s.uav.max_speed_mps >= s.uav.speed_mps && s.uav.max_accel_mps2 > 0.0);
    ROPE_FUZZ_CHECK(s.map.resolution_m > 0.0 && s.map.max_clear_range_m > 0.0);
    ROPE_FUZZ_CHECK(s.planner.delta_m > 0.0 && s.planner.time_limit_s > 0.0);
    ROPE_FUZZ_CHECK(std::isfinite(s.clearance_m()));
  } catch (const rope::sim::InputError&) {
    // The documented outcome for a bad file.
  }
  return 0;
}
