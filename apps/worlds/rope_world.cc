// rope_world: generates a stope world mesh (binary PLY, metres, Z up) from its name and a seed;
// `rope_world defect` turns one into the defective meshes of the defect zoo (mesh_defects.h).
#include "cli_parse.h"

#include "rope/sim/core/atomic_file.h"
#include "rope/sim/core/cli.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/core/limits.h"
#include "rope/sim/mesh/mesh.h"
#include "rope/sim/scenario/mesh_defects.h"
#include "rope/sim/scenario/world_generator.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace rope::sim;

// The defect kinds of a --kind value: a comma-separated list of names, or `all`.
std::vector<DefectKind> defectKinds(const std::string& text) {
  if (text.empty()) throw InputError("", "--kind", "", "missing defect kind (see --list-kinds)");
  if (text == "all") return allDefectKinds();
  std::vector<DefectKind> kinds;
  std::stringstream in(text);
  std::string name;
  while (std::getline(in, name, ',')) kinds.push_back(parseDefectKind(name, "--kind"));
  if (kinds.empty()) throw InputError("", "--kind", text, "missing defect kind (see --list-kinds)");
  return kinds;
}

struct DefectFlags {
  std::string env;
  std::string kinds;
  std::uint64_t seed = 1;
  std::uint64_t world_seed = 1;
  double resolution_m = 0.0;
  std::string out_dir;
  std::string name;
  bool list_kinds = false;
};

int runDefect(CLI::App& sub, const DefectFlags& f) {
  checkUnsignedFlag(sub, "--seed");
  checkUnsignedFlag(sub, "--world-seed");
  if (f.resolution_m != 0.0) {
    checkFlag(sub, "--resolution", f.resolution_m, limits::kWorldResolution_m);
  }
  if (f.list_kinds) {
    for (const DefectKind k : allDefectKinds()) {
      std::cout << toString(k) << "\t" << describe(k) << "\n";
    }
    return int{kExitOk};
  }
  if (f.env.empty())
    throw InputError("", "--env", "", "missing world name (see rope_world --list)");
  const std::vector<DefectKind> kinds = defectKinds(f.kinds);
  if (f.out_dir.empty()) throw InputError("", "--out-dir", "", "missing output folder");
  if (!std::filesystem::is_directory(f.out_dir)) {
    throw InputError("", "--out-dir", f.out_dir, "the folder does not exist");
  }
  if (!f.name.empty() && kinds.size() > 1) {
    throw InputError("", "--name", f.name, "takes one --kind, not " + std::to_string(kinds.size()));
  }
  if (f.name.find('/') != std::string::npos) {
    throw InputError("", "--name", f.name, "must be a file name without a folder");
  }
  TriangleMesh world;
  {
    Progress progress("rope_world defect " + f.env, 1.0);
    progress.update(0.0, "meshing");
    world = generateWorld(f.env, f.world_seed, f.resolution_m);
    progress.update(1.0);
  }
  double resolution_m = f.resolution_m;
  for (const WorldInfo& w : worldCatalogue()) {
    if (resolution_m == 0.0 && w.name == f.env) resolution_m = w.default_resolution_m;
  }
  const DefectSource source{f.env, f.world_seed, resolution_m};
  for (const DefectKind k : kinds) {
    const std::string name = f.name.empty() ? f.env + "-" + toString(k) : f.name;
    MeshDefect d;
    try {
      d = makeDefect(world, k, f.seed);
    } catch (const InputError& e) {
      if (f.kinds != "all") throw;
      // `all` is every kind the world has: one it has nothing for (env3 has no drift) is skipped.
      std::cerr << "rope_world: warning: " << toString(k) << " skipped: " << e.problem() << "\n";
      continue;
    }
    const DefectFiles files = writeDefect(d, source, f.out_dir, name);
    std::cout << toString(k) << ": " << files.mesh << " (" << d.mesh.triangles.size()
              << " triangles), " << files.sidecar << "\n  " << d.summary << "\n";
  }
  return int{kExitOk};
}

}  // namespace

// The `defect` subcommand and its flags, read into df.
CLI::App* addDefectCommand(CLI::App& app, DefectFlags& df) {
  CLI::App* defect = app.add_subcommand(
      "defect",
      "turns a world into a defective mesh as users bring them (roofless, open ends, a floor hole, "
      "inside out, Y up, centimetres, stray parts, duplicate names, quads), written as "
      "<out-dir>/<env>-<kind>.<ply|obj|dae> with a sidecar <env>-<kind>.defect.json: kind, seed, "
      "source world, the mesh options that undo it and the region that closes its openings. "
      "The same world, kind and seed give the same bytes.");
  defect->add_option("--env", df.env, "source world name (see rope_world --list)");
  defect->add_option("--kind", df.kinds,
                     "defect kind, a comma-separated list of kinds, or all (see --list-kinds; all "
                     "skips, with a warning, a kind the world has nothing for)");
  defect
      ->add_option("--seed", df.seed,
                   "defect seed (where holes and stray parts go), an integer in [0, 2^64 - 1]")
      ->capture_default_str();
  defect
      ->add_option(
          "--world-seed", df.world_seed,
          "the world's noise seed, an integer in [0, 2^64 - 1] (the committed meshes use 1)")
      ->capture_default_str();
  defect
      ->add_option("--resolution", df.resolution_m,
                   ranged("the world's marching-cubes grid step, 0 = the world's default",
                          limits::kWorldResolution_m))
      ->capture_default_str();
  defect->add_option("--out-dir", df.out_dir, "folder for the mesh and its sidecar (must exist)");
  defect->add_option("--name", df.name,
                     "base name of the files (default <env>-<kind>; one --kind only)");
  defect->add_flag("--list-kinds", df.list_kinds, "list the defect kinds and exit");
  defect->footer(exitCodesHelp());
  return defect;
}

int main(int argc, char** argv) {
  CLI::App app{
      "Generates a stope world as a closed triangle mesh facing the cavity (binary PLY, metres, "
      "Z up). The same name, seed and resolution give the same bytes. `rope_world defect` makes "
      "the defect zoo's meshes from a world (rope_world defect --help)."};
  app.require_subcommand(0, 1);
  DefectFlags df;
  CLI::App* defect = addDefectCommand(app, df);
  std::string env;
  std::uint64_t seed = 1;
  std::string out;
  double resolution_m = 0.0;
  bool list = false;
  app.add_option("--env", env, "world name (see --list)");
  app.add_option("--seed", seed,
                 "noise seed, an integer in [0, 2^64 - 1] (the committed meshes use 1)")
      ->capture_default_str();
  app.add_option("--out", out, "output PLY file (written whole or not at all)");
  app.add_option(
         "--resolution", resolution_m,
         ranged("marching-cubes grid step, 0 = the world's default", limits::kWorldResolution_m))
      ->capture_default_str();
  app.add_flag("--list", list, "list the worlds and exit");
  if (const auto code = parseCommandLine(app, argc, argv, "rope_world")) return *code;

  return runMain("rope_world", [&]() {
    if (defect->parsed()) return runDefect(*defect, df);
    checkUnsignedFlag(app, "--seed");
    if (resolution_m != 0.0)
      checkFlag(app, "--resolution", resolution_m, limits::kWorldResolution_m);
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
    const auto bytes =
        std::filesystem::file_size(out, ec);  // none for a device such as /dev/stdout
    const MeshTopology topo = analyseTopology(mesh);
    std::cout << "world: " << env << " seed " << seed << "\n"
              << "file: " << out << " (" << (ec ? 0 : bytes) << " bytes)\n"
              << "vertices: " << mesh.vertices.size() << "\ntriangles: " << mesh.triangles.size()
              << "\nbounds_min_m: " << box.min().transpose()
              << "\nbounds_max_m: " << box.max().transpose()
              << "\ncavity_volume_m3: " << enclosedVolume_m3(mesh)
              << "\nclosed: " << (topo.closed() ? "yes" : "no") << "\ntime_s: " << seconds << "\n";
    return int{topo.closed() ? kExitOk : kExitFailure};
  });
}
