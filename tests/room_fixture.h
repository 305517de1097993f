#pragma once
// The small room the CLI tests plan and fly in: a 10 x 6 x 4 m OctoMap at 0.2 m with a wall and
// an open door, and a closed 8 x 6 x 4 m box mesh (faces towards the inside) with its scenario;
// and the two helpers the tests that run binaries share.
#include <octomap/OcTree.h>

#include <sys/wait.h>

#include <array>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace rope::test {

/// The whole file as bytes ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `cmd` with the shell; its exit code, or -1 when it did not exit (a signal).
inline int shell(const std::string& cmd) {
  const int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

/// Writes the room's map as a .bt; false when it cannot be written.
inline bool writeRoomMap(const std::filesystem::path& bt) {
  octomap::OcTree tree(0.2);
  for (double x = 0.1; x < 10.0; x += 0.2) {
    for (double y = 0.1; y < 6.0; y += 0.2) {
      for (double z = 0.1; z < 4.0; z += 0.2) {
        tree.updateNode(x, y, z, x > 4.8 && x < 5.2 && y < 2.6, true);
      }
    }
  }
  tree.updateInnerOccupancy();
  return tree.writeBinaryConst(bt.string());
}

/// Appends a box [lo, hi] to an OBJ stream; `base` is the OBJ index of its first vertex (and is
/// advanced by 8). inward winds the faces towards the inside (a cavity).
inline void writeObjBox(std::ostream& obj, int& base, const std::array<double, 3>& lo,
                        const std::array<double, 3>& hi, bool inward) {
  for (int i = 0; i < 8; ++i) {
    obj << "v " << (i & 1 ? hi[0] : lo[0]) << ' ' << (i & 2 ? hi[1] : lo[1]) << ' '
        << (i & 4 ? hi[2] : lo[2]) << '\n';
  }
  // Outward-facing quads (counter-clockwise seen from outside), vertex ids 0..7 as bits xyz.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    int a = q[0], b = q[1], c = q[2], d = q[3];
    if (inward) std::swap(b, d);
    obj << "f " << base + a << ' ' << base + b << ' ' << base + c << '\n';
    obj << "f " << base + a << ' ' << base + c << ' ' << base + d << '\n';
  }
  base += 8;
}

/// Writes dir/room.obj (the closed box, inward) and dir/room.yaml (home [1, 3, 2], mission_end
/// [7, 3, 2], delta 0.3 m, seed 3); `lidar_extra` is one more line of the lidar section.
inline void writeRoomScenario(const std::filesystem::path& dir,
                              const std::string& lidar_extra = "dropout_probability: 0.0") {
  {
    std::ofstream obj(dir / "room.obj");
    int base = 1;
    writeObjBox(obj, base, {0, 0, 0}, {8, 6, 4}, true);
  }
  std::ofstream(dir / "room.yaml")
      << "mesh: room.obj\nhome: [1, 3, 2]\nmission_end: [7, 3, 2]\n"
         "lidar:\n  preset: vlp-16\n  mount_tilt_deg: 90\n  mount_spin_rate_hz: 1.0\n"
         "  noise_sigma_m: 0.0\n  "
      << lidar_extra
      << "\n"
         "uav:\n  radius_m: 0.2\n  safety_margin_m: 0.15\n  speed_mps: 2.0\n"
         "  max_speed_mps: 2.0\n  max_accel_mps2: 2.0\n"
         "map:\n  resolution_m: 0.2\n  unknown_is_blocked: true\n  max_clear_range_m: 15\n"
         "planner:\n  delta_m: 0.3\n  seed: 3\n  time_limit_s: 5\n";
}

}  // namespace rope::test
