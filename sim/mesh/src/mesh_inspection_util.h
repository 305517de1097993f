// Helpers the mesh inspection's files share: union-find, number formatting and the six up axes.
#pragma once

#include "rope/sim/mesh/mesh_options.h"

#include <Eigen/Core>

#include <ios>
#include <sstream>
#include <string>
#include <vector>

namespace rope::sim::inspection {

inline int findRoot(std::vector<int>& parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

inline std::string fmt(double v, int precision = 2) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(precision);
  s << v;
  return s.str();
}

inline std::string vec(const Eigen::Vector3d& v, int precision = 2) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(precision);
  s << '[' << v.x() << ", " << v.y() << ", " << v.z() << ']';
  return s.str();
}

inline int pairOf(UpAxis a) { return static_cast<int>(a) % 3; }
inline bool isMinus(UpAxis a) { return static_cast<int>(a) >= 3; }
inline UpAxis axisOf(int pair, bool minus) { return static_cast<UpAxis>(pair + (minus ? 3 : 0)); }
inline UpAxis opposite(UpAxis a) { return axisOf(pairOf(a), !isMinus(a)); }
inline Eigen::Vector3d unit(UpAxis a) {
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  u[pairOf(a)] = isMinus(a) ? -1.0 : 1.0;
  return u;
}
// The axis a unit vector along a coordinate axis is (the largest component's).
inline UpAxis axisAlong(const Eigen::Vector3d& v) {
  Eigen::Index i = 0;
  v.cwiseAbs().maxCoeff(&i);
  return axisOf(static_cast<int>(i), v[i] < 0.0);
}

}  // namespace rope::sim::inspection
