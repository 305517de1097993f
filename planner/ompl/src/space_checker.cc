#include "space_checker.h"

#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <typeinfo>

namespace rope::geometric::detail {

namespace ob = ompl::base;
using rope::planner::Vec3;

bool isPlainR3(const ob::SpaceInformation& si) {
  const ob::StateSpace& space = *si.getStateSpace();
  return typeid(space) == typeid(ob::RealVectorStateSpace) && space.getDimension() == 3;
}

SpaceChecker::SpaceChecker(const ob::SpaceInformation& si)
    : si_(si), checker_(si), a_(si.allocState()), b_(si.allocState()) {
  const auto& rb = si.getStateSpace()->as<ob::RealVectorStateSpace>()->getBounds();
  for (int k = 0; k < 3; ++k) {
    bounds_.min_m[k] = rb.low[static_cast<std::size_t>(k)];
    bounds_.max_m[k] = rb.high[static_cast<std::size_t>(k)];
  }
  const auto type = si.getStateValidityChecker()->getSpecs().clearanceComputationType;
  has_clearance_ = type == ob::StateValidityCheckerSpecs::EXACT ||
                   type == ob::StateValidityCheckerSpecs::BOUNDED_APPROXIMATE;
}

SpaceChecker::~SpaceChecker() {
  si_.freeState(a_);
  si_.freeState(b_);
}

Vec3 SpaceChecker::toVec(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1], r->values[2]};
}

void SpaceChecker::set(ob::State* s, const Vec3& p) {
  auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  for (int k = 0; k < 3; ++k) r->values[k] = p[k];
}

bool SpaceChecker::isFree(const Vec3& p) const {
  if (!bounds_.contains(p)) return false;
  set(a_, p);
  return si_.isValid(a_);
}

bool SpaceChecker::isSegmentFree(const Vec3& a, const Vec3& b) const {
  // The bounds are a box: a segment with both ends inside stays inside.
  if (!isFree(a) || !bounds_.contains(b)) return false;
  set(a_, a);
  set(b_, b);
  ++motion_checks_;
  return checker_.checkMotion(a_, b_);
}

double SpaceChecker::clearance_m(const Vec3& p) const {
  if (!has_clearance_) return std::numeric_limits<double>::quiet_NaN();
  if (!bounds_.contains(p)) return 0.0;
  set(a_, p);
  if (!si_.isValid(a_)) return 0.0;
  const double to_bounds = std::min((p - bounds_.min_m).minCoeff(), (bounds_.max_m - p).minCoeff());
  return std::min(si_.getStateValidityChecker()->clearance(a_), to_bounds);
}

}  // namespace rope::geometric::detail
