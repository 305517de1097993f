#include "rope/sim/scenario/world_generator.h"

#include "rope/sim/core/errors.h"
#include "vtk_smp_sequential.h"

#include <vtkCellArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace rope::sim {
namespace {

using V3 = Eigen::Vector3d;

// ---- seeded noise (our own, so the bytes do not depend on a library's distributions) ---------

std::uint64_t mix64(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}

// A value in [-1, 1] for an integer lattice point.
double latticeValue(std::int64_t x, std::int64_t y, std::int64_t z, std::uint64_t seed) {
  std::uint64_t h = mix64(seed ^ 0x9e3779b97f4a7c15ULL);
  h = mix64(h ^ static_cast<std::uint64_t>(x));
  h = mix64(h ^ static_cast<std::uint64_t>(y));
  h = mix64(h ^ static_cast<std::uint64_t>(z));
  return static_cast<double>(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

double fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }

// Smooth value noise in [-1, 1], unit lattice.
double valueNoise(const V3& p, std::uint64_t seed) {
  const double fx = std::floor(p.x());
  const double fy = std::floor(p.y());
  const double fz = std::floor(p.z());
  const auto ix = static_cast<std::int64_t>(fx);
  const auto iy = static_cast<std::int64_t>(fy);
  const auto iz = static_cast<std::int64_t>(fz);
  const double u = fade(p.x() - fx);
  const double v = fade(p.y() - fy);
  const double w = fade(p.z() - fz);
  auto L = [&](int dx, int dy, int dz) { return latticeValue(ix + dx, iy + dy, iz + dz, seed); };
  auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
  const double x00 = lerp(L(0, 0, 0), L(1, 0, 0), u);
  const double x10 = lerp(L(0, 1, 0), L(1, 1, 0), u);
  const double x01 = lerp(L(0, 0, 1), L(1, 0, 1), u);
  const double x11 = lerp(L(0, 1, 1), L(1, 1, 1), u);
  return lerp(lerp(x00, x10, v), lerp(x01, x11, v), w);
}

// Fractal sum of octaves, amplitude about [-1, 1].
double fbm(const V3& p, std::uint64_t seed, int octaves) {
  double sum = 0.0;
  double amp = 1.0;
  double norm = 0.0;
  V3 q = p;
  for (int o = 0; o < octaves; ++o) {
    sum += amp * valueNoise(q, seed + 0x632be59bd9b4e019ULL * static_cast<std::uint64_t>(o + 1));
    norm += amp;
    amp *= 0.5;
    q = q * 2.0 + V3(17.31, -9.77, 5.13);
  }
  return sum / norm;
}

// ---- signed distance pieces (free-space fields: positive inside the cavity) ------------------

// Signed distance to an axis-aligned box (negative inside), rounded by r.
double sdBox(const V3& p, const V3& centre, const V3& half, double r = 0.0) {
  const V3 q = (p - centre).cwiseAbs() - (half - V3::Constant(r));
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - r;
}

// Polynomial smooth maximum (union of cavities) and minimum, blending over k metres.
double smax(double a, double b, double k) {
  const double h = std::clamp(0.5 + 0.5 * (a - b) / k, 0.0, 1.0);
  return b + (a - b) * h + k * h * (1.0 - h);
}
double smin(double a, double b, double k) { return -smax(-a, -b, k); }

struct WorldField {
  std::function<double(const V3&)> field;
  V3 lo, hi;      // grid box (rock must fill its border)
  V3 seed_point;  // a point in the main cavity
};

// env1: a straight drift (4.5 m wide, 4 m high) from the home end at x = 0 into the low end of a
// wide, flat stope dipping 30 degrees upwards (25 m along the dip, 15 m along the strike, 5 m thick).
WorldField env1(std::uint64_t seed) {
  const V3 u(0.8660254037844386, 0.0, 0.5);   // down-dip -> up-dip
  const V3 v(0.0, 1.0, 0.0);                  // strike
  const V3 w(-0.5, 0.0, 0.8660254037844386);  // slab normal
  const V3 origin(21.0, 0.0, 0.0);
  WorldField wf;
  wf.field = [=](const V3& p) {
    const double drift = -sdBox(p, V3(12.0, 0.0, 2.0), V3(12.0, 2.25, 2.0), 0.8);
    const V3 d = p - origin;
    V3 local(d.dot(u), d.dot(v), d.dot(w));
    // Gentle undulation of the slab (thickness and floor), metres.
    local.z() += 0.6 * fbm(V3(local.x() / 9.0, local.y() / 9.0, 0.5), seed + 11, 2);
    const double slab = -sdBox(local, V3(12.5, 0.0, 2.5), V3(12.5, 7.5, 2.5), 1.5);
    const double f = smax(drift, slab, 1.5);
    return f + 0.28 * fbm(p / 2.2, seed, 3);
  };
  wf.lo = V3(-2.0, -10.0, -2.5);
  wf.hi = V3(46.0, 10.0, 20.0);
  wf.seed_point = V3(2.5, 0.0, 1.8);
  return wf;
}

// env2 and the depth worlds: a roughly cylindrical stope of the given height, radius 6-8 m varying
// with height and direction, rough walls, a rounded roof, two drifts opening near the top.
WorldField cylinderStope(std::uint64_t seed, double height_m) {
  const double h = height_m;
  WorldField wf;
  wf.field = [=](const V3& p) {
    const double rho = std::hypot(p.x(), p.y());
    const double inv = rho > 1e-9 ? 1.0 / rho : 0.0;
    // Radius: 7 m +- 1 m over the height and the direction around the axis.
    const V3 dir(p.x() * inv * 1.3, p.y() * inv * 1.3, p.z() / 7.0);
    const double radius = 7.0 + 0.95 * fbm(dir, seed + 3, 2);
    const double wall = radius - rho;
    const double floor = p.z() - 0.0;
    const double roof = h - p.z();
    const double stope = smin(smin(wall, floor, 2.0), roof, 3.0);
    // Main drift towards +x (home), a second one towards -y.
    const double drift1 = -sdBox(p, V3(radius * 0.0 + 12.0, 0.0, h - 4.5), V3(7.0, 2.25, 2.0), 0.8);
    const double drift2 = -sdBox(p, V3(0.0, -11.5, h - 6.5), V3(2.25, 6.0, 2.0), 0.8);
    const double f = smax(smax(stope, drift1, 1.2), drift2, 1.2);
    return f + 0.35 * fbm(p / 2.0, seed, 3);
  };
  wf.lo = V3(-10.0, -19.0, -2.0);
  wf.hi = V3(20.5, 10.0, h + 2.0);
  wf.seed_point = V3(0.0, 0.0, std::min(3.0, h / 2.0));
  return wf;
}

// env3: an indoor hall of 3 x 2 rooms (11 m x 9 m, 4 m high), 0.8 m walls with doorways, columns.
WorldField env3(std::uint64_t seed) {
  struct Box {
    V3 c, h;
  };
  std::vector<Box> cavities;
  const double room_x = 11.0;
  const double room_y = 9.0;
  const double wall = 0.8;
  const double height = 4.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 2; ++j) {
      const double x0 = i * (room_x + wall);
      const double y0 = j * (room_y + wall);
      cavities.push_back({V3(x0 + room_x / 2, y0 + room_y / 2, height / 2),
                          V3(room_x / 2, room_y / 2, height / 2)});
    }
  }
  // 2.4 m: the UAV (0.4 m radius, 0.2 m margin) must fit through on the voxel map too, whose
  // conservative distance bound loses up to sqrt(3) x 0.2 m on each side.
  const double door_w = 2.4;
  const double door_h = 2.8;
  auto doorX = [&](double x_wall, double y_mid) {  // through a wall normal to x
    return Box{V3(x_wall, y_mid, door_h / 2), V3(wall, door_w / 2, door_h / 2)};
  };
  auto doorY = [&](double x_mid, double y_wall) {  // through a wall normal to y
    return Box{V3(x_mid, y_wall, door_h / 2), V3(door_w / 2, wall, door_h / 2)};
  };
  const double wx1 = room_x + wall / 2;        // wall between columns 0 and 1
  const double wx2 = 2 * room_x + 1.5 * wall;  // wall between columns 1 and 2
  const double wy = room_y + wall / 2;         // wall between rows 0 and 1
  cavities.push_back(doorX(wx1, 7.4));         // room (0,0) -> (1,0), high side
  cavities.push_back(doorY(13.6, wy));         // room (1,0) -> (1,1), left side
  cavities.push_back(doorX(wx2, 17.6));        // room (1,1) -> (2,1), far side
  cavities.push_back(doorY(32.6, wy));         // room (2,1) -> (2,0), right side
  cavities.push_back(doorY(3.0, wy));          // room (0,0) -> (0,1), a dead-end side room
  const std::vector<Box> columns = {
      {V3(6.0, 4.5, 2.0), V3(0.4, 0.4, 2.5)},   {V3(17.5, 3.5, 2.0), V3(0.4, 0.4, 2.5)},
      {V3(18.0, 14.0, 2.0), V3(0.4, 0.4, 2.5)}, {V3(28.5, 15.0, 2.0), V3(0.4, 0.4, 2.5)},
      {V3(29.0, 5.5, 2.0), V3(0.4, 0.4, 2.5)},  {V3(6.0, 14.3, 2.0), V3(0.4, 0.4, 2.5)}};
  WorldField wf;
  wf.field = [=](const V3& p) {
    double f = -std::numeric_limits<double>::infinity();
    for (const Box& b : cavities) f = std::max(f, -sdBox(p, b.c, b.h, 0.05));
    for (const Box& b : columns) f = std::min(f, sdBox(p, b.c, b.h, 0.05));
    return f + 0.03 * fbm(p / 1.5, seed, 2);
  };
  wf.lo = V3(-1.5, -1.5, -1.5);
  wf.hi = V3(3 * room_x + 2 * wall + 1.5, 2 * room_y + wall + 1.5, height + 1.5);
  wf.seed_point = V3(2.0, 2.0, 1.5);
  return wf;
}

const std::vector<WorldInfo> kCatalogue = {
    {"env1", "a 24 m drift into a 25 m x 15 m x 5 m stope dipping 30 degrees (paper's Env. 1)",
     0.25},
    {"env2", "a 30 m tall cylindrical stope, radius 6-8 m, drifts at the top (paper's Env. 2)",
     0.25},
    {"env3", "an indoor hall of 3 x 2 rooms with doorways and columns (paper's Env. 3)", 0.25},
    {"stope-depth-30", "the env2 stope 30 m deep", 0.25},
    {"stope-depth-60", "the env2 stope 60 m deep", 0.25},
    {"stope-depth-120", "the env2 stope 120 m deep", 0.3},
    {"stope-depth-200", "the env2 stope 200 m deep", 0.4},
};

WorldField worldField(const std::string& name, std::uint64_t seed) {
  if (name == "env1") return env1(seed);
  if (name == "env2") return cylinderStope(seed, 30.0);
  if (name == "env3") return env3(seed);
  if (name == "stope-depth-30") return cylinderStope(seed, 30.0);
  if (name == "stope-depth-60") return cylinderStope(seed, 60.0);
  if (name == "stope-depth-120") return cylinderStope(seed, 120.0);
  if (name == "stope-depth-200") return cylinderStope(seed, 200.0);
  std::string names;
  for (const auto& w : kCatalogue) names += (names.empty() ? "" : ", ") + w.name;
  throw InputError("", "env", name, "unknown world (known: " + names + ")");
}

// Keeps the cavity that holds the seed point (6-connected free cells) and the rock connected to
// the grid border; every other pocket changes sides. Values are mirrored, so the field stays smooth.
void keepMainComponents(std::vector<float>& f, const std::array<int, 3>& n,
                        std::size_t seed_index) {
  const std::size_t total = f.size();
  std::vector<std::uint8_t> seen(total, 0);
  std::vector<std::size_t> stack;
  auto flood = [&](bool free_side) {
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      const int x = static_cast<int>(i % n[0]);
      const int y = static_cast<int>((i / n[0]) % n[1]);
      const int z = static_cast<int>(i / (static_cast<std::size_t>(n[0]) * n[1]));
      const std::array<std::array<int, 3>, 6> nb = {{{x - 1, y, z},
                                                     {x + 1, y, z},
                                                     {x, y - 1, z},
                                                     {x, y + 1, z},
                                                     {x, y, z - 1},
                                                     {x, y, z + 1}}};
      for (const auto& c : nb) {
        if (c[0] < 0 || c[1] < 0 || c[2] < 0 || c[0] >= n[0] || c[1] >= n[1] || c[2] >= n[2]) {
          continue;
        }
        const std::size_t j =
            static_cast<std::size_t>(c[0]) +
            static_cast<std::size_t>(n[0]) * (c[1] + static_cast<std::size_t>(n[1]) * c[2]);
        if (seen[j] || ((f[j] > 0.0F) != free_side)) continue;
        seen[j] = 1;
        stack.push_back(j);
      }
    }
  };
  if (!(f[seed_index] > 0.0F)) {
    throw std::logic_error("world generator: the seed point is not in the cavity");
  }
  seen[seed_index] = 1;
  stack.push_back(seed_index);
  flood(true);
  for (std::size_t i = 0; i < total; ++i) {
    if (f[i] > 0.0F && !seen[i]) f[i] = -f[i];
  }
  // Rock from the border (index 0 is a border cell, rock by construction).
  std::fill(seen.begin(), seen.end(), 0);
  seen[0] = 1;
  stack.push_back(0);
  flood(false);
  for (std::size_t i = 0; i < total; ++i) {
    if (!(f[i] > 0.0F) && !seen[i]) f[i] = f[i] < 0.0F ? -f[i] : 1e-4F;
  }
}

}  // namespace

const std::vector<WorldInfo>& worldCatalogue() { return kCatalogue; }

TriangleMesh generateWorld(const std::string& name, std::uint64_t seed, double resolution_m) {
  const WorldField wf = worldField(name, seed);
  double res = resolution_m;
  if (res == 0.0) {
    for (const auto& w : kCatalogue) {
      if (w.name == name) res = w.default_resolution_m;
    }
  }
  if (!std::isfinite(res) || res < 0.05 || res > 2.0) {
    std::ostringstream v;
    v << resolution_m;
    throw InputError("", "resolution", v.str(), "grid step must be 0 (default) or in [0.05, 2] m");
  }
  // A small odd offset keeps flat walls off the grid planes, so no sample is exactly zero.
  const V3 origin = wf.lo - V3(0.0137, 0.0211, 0.0173);
  std::array<int, 3> n{};
  for (int k = 0; k < 3; ++k) n[k] = static_cast<int>(std::ceil((wf.hi[k] - origin[k]) / res)) + 1;
  const std::size_t total = static_cast<std::size_t>(n[0]) * n[1] * n[2];
  std::vector<float> f(total);
  const auto min_abs = static_cast<float>(2e-3 * res);
  for (int z = 0; z < n[2]; ++z) {
    for (int y = 0; y < n[1]; ++y) {
      for (int x = 0; x < n[0]; ++x) {
        const std::size_t i =
            static_cast<std::size_t>(x) +
            static_cast<std::size_t>(n[0]) * (y + static_cast<std::size_t>(n[1]) * z);
        const bool border =
            x == 0 || y == 0 || z == 0 || x == n[0] - 1 || y == n[1] - 1 || z == n[2] - 1;
        if (border) {
          f[i] = -1.0F;
          continue;
        }
        const V3 p = origin + res * V3(x, y, z);
        auto v = static_cast<float>(wf.field(p));
        // Keep samples off zero: a crossing at a grid point would give coincident vertices.
        if (std::abs(v) < min_abs) v = v < 0.0F ? -min_abs : min_abs;
        f[i] = v;
      }
    }
  }
  const Eigen::Vector3d s = ((wf.seed_point - origin) / res).array().round();
  const std::size_t seed_index =
      static_cast<std::size_t>(s.x()) +
      static_cast<std::size_t>(n[0]) *
          (static_cast<std::size_t>(s.y()) +
           static_cast<std::size_t>(n[1]) * static_cast<std::size_t>(s.z()));
  keepMainComponents(f, n, seed_index);

  // Sequential SMP backend: the output order must not depend on threads.
  if (!detail::useSequentialVtkSmp()) {
    throw std::logic_error("world generator: VTK has no sequential SMP backend");
  }
  vtkNew<vtkImageData> image;
  image->SetDimensions(n[0], n[1], n[2]);
  image->SetOrigin(origin.x(), origin.y(), origin.z());
  image->SetSpacing(res, res, res);
  vtkNew<vtkFloatArray> scalars;
  scalars->SetName("free_space_distance_m");
  scalars->SetNumberOfComponents(1);
  scalars->SetNumberOfTuples(static_cast<vtkIdType>(total));
  std::memcpy(scalars->GetPointer(0), f.data(), total * sizeof(float));
  image->GetPointData()->SetScalars(scalars);

  vtkNew<vtkFlyingEdges3D> mc;
  mc->SetInputData(image);
  mc->SetValue(0, 0.0);
  mc->ComputeNormalsOff();
  mc->ComputeGradientsOff();
  mc->ComputeScalarsOff();
  mc->InterpolateAttributesOff();
  mc->Update();
  vtkPolyData* poly = mc->GetOutput();

  TriangleMesh mesh;
  vtkPoints* points = poly->GetPoints();
  if (points == nullptr || poly->GetNumberOfPolys() == 0) {
    throw std::logic_error("world generator: marching cubes produced no surface for " + name);
  }
  mesh.vertices.reserve(static_cast<std::size_t>(points->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i) {
    double q[3];
    points->GetPoint(i, q);
    mesh.vertices.emplace_back(static_cast<float>(q[0]), static_cast<float>(q[1]),
                               static_cast<float>(q[2]));
  }
  vtkCellArray* polys = poly->GetPolys();
  mesh.triangles.reserve(static_cast<std::size_t>(polys->GetNumberOfCells()));
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < polys->GetNumberOfCells(); ++c) {
    polys->GetCellAtId(c, ids);
    if (ids->GetNumberOfIds() != 3) continue;
    mesh.triangles.emplace_back(static_cast<int>(ids->GetId(0)), static_cast<int>(ids->GetId(1)),
                                static_cast<int>(ids->GetId(2)));
  }
  // Triangles must face the cavity.
  if (enclosedVolume_m3(mesh) < 0.0) {
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  }
  return mesh;
}

}  // namespace rope::sim
