#pragma once
// Private: whether escaping the rope's corridor can pay (RrtRopeOptions::escape_when_promising).

#include "rope/planner/collision_checker.h"
#include "rope/planner/termination.h"

#include <vector>

namespace rope::planner::detail {

// Whether some other corridor could be shorter than `path`, by a test of point lookups only.
// A rope in a poor corridor wraps an obstacle that a shorter path would pass on its other side
// (a column, a pillar between doors). For each run of up to four of the path's corners, the
// chord between the run's neighbours crosses the obstacle the run wraps; from the middle of the
// chord's longest blocked stretch, the test marches across the obstacle, away from the run, as far
// as a corner can lie from the chord and still give a path shorter than the run. It says yes when
// free space is found there: the far side is near enough to be worth a search. It says no for a
// rope held by walls or by obstacles wider than any gain (a drift, a stope's wall), where restarts
// and the continuation would spend their time for nothing. Also yes when `poll` fires (the caller
// stops anyway) and no for a path without corners.
[[nodiscard]] bool escapeCanPay(const CollisionChecker& checker, const std::vector<Vec3>& path,
                                TerminationPoll& poll);

}  // namespace rope::planner::detail
