#include "rope/planner_ompl/ompl_peer.h"

#include "rope/planner/certify.h"
#include "rope/planner/rope_shortener.h"
#include "rope/geometric/rrt_rope.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>

namespace rope::planner {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

Vec3 toVec(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1], r->values[2]};
}

class Validity final : public ob::StateValidityChecker {
 public:
  Validity(const ob::SpaceInformationPtr& si, const CollisionChecker& checker, std::uint64_t& count)
      : ob::StateValidityChecker(si), checker_(checker), count_(count) {}
  bool isValid(const ob::State* s) const override {
    ++count_;
    return checker_.isFree(toVec(s));
  }

 private:
  const CollisionChecker& checker_;
  std::uint64_t& count_;
};

class Motion final : public ob::MotionValidator {
 public:
  Motion(const ob::SpaceInformationPtr& si, const CollisionChecker& checker, std::uint64_t& count)
      : ob::MotionValidator(si), checker_(checker), count_(count) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    ++count_;
    if (checker_.isSegmentFree(toVec(s1), toVec(s2))) {
      ++valid_;
      return true;
    }
    ++invalid_;
    return false;
  }

  // The last valid state by bisection on the free prefix of the segment.
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    const Vec3 a = toVec(s1);
    const Vec3 b = toVec(s2);
    double lo = 0.0;
    double hi = 1.0;
    for (int k = 0; k < 20; ++k) {
      const double mid = 0.5 * (lo + hi);
      ++count_;
      if (checker_.isSegmentFree(a, a + (b - a) * mid)) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    if (last_valid.first != nullptr)
      si_->getStateSpace()->interpolate(s1, s2, lo, last_valid.first);
    last_valid.second = lo;
    return false;
  }

 private:
  const CollisionChecker& checker_;
  std::uint64_t& count_;
};

std::once_flag g_seed_once;
std::optional<std::uint64_t> g_seed;
std::mutex g_seed_mutex;

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The state space of R^3 over `bounds`, its states and motions checked by `checker` (the calls
// counted in point_checks and segment_checks).
ob::SpaceInformationPtr makeSpaceInformation(const CollisionChecker& checker, const Bounds& bounds,
                                             std::uint64_t& point_checks,
                                             std::uint64_t& segment_checks) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds rb(3);
  for (int k = 0; k < 3; ++k) {
    rb.setLow(static_cast<unsigned>(k), bounds.min_m[k]);
    rb.setHigh(static_cast<unsigned>(k), bounds.max_m[k]);
  }
  space->setBounds(rb);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<Validity>(si, checker, point_checks));
  si->setMotionValidator(std::make_shared<Motion>(si, checker, segment_checks));
  si->setup();
  return si;
}

// The query from start to goal, for the shortest path.
ob::ProblemDefinitionPtr makeProblem(const ob::SpaceInformationPtr& si, const Vec3& start,
                                     const Vec3& goal) {
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(si->getStateSpace());
  ob::ScopedState<> g(si->getStateSpace());
  for (unsigned k = 0; k < 3; ++k) {
    s[k] = start[k];
    g[k] = goal[k];
  }
  pdef->setStartAndGoalStates(s, g);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  return pdef;
}

// The OMPL planner of the peer, set up on the query.
ob::PlannerPtr makePlanner(const OmplPeerOptions& options, const ob::SpaceInformationPtr& si,
                           const ob::ProblemDefinitionPtr& pdef) {
  ob::PlannerPtr planner;
  switch (options.kind) {
    case OmplPeerKind::kRrtConnectSimplifyMax:
    case OmplPeerKind::kRrtConnectShortcut:
    case OmplPeerKind::kRrtConnectRope: {
      auto p = std::make_shared<og::RRTConnect>(si);
      if (options.range_m > 0.0) p->setRange(options.range_m);
      planner = p;
      break;
    }
    case OmplPeerKind::kInformedRrtStar: {
      auto p = std::make_shared<og::InformedRRTstar>(si);
      if (options.range_m > 0.0) p->setRange(options.range_m);
      planner = p;
      break;
    }
    case OmplPeerKind::kBitStar:
      planner = std::make_shared<og::BITstar>(si);
      break;
    case OmplPeerKind::kRrtRope: {
      auto p = std::make_shared<rope::geometric::RRTRope>(si);
      p->setDelta(options.delta_m);
      planner = p;
      break;
    }
  }
  planner->setProblemDefinition(pdef);
  planner->setup();
  return planner;
}

// `path` with intermediate nodes every delta_m at most, as the rope needs them (eq. 2).
std::vector<Vec3> densified(const std::vector<Vec3>& path, double delta_m) {
  std::vector<Vec3> dense{path.front()};
  for (std::size_t k = 1; k < path.size(); ++k) {
    const double len = (path[k] - path[k - 1]).norm();
    const auto pieces = std::max<long>(1, static_cast<long>(std::ceil(len / delta_m)));
    for (long j = 1; j <= pieces; ++j) {
      dense.push_back(j == pieces ? path[k]
                                  : Vec3(path[k - 1] + (path[k] - path[k - 1]) *
                                                           (static_cast<double>(j) / pieces)));
    }
  }
  return dense;
}

// The peer's path after its shortener: OMPL's simplifyMax or shortcutPath, or the rope
// (shortenPath, on the path with nodes every delta; its segment checks added to
// segment_checks, its shortcuts and passes to stats), or as found.
std::vector<Vec3> shortenedPath(const OmplPeerOptions& options, const ob::SpaceInformationPtr& si,
                                const ob::ProblemDefinitionPtr& pdef, og::PathGeometric& path,
                                const CollisionChecker& checker,
                                const TerminationCondition& termination,
                                std::uint64_t& segment_checks, PlannerStats& stats) {
  if (options.kind == OmplPeerKind::kRrtConnectSimplifyMax ||
      options.kind == OmplPeerKind::kRrtConnectShortcut) {
    og::PathSimplifier simplifier(si, pdef->getGoal());
    if (options.kind == OmplPeerKind::kRrtConnectSimplifyMax) {
      simplifier.simplifyMax(path);
    } else {
      simplifier.shortcutPath(path);
    }
  }
  std::vector<Vec3> out;
  for (std::size_t k = 0; k < path.getStateCount(); ++k) out.push_back(toVec(path.getState(k)));
  if (options.kind == OmplPeerKind::kRrtConnectRope) {
    ShortenOptions so;
    so.delta_m = options.delta_m;
    ShortenStats ss;
    out = shortenPath(checker, densified(out, so.delta_m), so, termination, &ss);
    segment_checks += ss.segment_checks;
    stats.shortcuts = ss.shortcuts;
    stats.shorten_passes = ss.passes;
  }
  return out;
}

}  // namespace

std::string toString(OmplPeerKind kind) {
  switch (kind) {
    case OmplPeerKind::kRrtConnectSimplifyMax:
      return "ompl-rrtconnect-simplifymax";
    case OmplPeerKind::kRrtConnectShortcut:
      return "ompl-rrtconnect-shortcut";
    case OmplPeerKind::kRrtConnectRope:
      return "ompl-rrtconnect-rope";
    case OmplPeerKind::kInformedRrtStar:
      return "ompl-informedrrtstar";
    case OmplPeerKind::kBitStar:
      return "ompl-bitstar";
    case OmplPeerKind::kRrtRope:
      return "ompl-rrtrope";
  }
  return "ompl-unknown";
}

std::optional<OmplPeerKind> omplPeerKind(const std::string& name) {
  for (const auto k : {OmplPeerKind::kRrtConnectSimplifyMax, OmplPeerKind::kRrtConnectShortcut,
                       OmplPeerKind::kRrtConnectRope, OmplPeerKind::kInformedRrtStar,
                       OmplPeerKind::kBitStar, OmplPeerKind::kRrtRope}) {
    if (toString(k) == name) return k;
  }
  return std::nullopt;
}

std::optional<std::uint64_t> fixedOmplSeed() {
  const std::lock_guard<std::mutex> lock(g_seed_mutex);
  return g_seed;
}

OmplPeer::OmplPeer(OmplPeerOptions options) : options_(options) {
  if (!std::isfinite(options_.delta_m) || options_.delta_m <= 0.0) {
    throw std::invalid_argument("OmplPeer: delta_m: must be positive and finite (got " +
                                std::to_string(options_.delta_m) + ")");
  }
  if (!std::isfinite(options_.range_m)) {
    throw std::invalid_argument("OmplPeer: range_m: must be finite");
  }
}

std::string OmplPeer::name() const { return toString(options_.kind); }

PlanResult OmplPeer::solve(const CollisionChecker& checker, const Vec3& start, const Vec3& goal,
                           const TerminationCondition& termination) {
  PlanResult result;
  result.status = checkEndpoints(checker, start, goal);
  if (result.status != PlannerStatus::kExact) return result;

  std::call_once(g_seed_once, [&] {
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(options_.seed));
    const std::lock_guard<std::mutex> lock(g_seed_mutex);
    g_seed = options_.seed;
  });

  // Made in this order (space, problem, planner): OMPL's engines draw their seeds as they are
  // made.
  std::uint64_t point_checks = 0;
  std::uint64_t segment_checks = 0;
  const ob::SpaceInformationPtr si =
      makeSpaceInformation(checker, checker.bounds(), point_checks, segment_checks);
  const ob::ProblemDefinitionPtr pdef = makeProblem(si, start, goal);
  const ob::PlannerPtr planner = makePlanner(options_, si, pdef);

  std::uint64_t iterations = 0;
  const ob::PlannerTerminationCondition ptc([&] { return termination.shouldStop(iterations++); });
  const auto t0 = std::chrono::steady_clock::now();
  if (options_.kind == OmplPeerKind::kInformedRrtStar || options_.kind == OmplPeerKind::kBitStar) {
    // The anytime peers' best cost over time: OMPL reports each improved solution (its path
    // length; valid by the same checker's motion validator, while only the final path is
    // certified below).
    pdef->setIntermediateSolutionCallback(
        [&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost& cost) {
          result.stats.cost_over_time.push_back({secondsSince(t0), cost.value()});
        });
  }
  const ob::PlannerStatus status = planner->solve(ptc);
  result.stats.find_s = secondsSince(t0);
  result.stats.iterations = iterations;
  auto finish = [&] {
    result.stats.point_checks = point_checks;
    result.stats.segment_checks = segment_checks;
    ob::PlannerData data(si);
    planner->getPlannerData(data);
    result.stats.nodes_a = data.numVertices();
    return result;
  };
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
    result.status = PlannerStatus::kTimeout;
    return finish();
  }
  auto path = *pdef->getSolutionPath()->as<og::PathGeometric>();
  result.stats.waypoints_found = path.getStateCount();
  result.stats.cost_found_m = path.length();

  const auto t1 = std::chrono::steady_clock::now();
  const std::uint64_t before = segment_checks;
  std::vector<Vec3> out =
      shortenedPath(options_, si, pdef, path, checker, termination, segment_checks, result.stats);
  // The ropes' outputs are certified as RrtRope's are (certifyPathRepairing): the shortening
  // leaves the pieces of its shortcuts to this step (ShortenOptions::defer_piece_certification).
  const bool certified =
      options_.kind == OmplPeerKind::kRrtConnectRope || options_.kind == OmplPeerKind::kRrtRope
          ? certifyPathRepairing(checker, out)
          : firstUncertifiedSegment(checker, out) < 0;
  if (!certified) {
    result.status = PlannerStatus::kUncertified;
    out.clear();
  } else {
    result.status = PlannerStatus::kExact;
  }
  result.stats.shorten_s = secondsSince(t1);
  result.stats.shorten_segment_checks = segment_checks - before;
  result.stats.waypoints = out.size();
  result.stats.cost_m = pathCost_m(out);
  result.path = std::move(out);
  return finish();
}

}  // namespace rope::planner
