#include "rope/planner/collision_checker.h"

#include "rope/planner/certify.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rope::planner {

bool Bounds::valid() const {
  return min_m.allFinite() && max_m.allFinite() && (max_m.array() > min_m.array()).all();
}

LambdaChecker::LambdaChecker(Bounds bounds, PointFn is_free, SegmentFn segment_free,
                             ClearanceFn clearance)
    : bounds_(bounds),
      is_free_(std::move(is_free)),
      segment_free_(std::move(segment_free)),
      clearance_(std::move(clearance)) {
  if (!bounds_.valid()) throw std::invalid_argument("LambdaChecker: bounds: not valid");
  if (!is_free_) throw std::invalid_argument("LambdaChecker: is_free: empty function");
  if (!segment_free_ && !clearance_) {
    throw std::invalid_argument("LambdaChecker: segment_free and clearance both empty");
  }
}

bool LambdaChecker::isFree(const Vec3& p) const { return bounds_.contains(p) && is_free_(p); }

bool LambdaChecker::isSegmentFree(const Vec3& a, const Vec3& b) const {
  if (!isFree(a) || !isFree(b)) return false;
  if (segment_free_) return segment_free_(a, b);
  return certifySegmentByClearance(*this, a, b) == Certification::kFree;
}

double LambdaChecker::clearance_m(const Vec3& p) const {
  if (!clearance_) return std::numeric_limits<double>::quiet_NaN();
  if (!bounds_.contains(p)) return 0.0;
  return clearance_(p);
}

ClearanceOffsetChecker::ClearanceOffsetChecker(const CollisionChecker& inner, double offset_m)
    : inner_(inner), offset_m_(offset_m) {
  if (!std::isfinite(offset_m) || offset_m < 0.0) {
    throw std::invalid_argument("ClearanceOffsetChecker: offset_m: must be >= 0 and finite (got " +
                                std::to_string(offset_m) + ")");
  }
}

}  // namespace rope::planner
