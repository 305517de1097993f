#pragma once
// Analytic test scenes as triangle meshes in a Bullet BVH shape, with exact ray oracles.

#include "rope/sim/perception/lidar.h"
#include "rope/sim/mesh/mesh.h"

#include <BulletCollision/CollisionShapes/btBvhTriangleMeshShape.h>
#include <BulletCollision/CollisionShapes/btTriangleIndexVertexArray.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <vector>

namespace rope::sim::test {

/// A body pose that stays at p (identity rotation) whatever the time.
inline PoseAtTime fixedPose(const Eigen::Vector3d& p) {
  return [p](double) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = p;
    return t;
  };
}

struct Scene {
  std::vector<float> vertices;  // xyz
  std::vector<int> indices;
  std::unique_ptr<btTriangleIndexVertexArray> array;
  std::unique_ptr<btBvhTriangleMeshShape> shape;

  int addVertex(const Eigen::Vector3d& v) {
    vertices.push_back(static_cast<float>(v.x()));
    vertices.push_back(static_cast<float>(v.y()));
    vertices.push_back(static_cast<float>(v.z()));
    return static_cast<int>(vertices.size() / 3 - 1);
  }
  void addTriangle(int a, int b, int c) { indices.insert(indices.end(), {a, b, c}); }
  void addQuad(int a, int b, int c, int d) {
    addTriangle(a, b, c);
    addTriangle(a, c, d);
  }
  [[nodiscard]] const btBvhTriangleMeshShape& target() const { return *shape; }
  [[nodiscard]] TriangleMesh mesh() const {
    TriangleMesh m;
    for (std::size_t i = 0; i < vertices.size(); i += 3) {
      m.vertices.emplace_back(vertices[i], vertices[i + 1], vertices[i + 2]);
    }
    for (std::size_t i = 0; i < indices.size(); i += 3) {
      m.triangles.emplace_back(indices[i], indices[i + 1], indices[i + 2]);
    }
    return m;
  }
  void build() {
    array = std::make_unique<btTriangleIndexVertexArray>(
        static_cast<int>(indices.size() / 3), indices.data(), 3 * static_cast<int>(sizeof(int)),
        static_cast<int>(vertices.size() / 3), vertices.data(),
        3 * static_cast<int>(sizeof(float)));
    shape = std::make_unique<btBvhTriangleMeshShape>(array.get(), true);
  }
};

// Closed box [-h, h] with each face split into n x n quads, turned by yaw_rad about z.
inline std::unique_ptr<Scene> boxRoom(const Eigen::Vector3d& h, int n = 4, double yaw_rad = 0.0) {
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  auto s = std::make_unique<Scene>();
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = -1; side <= 1; side += 2) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      std::vector<int> grid;
      for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
          Eigen::Vector3d p;
          p[axis] = side * h[axis];
          p[u] = -h[u] + 2.0 * h[u] * i / n;
          p[v] = -h[v] + 2.0 * h[v] * j / n;
          grid.push_back(s->addVertex(turn * p));
        }
      }
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          s->addQuad(grid[j * (n + 1) + i], grid[j * (n + 1) + i + 1],
                     grid[(j + 1) * (n + 1) + i + 1], grid[(j + 1) * (n + 1) + i]);
        }
      }
    }
  }
  s->build();
  return s;
}

// Sphere of radius r about the origin: latitude-longitude mesh.
inline std::unique_ptr<Scene> sphere(double r, int lat = 48, int lon = 96) {
  auto s = std::make_unique<Scene>();
  std::vector<int> idx;
  for (int i = 0; i <= lat; ++i) {
    const double th = std::numbers::pi * i / lat;
    for (int j = 0; j < lon; ++j) {
      const double ph = 2.0 * std::numbers::pi * j / lon;
      idx.push_back(s->addVertex(r * Eigen::Vector3d(std::sin(th) * std::cos(ph),
                                                     std::sin(th) * std::sin(ph), std::cos(th))));
    }
  }
  for (int i = 0; i < lat; ++i) {
    for (int j = 0; j < lon; ++j) {
      const int jn = (j + 1) % lon;
      s->addQuad(idx[i * lon + j], idx[i * lon + jn], idx[(i + 1) * lon + jn],
                 idx[(i + 1) * lon + j]);
    }
  }
  s->build();
  return s;
}

// Closed cylinder of radius r about the z axis from z0 to z1 (capped).
inline std::unique_ptr<Scene> cylinder(double r, double z0, double z1, int sides = 128,
                                       int rings = 16) {
  auto s = std::make_unique<Scene>();
  std::vector<int> idx;
  for (int k = 0; k <= rings; ++k) {
    const double z = z0 + (z1 - z0) * k / rings;
    for (int j = 0; j < sides; ++j) {
      const double ph = 2.0 * std::numbers::pi * j / sides;
      idx.push_back(s->addVertex({r * std::cos(ph), r * std::sin(ph), z}));
    }
  }
  for (int k = 0; k < rings; ++k) {
    for (int j = 0; j < sides; ++j) {
      const int jn = (j + 1) % sides;
      s->addQuad(idx[k * sides + j], idx[k * sides + jn], idx[(k + 1) * sides + jn],
                 idx[(k + 1) * sides + j]);
    }
  }
  const int bottom = s->addVertex({0, 0, z0});
  const int top = s->addVertex({0, 0, z1});
  for (int j = 0; j < sides; ++j) {
    const int jn = (j + 1) % sides;
    s->addTriangle(bottom, idx[jn], idx[j]);
    s->addTriangle(top, idx[rings * sides + j], idx[rings * sides + jn]);
  }
  s->build();
  return s;
}

// Exact nearest intersection of a ray with the scene's triangles (brute force, double).
inline double bruteForceRange(const Scene& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = std::numeric_limits<double>::infinity();
  auto vtx = [&](int i) {
    return Eigen::Vector3d(s.vertices[3 * i], s.vertices[3 * i + 1], s.vertices[3 * i + 2]);
  };
  for (std::size_t t = 0; t < s.indices.size(); t += 3) {
    const Eigen::Vector3d a = vtx(s.indices[t]), b = vtx(s.indices[t + 1]),
                          c = vtx(s.indices[t + 2]);
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double den = n.dot(d);
    if (std::abs(den) < 1e-15) continue;
    const double tt = n.dot(a - o) / den;
    if (tt < 0.0 || tt >= best) continue;
    const Eigen::Vector3d p = o + tt * d;
    const double w0 = (b - a).cross(p - a).dot(n), w1 = (c - b).cross(p - b).dot(n),
                 w2 = (a - c).cross(p - c).dot(n);
    const double eps = -1e-9 * n.squaredNorm();
    if (w0 >= eps && w1 >= eps && w2 >= eps) best = tt;
  }
  return best;
}

}  // namespace rope::sim::test
