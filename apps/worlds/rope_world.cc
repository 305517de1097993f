// rope_world: generates a stope world mesh (binary PLY, metres, Z up) from its name and a seed.
#include "cli_parse.h"

#include "rope/sim/atomic_file.h"
#include "rope/sim/cli.h"
#include "rope/sim/errors.h"
#include "rope/sim/limits.h"
#include "rope/sim/mesh.h"
#include "rope/sim/world_generator.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  using namespace rope::sim;
  CLI::App app{
      "Generates a stope world as a closed triangle mesh facing the cavity (binary PLY, metres, "
      "Z up). The same name, seed and resolution give the same bytes."};
  std::string env;
  std::uint64_t seed = 1;
  std::string out;
  double resolution_m = 0.0;
  bool list = false;
  app.add_option("--env", env, "world name (see --list)");
  app.add_option("--seed", seed, "noise seed, an integer in [0, 2^64 - 1] (the committed meshes use 1)")
      ->capture_default_str();
  app.add_option("--out", out, "output PLY file (written whole or not at all)");
  app.add_option("--resolution", resolution_m,
                 ranged("marching-cubes grid step, 0 = the world's default",
                        limits::kWorldResolution_m))
      ->capture_default_str();
  app.add_flag("--list", list, "list the worlds and exit");
  if (const auto code = parseCommandLine(app, argc, argv, "rope_world")) return *code;

  return runMain("rope_world", [&]() {
    checkUnsignedFlag(app, "--seed");
    if (resolution_m != 0.0) checkFlag(app, "--resolution", resolution_m, limits::kWorldResolution_m);
    if (list) {
      for (const auto& w : worldCatalogue()) {
        std::cout << w.name << "\t" << w.default_resolution_m << " m\t" << w.description << "\n";
      }
      return int{kExitOk};
    }
    if (env.empty()) throw InputError("", "--env", "", "missing world name (see --list)");
    if (out.empty()) throw InputError("", "--out", "", "missing output file");
    if (const auto parent = std::filesystem::path(out).parent_path();
        !parent.empty() && !std::filesystem::is_directory(parent)) {
      throw InputError("", "--out", out, "the folder does not exist");
    }
    // An earlier run's file goes first: a run that fails leaves none.
    removeStaleOutputs(std::filesystem::path(out).parent_path(),
                       {std::filesystem::path(out).filename().c_str()});
    const auto start = std::chrono::steady_clock::now();
    TriangleMesh mesh;
    {
      Progress progress("rope_world " + env, 2.0);
      progress.update(0.0, "meshing");
      mesh = generateWorld(env, seed, resolution_m);
      progress.update(1.0, "writing");
      savePly(mesh, out);
      progress.update(2.0);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto box = mesh.bounds();
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(out, ec);  // none for a device such as /dev/stdout
    const MeshTopology topo = analyseTopology(mesh);
    std::cout << "world: " << env << " seed " << seed << "\n"
              << "file: " << out << " (" << (ec ? 0 : bytes) << " bytes)\n"
              << "vertices: " << mesh.vertices.size() << "\ntriangles: " << mesh.triangles.size()
              << "\nbounds_min_m: " << box.min().transpose() << "\nbounds_max_m: "
              << box.max().transpose() << "\ncavity_volume_m3: " << enclosedVolume_m3(mesh)
              << "\nclosed: " << (topo.closed() ? "yes" : "no") << "\ntime_s: " << seconds << "\n";
    return int{topo.closed() ? kExitOk : kExitFailure};
  });
}
