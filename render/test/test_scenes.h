#pragma once
// Analytic scenes shared by the render tests (test-only header).

#include "rope/render/camera.h"
#include "rope/render/errors.h"
#include "rope/render/image.h"
#include "rope/render/scene.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace rope::render::test {

// Runs f, expects an InputError and returns it (a failure is recorded when none is thrown).
template <typename F>
InputError expectInputError(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError thrown";
  return InputError("", "", "", "");
}

// Adds a quad subdivided into n x n cells: corner o, edges u and v; triangles are wound
// counter-clockwise seen from the side u x v points to.
inline void addGridQuad(TriangleMesh& m, const Eigen::Vector3f& o, const Eigen::Vector3f& u,
                        const Eigen::Vector3f& v, int n) {
  const int base = static_cast<int>(m.vertices.size());
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      m.vertices.push_back(o + u * (static_cast<float>(i) / n) + v * (static_cast<float>(j) / n));
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = base + j * (n + 1) + i;
      m.triangles.emplace_back(a, a + 1, a + n + 2);
      m.triangles.emplace_back(a, a + n + 2, a + n + 1);
    }
  }
}

// A closed box room [0, 20] x [0, 10] x [0, 8] m whose faces point inwards (into the free space).
inline TriangleMesh boxRoom(int n = 4) {
  TriangleMesh m;
  m.name = "stope";
  const Eigen::Vector3f lo(0, 0, 0);
  const Eigen::Vector3f hi(20, 10, 8);
  const Eigen::Vector3f x(hi.x(), 0, 0);
  const Eigen::Vector3f y(0, hi.y(), 0);
  const Eigen::Vector3f z(0, 0, hi.z());
  addGridQuad(m, lo, x, y, n);      // floor, normal +z
  addGridQuad(m, lo + z, y, x, n);  // ceiling, normal -z
  addGridQuad(m, lo, z, x, n);      // y = 0 wall, normal +y
  addGridQuad(m, lo + y, x, z, n);  // y = 10 wall, normal -y
  addGridQuad(m, lo, y, z, n);      // x = 0 wall, normal +x
  addGridQuad(m, lo + x, z, y, n);  // x = 20 wall, normal -x
  m.computeNormals();
  return m;
}

// Adds a closed box [lo, hi] whose faces point inwards (a room, a drift) to `m`.
inline void addBoxRoom(TriangleMesh& m, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                       int n = 4) {
  const Eigen::Vector3f d = hi - lo;
  const Eigen::Vector3f x(d.x(), 0, 0);
  const Eigen::Vector3f y(0, d.y(), 0);
  const Eigen::Vector3f z(0, 0, d.z());
  addGridQuad(m, lo, x, y, n);
  addGridQuad(m, lo + z, y, x, n);
  addGridQuad(m, lo, z, x, n);
  addGridQuad(m, lo + y, x, z, n);
  addGridQuad(m, lo, y, z, n);
  addGridQuad(m, lo + x, z, y, n);
}

// Adds to `v` a shell of cubes of v.size_m just outside the box [lo, hi] (its mapped walls).
inline void addVoxelShell(VoxelSet& v, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const double s = v.size_m;
  const Eigen::Array3i n = ((hi - lo).array() / s).round().cast<int>();
  for (int i = -1; i <= n.x(); ++i) {
    for (int j = -1; j <= n.y(); ++j) {
      for (int k = -1; k <= n.z(); ++k) {
        if (i == -1 || i == n.x() || j == -1 || j == n.y() || k == -1 || k == n.z()) {
          v.centers.emplace_back(lo.x() + s * (i + 0.5), lo.y() + s * (j + 0.5),
                                 lo.z() + s * (k + 0.5));
        }
      }
    }
  }
}

// The room plus trees, paths and markers inside it, at mid-depth (y = 5).
inline Scene roomScene() {
  Scene s;
  s.meshes.push_back(boxRoom());
  LineSet a;
  a.name = "tree_a";
  a.color = colors::kTreeA;
  a.width_px = 3.0F;
  a.segments = {{{2, 5, 1.5}, {6, 5, 1.5}}, {{6, 5, 1.5}, {6, 5, 4.0}}, {{6, 5, 1.5}, {9, 5, 1.0}}};
  s.lines.push_back(a);
  LineSet b;
  b.name = "tree_b";
  b.color = colors::kTreeB;
  b.width_px = 3.0F;
  b.segments = {
      {{18, 5, 6.5}, {14, 5, 6.5}}, {{14, 5, 6.5}, {14, 5, 4.0}}, {{14, 5, 6.5}, {11, 5, 7.0}}};
  s.lines.push_back(b);
  Polyline raw;
  raw.name = "raw_path";
  raw.color = colors::kRawPath;
  raw.width_px = 3.0F;
  raw.points = {{2, 5, 1.5}, {6, 5, 1.5}, {6, 5, 4.0}, {14, 5, 4.0}, {14, 5, 6.5}, {18, 5, 6.5}};
  s.polylines.push_back(raw);
  Polyline rope;
  rope.name = "rope_path";
  rope.color = colors::kRopePath;
  rope.width_px = 5.0F;
  rope.points = {{2, 5, 1.5}, {18, 5, 6.5}};
  s.polylines.push_back(rope);
  MarkerSet end;
  end.name = "mission_end";
  end.color = colors::kMissionEnd;
  end.radius_m = 0.6;
  end.points = {{2, 5, 1.5}};
  s.markers.push_back(end);
  MarkerSet home;
  home.name = "home";
  home.color = colors::kHome;
  home.radius_m = 0.6;
  home.points = {{18, 5, 6.5}};
  s.markers.push_back(home);
  return s;
}

// The room's walls as a shell of 0.5 m voxels just outside the mesh (like an OctoMap of it).
inline VoxelSet voxelShell() {
  VoxelSet v;
  v.name = "voxels";
  v.size_m = 0.5;
  for (int i = -1; i <= 40; ++i) {
    for (int j = -1; j <= 20; ++j) {
      for (int k = -1; k <= 16; ++k) {
        if (i == -1 || i == 40 || j == -1 || j == 20 || k == -1 || k == 16) {
          v.centers.emplace_back(0.25 + 0.5 * i, 0.25 + 0.5 * j, 0.25 + 0.5 * k);
        }
      }
    }
  }
  return v;
}

// Pixel position of world point p in an image of w x h seen by `cam`, computed independently of
// the renderer (gluLookAt / gluPerspective conventions). Returns false behind the camera.
inline bool project(const Camera& cam, const Eigen::Vector3d& p, int w, int h,
                    Eigen::Vector2d& px) {
  const Eigen::Vector3d f = (cam.target - cam.eye).normalized();
  const Eigen::Vector3d r = f.cross(cam.up).normalized();
  const Eigen::Vector3d u = r.cross(f);
  const Eigen::Vector3d d = p - cam.eye;
  const double z = d.dot(f);
  if (z <= 0.0) return false;
  const double t = std::tan(cam.fov_y_deg * 3.14159265358979323846 / 360.0);
  const double aspect = static_cast<double>(w) / h;
  const double nx = d.dot(r) / (z * t * aspect);
  const double ny = d.dot(u) / (z * t);
  px = Eigen::Vector2d((nx + 1.0) * 0.5 * w, (1.0 - ny) * 0.5 * h);
  return true;
}

inline Color pixel(const Image& im, int x, int y) {
  const std::uint8_t* p = im.at(x, y);
  return {p[0] / 255.0F, p[1] / 255.0F, p[2] / 255.0F};
}

inline float colorDistance(const Color& a, const Color& b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

// Counts pixels within `tol` (max channel difference, in [0, 1]) of colour c.
inline int countNear(const Image& im, const Color& c, float tol) {
  int n = 0;
  for (int y = 0; y < im.height(); ++y) {
    for (int x = 0; x < im.width(); ++x) n += colorDistance(pixel(im, x, y), c) <= tol ? 1 : 0;
  }
  return n;
}

}  // namespace rope::render::test
