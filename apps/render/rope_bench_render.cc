// rope_bench_render: time per rendered frame of a stope-like scene (a wavy closed cylinder mesh of
// about --triangles triangles and a shell of about --voxels voxels around it, plus a few lines,
// a path and markers). Prints one line per run and the median per case, in milliseconds.
#include "rope/render/errors.h"
#include "rope/render/renderer.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

namespace {

using rope::render::Scene;

constexpr double kHeight = 30.0;

double wallRadius(double theta, double z) {
  return 10.0 + 1.2 * std::sin(3.0 * theta) * std::cos(0.4 * z) + 0.6 * std::sin(0.7 * z);
}

rope::render::TriangleMesh stopeMesh(int target_triangles) {
  rope::render::TriangleMesh m;
  m.name = "stope";
  // Side wall: slices x stacks quads; slices = 1.25 stacks.
  const int stacks = std::max(4, static_cast<int>(std::sqrt(target_triangles / 2.5)));
  const int slices = static_cast<int>(1.25 * stacks);
  for (int j = 0; j <= stacks; ++j) {
    const double z = kHeight * j / stacks;
    for (int i = 0; i < slices; ++i) {
      const double t = 2.0 * std::numbers::pi * i / slices;
      const double r = wallRadius(t, z);
      m.vertices.emplace_back(static_cast<float>(r * std::cos(t)),
                              static_cast<float>(r * std::sin(t)), static_cast<float>(z));
    }
  }
  for (int j = 0; j < stacks; ++j) {
    for (int i = 0; i < slices; ++i) {
      const int a = j * slices + i;
      const int b = j * slices + (i + 1) % slices;
      // Wound so that the normals point towards the axis (into the cavity).
      m.triangles.emplace_back(a, a + slices, b);
      m.triangles.emplace_back(b, a + slices, b + slices);
    }
  }
  // Floor and ceiling fans, facing into the cavity.
  for (int cap = 0; cap < 2; ++cap) {
    const int center = static_cast<int>(m.vertices.size());
    m.vertices.emplace_back(0.0F, 0.0F, static_cast<float>(cap * kHeight));
    const int ring = cap * stacks * slices;
    for (int i = 0; i < slices; ++i) {
      const int a = ring + i;
      const int b = ring + (i + 1) % slices;
      if (cap == 0) {
        m.triangles.emplace_back(center, a, b);
      } else {
        m.triangles.emplace_back(center, b, a);
      }
    }
  }
  m.computeNormals();
  return m;
}

rope::render::VoxelSet voxelShell(int target_voxels) {
  // A two-voxel-thick shell just outside the wall; its area is about 2 pi 10 m x 30 m + the caps.
  const double area = 2.0 * std::numbers::pi * 10.0 * kHeight + 2.0 * std::numbers::pi * 100.0;
  const double s = std::sqrt(2.0 * area / std::max(target_voxels, 1));
  rope::render::VoxelSet v;
  v.name = "voxels";
  v.size_m = s;
  const int n_xy = static_cast<int>(std::ceil(13.5 / s));
  const int n_z = static_cast<int>(std::ceil((kHeight + 2 * s) / s));
  for (int k = -2; k < n_z; ++k) {
    const double z = (k + 0.5) * s;
    for (int j = -n_xy; j < n_xy; ++j) {
      for (int i = -n_xy; i < n_xy; ++i) {
        const double x = (i + 0.5) * s;
        const double y = (j + 0.5) * s;
        const double r = std::hypot(x, y);
        const double wall = wallRadius(std::atan2(y, x), std::clamp(z, 0.0, kHeight));
        const bool side = z >= 0.0 && z <= kHeight && r >= wall && r < wall + 2.0 * s;
        const bool cap = (z < 0.0 || z > kHeight) && r < wall + 2.0 * s;
        if (side || cap) v.centers.emplace_back(x, y, z);
      }
    }
  }
  return v;
}

Scene benchScene(int triangles, int voxels) {
  Scene s;
  s.meshes.push_back(stopeMesh(triangles));
  s.voxels.push_back(voxelShell(voxels));
  rope::render::LineSet tree;
  tree.name = "tree_a";
  for (int i = 0; i < 200; ++i) {
    const double t = 0.1 * i;
    tree.segments.push_back({{3 * std::cos(t), 3 * std::sin(t), 2 + 0.12 * i},
                             {3 * std::cos(t + 0.1), 3 * std::sin(t + 0.1), 2 + 0.12 * (i + 1)}});
  }
  s.lines.push_back(tree);
  rope::render::Polyline path;
  path.name = "rope_path";
  path.points = {{-5, -5, 1}, {0, 0, 15}, {4, 4, 28}};
  s.polylines.push_back(path);
  rope::render::MarkerSet home;
  home.name = "home";
  home.points = {{-5, -5, 1}};
  s.markers.push_back(home);
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

// Writes the frame to `path`. The image is encoded in memory first, so what fails here is the
// write: false (exit 7), and no partial file left behind.
bool saveFrame(const rope::render::Image& frame, const std::string& path) {
  try {
    rope::render::savePng(frame, path);
    return true;
  } catch (const rope::render::InputError& e) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(path, ec)) std::filesystem::remove(path, ec);
    std::cerr << "rope_bench_render: error: " << e.what() << "\n";
    return false;
  }
}

int main(int argc, char** argv) {
  CLI::App app{"Times OSMesa renders of a stope-like scene; prints medians in ms."};
  int width = 1600;
  int height = 1200;
  int runs = 5;
  int triangles = 100000;
  int voxels = 200000;
  std::vector<int> supersamples{1, 2};
  std::string out_png;
  app.add_option("--width", width, "image width, px")->capture_default_str();
  app.add_option("--height", height, "image height, px")->capture_default_str();
  app.add_option("--runs", runs, "timed runs per case")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--triangles", triangles, "approximate mesh triangle count")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--voxels", voxels, "approximate voxel count")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--supersample", supersamples, "supersampling factors to time")
      ->capture_default_str();
  app.add_option("--save", out_png, "write the last full-scene frame to this PNG");
  // Usage errors exit 2 with one line (rope's exit-code contract, sim/core/include/rope/sim/core/cli.h),
  // not CLI11's own codes.
  app.footer(
      "Exit codes: 0 done; 2 bad command line; 3 invalid value; 7 an output could not be written; "
      "70 internal error.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "rope_bench_render: error: " << e.what() << " (see --help)\n";
    return 2;
  }
  try {
    const Scene full = benchScene(triangles, voxels);
    const std::size_t tri_count = full.meshes[0].triangles.size();
    const std::size_t voxel_count = full.voxels[0].centers.size();
    struct Case {
      std::string name;
      Scene scene;
    };
    std::vector<Case> cases;
    cases.push_back({"mesh", full});
    cases.back().scene.voxels.clear();
    cases.push_back({"voxels", full});
    cases.back().scene.meshes.clear();
    cases.push_back({"mesh+voxels", full});
    rope::render::Image last;
    for (int ss : supersamples) {
      rope::render::RenderOptions o;
      o.width_px = width;
      o.height_px = height;
      o.supersample = ss;
      rope::render::Renderer renderer(o);
      if (ss == supersamples.front()) std::cout << "renderer: " << renderer.glRenderer() << "\n";
      for (const Case& c : cases) {
        (void)renderer.render(c.scene, rope::render::CameraPreset::kOblique);  // warm-up
        std::vector<double> ms;
        for (int r = 0; r < runs; ++r) {
          const auto t0 = std::chrono::steady_clock::now();
          last = renderer.render(c.scene, rope::render::CameraPreset::kOblique);
          const auto t1 = std::chrono::steady_clock::now();
          ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
          std::printf(
              "run case=%s width=%d height=%d supersample=%d triangles=%zu voxels=%zu "
              "run=%d ms=%.1f\n",
              c.name.c_str(), width, height, ss, c.scene.meshes.empty() ? 0 : tri_count,
              c.scene.voxels.empty() ? 0 : voxel_count, r, ms.back());
        }
        std::printf(
            "median case=%s width=%d height=%d supersample=%d triangles=%zu voxels=%zu "
            "runs=%d ms=%.1f\n",
            c.name.c_str(), width, height, ss, c.scene.meshes.empty() ? 0 : tri_count,
            c.scene.voxels.empty() ? 0 : voxel_count, runs, median(ms));
        std::fflush(stdout);
      }
    }
    std::fflush(stdout);
    if (std::ferror(stdout) != 0) {
      std::cerr << "rope_bench_render: error: standard output: write failed\n";
      return 7;
    }
    if (!out_png.empty() && !saveFrame(last, out_png)) return 7;
  } catch (const std::exception& e) {
    std::cerr << "rope_bench_render: error: " << e.what() << "\n";
    return dynamic_cast<const rope::render::InputError*>(&e) != nullptr ? 3 : 70;
  }
  return 0;
}
