#include "rope/planner/collision_checker.h"

#include <cmath>

namespace rope::planner {

bool Bounds::valid() const {
  return min_m.allFinite() && max_m.allFinite() && (max_m.array() > min_m.array()).all();
}

bool Bounds::contains(const Vec3& p) const {
  return (p.array() >= min_m.array()).all() && (p.array() <= max_m.array()).all();
}

}  // namespace rope::planner
