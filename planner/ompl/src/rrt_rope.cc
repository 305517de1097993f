#include "rope/geometric/rrt_rope.h"

#include "flat_nearest_neighbors.h"
#include "motion_chain.h"
#include "space_checker.h"
#include "taut_path.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/tools/config/SelfConfig.h>
#include <ompl/util/String.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <typeinfo>

namespace rope::geometric {

namespace ob = ompl::base;
namespace og = ompl::geometric;

struct RRTRope::Motion {
  ob::State* state = nullptr;
  Motion* parent = nullptr;
  bool start_tree = true;
  bool pruned = false;  // removed from its tree (see certifyConnection)
};

RRTRope::RRTRope(const ob::SpaceInformationPtr& si) : ob::Planner(si, "RRTRope") {
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  specs_.approximateSolutions = true;
  specs_.directed = true;
  Planner::declareParam<double>("delta", this, &RRTRope::setDelta, &RRTRope::getDelta,
                                "0.:1.:10000.");
  Planner::declareParam<bool>("shorten", this, &RRTRope::setShorten, &RRTRope::getShorten, "0,1");
  Planner::declareParam<bool>("extend_to_obstacle", this, &RRTRope::setExtendToObstacle,
                              &RRTRope::getExtendToObstacle, "0,1");
  Planner::declareParam<bool>("refine_corners", this, &RRTRope::setRefineCorners,
                              &RRTRope::getRefineCorners, "0,1");
  Planner::declareParam<bool>("taut", this, &RRTRope::setTaut, &RRTRope::getTaut, "0,1");
  Planner::declareParam<double>("taut_clearance", this, &RRTRope::setTautClearance,
                                &RRTRope::getTautClearance, "0.:0.01:100.");
  Planner::declareParam<unsigned int>("restarts", this, &RRTRope::setRestarts,
                                      &RRTRope::getRestarts, "0:1:10");
  Planner::declareParam<bool>("escape_gate", this, &RRTRope::setEscapeGate, &RRTRope::getEscapeGate,
                              "0,1");
  addPlannerProgressProperty("iterations INTEGER",
                             [this] { return std::to_string(iterations_.load()); });
  addPlannerProgressProperty("best cost REAL",
                             [this] { return ompl::toString(best_cost_.load()); });
  addPlannerProgressProperty("tree states INTEGER",
                             [this] { return std::to_string(tree_states_.load()); });
  best_cost_ = std::numeric_limits<double>::infinity();
}

RRTRope::~RRTRope() { freeMemory(); }

void RRTRope::setDelta(double delta) {
  if (!std::isfinite(delta) || delta < 0.0) {
    throw std::invalid_argument("RRTRope: delta: must be finite and >= 0 (got " +
                                std::to_string(delta) + ")");
  }
  delta_ = delta;
  if (setup_) used_delta_ = delta_ > 0.0 ? delta_ : defaultDelta(*si_->getStateSpace());
}

void RRTRope::setTautClearance(double clearance) {
  if (!std::isfinite(clearance) || clearance < 0.0) {
    throw std::invalid_argument("RRTRope: taut_clearance: must be finite and >= 0 (got " +
                                std::to_string(clearance) + ")");
  }
  taut_clearance_ = clearance;
}

void RRTRope::setRestarts(unsigned int restarts) {
  if (restarts > 1000) {
    throw std::invalid_argument("RRTRope: restarts: must be at most 1000 (got " +
                                std::to_string(restarts) + ")");
  }
  restarts_ = restarts;
}

void RRTRope::setSimplifierOptions(const RopeSimplifierOptions& options) {
  options.validate();
  options_ = options;
}

void RRTRope::setup() {
  Planner::setup();
  used_delta_ = delta_ > 0.0 ? delta_ : defaultDelta(*si_->getStateSpace());
  symmetric_ = si_->getStateSpace()->hasSymmetricDistance() &&
               si_->getStateSpace()->hasSymmetricInterpolate();
  auto distance = [this](const Motion* a, const Motion* b) {
    return si_->distance(a->state, b->state);
  };
  // On a plain RealVectorStateSpace (its distance is Euclidean): a scan of contiguous
  // coordinates (flat_nearest_neighbors.h); otherwise OMPL's default for the space.
  const ob::StateSpace& space = *si_->getStateSpace();
  const bool euclidean = typeid(space) == typeid(ob::RealVectorStateSpace);
  auto make_tree = [&]() -> ompl::NearestNeighbors<Motion*>* {
    if (!euclidean) return ompl::tools::SelfConfig::getDefaultNearestNeighbors<Motion*>(this);
    return new detail::FlatEuclideanNeighbors<Motion*>(
        space.getDimension(), [](Motion* const& m) -> const double* {
          return m->state->as<ob::RealVectorStateSpace::StateType>()->values;
        });
  };
  if (!start_tree_) start_tree_.reset(make_tree());
  if (!goal_tree_) goal_tree_.reset(make_tree());
  start_tree_->setDistanceFunction(distance);
  goal_tree_->setDistanceFunction(distance);
}

void RRTRope::freeMemory() {
  for (Motion* m : motions_) {
    if (m->state != nullptr) si_->freeState(m->state);
    delete m;
  }
  motions_.clear();
  tree_states_ = 0;
  if (spare_ != nullptr) si_->freeState(spare_);
  spare_ = nullptr;
}

void RRTRope::clear() {
  Planner::clear();
  sampler_.reset();
  freeMemory();
  if (start_tree_) start_tree_->clear();
  if (goal_tree_) goal_tree_->clear();
  connection_ = {nullptr, nullptr};
  iterations_ = 0;
  best_cost_ = std::numeric_limits<double>::infinity();
  raw_cost_ = 0.0;
  last_stats_ = RopeSimplifierStats{};
  steps_ = RRTRopeSteps{};
}

void RRTRope::resetTrees() {
  freeMemory();
  start_tree_->clear();
  goal_tree_->clear();
  connection_ = {nullptr, nullptr};
  pis_.restart();
}

RRTRope::Motion* RRTRope::addRoot(Tree& tree, const ob::State* state, bool start_tree) {
  auto* m = new Motion;
  m->state = si_->cloneState(state);
  m->start_tree = start_tree;
  motions_.push_back(m);
  tree_states_ = motions_.size();
  tree->add(m);
  return m;
}

RRTRope::Motion* RRTRope::growTo(Tree& tree, const ob::State* target,
                                 const ob::PlannerTerminationCondition& ptc) {
  Motion query;
  query.state = const_cast<ob::State*>(target);  // only read by the distance function
  Motion* nearest = tree->nearest(&query);
  const double d = si_->distance(nearest->state, target);
  if (d <= 0.0) return nearest;
  if (ptc()) return nullptr;
  // The goal tree's branches are travelled towards its root: check them in that direction.
  // The whole branch is checked here; the pieces between its intermediate states are certified
  // only on the path found (certifyConnection), which is far cheaper than on every branch.
  // With extend_to_obstacle (symmetric spaces only), a blocked branch keeps its valid prefix.
  const ob::State* end = target;
  double reach = d;
  ob::State* prefix_end = nullptr;
  if (extend_to_obstacle_ && symmetric_) {
    // The state at the end of a prefix: kept for the next call when no prefix is added.
    if (spare_ == nullptr) spare_ = si_->allocState();
    std::pair<ob::State*, double> last_valid{spare_, 0.0};
    if (!checker_->checkMotion(nearest->state, target, last_valid)) {
      reach = last_valid.second * d;
      if (reach < used_delta_) return nullptr;
      prefix_end = spare_;
      spare_ = nullptr;
      end = prefix_end;
    }
  } else {
    const bool valid = nearest->start_tree ? checker_->checkMotion(nearest->state, target)
                                           : checker_->checkMotion(target, nearest->state);
    if (!valid) return nullptr;
  }
  std::vector<ob::State*> inner =
      detail::innerStates(*si_, nearest->state, end, detail::pieceCount(reach, used_delta_));
  inner.push_back(prefix_end != nullptr ? prefix_end : si_->cloneState(target));
  Motion* parent = nearest;
  for (ob::State* s : inner) {
    auto* m = new Motion;
    m->state = s;
    m->parent = parent;
    m->start_tree = nearest->start_tree;
    motions_.push_back(m);
    tree->add(m);
    parent = m;
  }
  tree_states_ = motions_.size();
  // A prefix does not reach the target.
  return prefix_end != nullptr ? nullptr : parent;
}

bool RRTRope::certifyConnection(const std::vector<const Motion*>& path,
                                const ob::PlannerTerminationCondition& ptc, bool& stopped) {
  stopped = false;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    if (k % 16 == 0 && ptc()) {
      stopped = true;
      return false;
    }
    if (checker_->checkMotion(path[k]->state, path[k + 1]->state)) continue;
    // A piece of a branch that was valid as a whole fails on its own (the two motions' states
    // differ by less than the checking resolution): prune the subtree below that piece, so that
    // the search does not find the same path again.
    const Motion* child = path[k + 1]->parent == path[k] ? path[k + 1] : path[k];
    prune(child);
    return false;
  }
  return true;
}

void RRTRope::prune(const Motion* top) {
  auto below = [top](const Motion* m) {
    for (; m != nullptr; m = m->parent) {
      if (m == top) return true;
    }
    return false;
  };
  for (Motion* m : motions_) {
    if (m->pruned || !below(m)) continue;
    (m->start_tree ? start_tree_ : goal_tree_)->remove(m);
  }
  // Marked after the walk, which needs the parents intact.
  for (Motion* m : motions_) {
    if (!m->pruned && below(m)) m->pruned = true;
  }
}

std::vector<const RRTRope::Motion*> RRTRope::connectedPath(const Motion* start_leaf,
                                                           const Motion* goal_leaf) const {
  std::vector<const Motion*> path;
  for (const Motion* m = start_leaf; m != nullptr; m = m->parent) path.push_back(m);
  std::reverse(path.begin(), path.end());
  // goal_leaf is at start_leaf's state: not repeated.
  for (const Motion* m = goal_leaf->parent; m != nullptr; m = m->parent) path.push_back(m);
  return path;
}

ob::PlannerStatus RRTRope::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  auto* goal = dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get());
  if (goal == nullptr) {
    OMPL_ERROR("%s: the goal is not a GoalSampleableRegion", getName().c_str());
    return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  while (const ob::State* st = pis_.nextStart()) addRoot(start_tree_, st, true);
  if (start_tree_->size() == 0) {
    OMPL_ERROR("%s: no valid start state", getName().c_str());
    return ob::PlannerStatus::INVALID_START;
  }
  if (!goal->couldSample()) {
    OMPL_ERROR("%s: the goal region cannot be sampled", getName().c_str());
    return ob::PlannerStatus::INVALID_GOAL;
  }
  if (!sampler_) sampler_ = si_->allocStateSampler();
  // Made afresh: the motion validator may have been replaced since the last solve().
  checker_ = std::make_unique<detail::MotionChecker>(*si_);
  last_stats_ = RopeSimplifierStats{};
  steps_ = RRTRopeSteps{};
  best_cost_ = std::numeric_limits<double>::infinity();
  // A second solve() continues on the same trees (clear() starts afresh).
  connection_ = {nullptr, nullptr};

  std::vector<const Motion*> found;
  const Search first = search(ptc, found);
  if (first == Search::kNoGoal) {
    OMPL_ERROR("%s: no valid goal state could be sampled", getName().c_str());
    return ob::PlannerStatus::INVALID_GOAL;
  }
  if (first == Search::kStopped) return addApproximateSolution();
  steps_.searches = 1;
  std::shared_ptr<og::PathGeometric> best = ropeOf(found, ptc, &last_stats_);
  steps_.rope_cost = best->length();
  best_cost_ = steps_.rope_cost;
  if (shorten_ && pullTaut(*best, ptc)) best_cost_ = best->length();
  steps_.taut_cost = best->length();
  if (shorten_ && restarts_ > 0 && !ptc()) escape(best, steps_.rope_cost, ptc);
  pdef_->addSolutionPath(best, false, 0.0, getName());
  return ob::PlannerStatus::EXACT_SOLUTION;
}

RRTRope::Search RRTRope::search(const ob::PlannerTerminationCondition& ptc,
                                std::vector<const Motion*>& found) {
  // The start states of a restart (resetTrees) come again.
  while (const ob::State* st = pis_.nextStart()) addRoot(start_tree_, st, true);
  ob::State* sample = si_->allocState();
  bool start_turn = true;
  found.clear();
  auto certified = [&] {
    found = connectedPath(connection_.first, connection_.second);
    bool stopped = false;
    if (certifyConnection(found, ptc, stopped)) return true;
    connection_ = {nullptr, nullptr};
    found.clear();
    return false;
  };
  while (connection_.first == nullptr && !ptc()) {
    ++iterations_;
    // New goal roots, as RRTConnect takes them; each is first tried straight from the start tree.
    if (goal_tree_->size() == 0 || pis_.getSampledGoalsCount() < goal_tree_->size() / 2) {
      const ob::State* g = goal_tree_->size() == 0 ? pis_.nextGoal(ptc) : pis_.nextGoal();
      if (g != nullptr) {
        Motion* root = addRoot(goal_tree_, g, false);
        if (Motion* leaf = growTo(start_tree_, root->state, ptc)) {
          connection_ = {leaf, root};
          if (certified()) break;
        }
      }
      if (goal_tree_->size() == 0) {
        si_->freeState(sample);
        return Search::kNoGoal;
      }
    }
    sampler_->sampleUniform(sample);
    if (!si_->isValid(sample)) continue;
    Tree& extending = start_turn ? start_tree_ : goal_tree_;
    Tree& other = start_turn ? goal_tree_ : start_tree_;
    const bool extending_start = start_turn;
    start_turn = !start_turn;
    Motion* leaf = growTo(extending, sample, ptc);
    if (leaf == nullptr) continue;
    Motion* meet = growTo(other, sample, ptc);
    if (meet == nullptr) continue;
    using Connection = std::pair<const Motion*, const Motion*>;
    connection_ = extending_start ? Connection{leaf, meet} : Connection{meet, leaf};
    if (certified()) break;
  }
  si_->freeState(sample);
  return connection_.first != nullptr ? Search::kConnected : Search::kStopped;
}

ob::PlannerStatus RRTRope::addApproximateSolution() {
  const ob::Goal& g = *pdef_->getGoal();
  const Motion* best = nullptr;
  double best_distance = std::numeric_limits<double>::infinity();
  for (const Motion* m : motions_) {
    if (!m->start_tree || m->pruned) continue;
    double distance = 0.0;
    g.isSatisfied(m->state, &distance);
    if (distance < best_distance) {
      best_distance = distance;
      best = m;
    }
  }
  if (best == nullptr || best->parent == nullptr) return ob::PlannerStatus::TIMEOUT;
  auto path = std::make_shared<og::PathGeometric>(si_);
  std::vector<const Motion*> chain;
  for (const Motion* m = best; m != nullptr; m = m->parent) chain.push_back(m);
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) path->append((*it)->state);
  pdef_->addSolutionPath(path, true, best_distance, getName());
  return ob::PlannerStatus::APPROXIMATE_SOLUTION;
}

std::shared_ptr<og::PathGeometric> RRTRope::ropeOf(const std::vector<const Motion*>& found,
                                                   const ob::PlannerTerminationCondition& ptc,
                                                   RopeSimplifierStats* stats) {
  auto path = std::make_shared<og::PathGeometric>(si_);
  for (const Motion* m : found) path->append(m->state);
  if (steps_.searches == 1) {
    raw_cost_ = path->length();
    best_cost_ = raw_cost_;
  }
  if (shorten_) {
    RopeSimplifierOptions o = options_;
    o.delta = used_delta_;
    ropeShortcutPath(*path, ptc, o, stats);
  }
  return path;
}

bool RRTRope::pullTaut(og::PathGeometric& path, const ob::PlannerTerminationCondition& ptc) {
  if (!taut_ || ptc()) return false;
  const double extent = si_->getMaximumExtent();
  detail::TautOptions o;
  o.delta = used_delta_;
  o.min_gain = options_.min_gain >= 0.0 ? options_.min_gain : 1e-4 * extent;
  o.clearance = taut_clearance_ > 0.0 ? taut_clearance_ : 1e-4 * extent;
  detail::TautStats stats;
  bool shorter = false;
  RopeSimplifierOptions rope = options_;
  rope.delta = used_delta_;
  // Twice when the first gains more than 0.1%, with the rope between: the taut legs, split
  // every delta, give the rope new shortcuts and corners (on the analytic worlds of
  // rrt_rope_default_test, the worst seed went from 1.08% to 0.26% above the optimum).
  constexpr int kTautRuns = 2;
  for (int k = 0; k < kTautRuns && !ptc(); ++k) {
    const double before = path.length();
    if (!detail::pullTaut(path, ptc, o, stats)) break;
    shorter = true;
    if (k + 1 == kTautRuns || !(before - path.length() > 1e-3 * before)) break;
    ropeShortcutPath(path, ptc, rope);
  }
  steps_.taut_library = stats.library;
  return shorter;
}

void RRTRope::escape(std::shared_ptr<og::PathGeometric>& best, double rope_cost,
                     const ob::PlannerTerminationCondition& ptc) {
  if (escape_gate_) {
    // The test needs point lookups in R^3; elsewhere the gate stays shut (no restart).
    if (!detail::isPlainR3(*si_)) return;
    steps_.escape_asked = true;
    steps_.escape_pays = detail::escapeCanPay(*best, ptc);
    if (!steps_.escape_pays) return;
  } else {
    steps_.escape_pays = true;
  }
  std::vector<const Motion*> found;
  for (unsigned int r = 0; r < restarts_ && !ptc(); ++r) {
    resetTrees();
    if (search(ptc, found) != Search::kConnected) break;
    ++steps_.searches;
    std::shared_ptr<og::PathGeometric> path = ropeOf(found, ptc, nullptr);
    // Ropes compete with ropes: only a shorter corridor is worth its taut step.
    if (!(path->length() < rope_cost)) continue;
    rope_cost = path->length();
    pullTaut(*path, ptc);
    if (path->length() < best->length()) {
      best = path;
      best_cost_ = best->length();
    }
  }
}

void RRTRope::getPlannerData(ob::PlannerData& data) const {
  Planner::getPlannerData(data);
  for (const Motion* m : motions_) {
    if (m->pruned) continue;
    const int tag = m->start_tree ? 1 : 2;
    if (m->parent == nullptr) {
      if (m->start_tree) {
        data.addStartVertex(ob::PlannerDataVertex(m->state, tag));
      } else {
        data.addGoalVertex(ob::PlannerDataVertex(m->state, tag));
      }
    } else if (m->start_tree) {
      data.addEdge(ob::PlannerDataVertex(m->parent->state, tag),
                   ob::PlannerDataVertex(m->state, tag));
    } else {
      // Goal-tree motions run towards the goal root.
      data.addEdge(ob::PlannerDataVertex(m->state, tag),
                   ob::PlannerDataVertex(m->parent->state, tag));
    }
  }
  if (connection_.first != nullptr) {
    data.addEdge(ob::PlannerDataVertex(connection_.first->state, 1),
                 ob::PlannerDataVertex(connection_.second->state, 2));
  }
}

}  // namespace rope::geometric
