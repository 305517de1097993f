#include "rope/planner_ompl/planner_registry.h"

#include "rope/planner/a_star.h"
#include "rope/planner_ompl/ompl_peer.h"
#include "rope/planner/path_shorteners.h"
#include "rope/planner/rrt.h"
#include "rope/planner/rrt_rope.h"
#include "rope/planner/rrt_rope_auto.h"
#include "rope/planner/rrt_star.h"

#include <optional>
#include <stdexcept>

namespace rope::planner {

std::vector<std::string> plannerNames() {
  return {"rrt-rope",
          "rrt-rope-fast",
          "rrt-rope-paper",
          "rrt-rope-informed",
          "rrt-rope-escape",
          "rrt-rope-eps",
          "rrt-connect",
          "rrt-connect-eps",
          "rrt",
          "rrt-star",
          "informed-rrt-star",
          "informed-rrt-star-noeps",
          "a-star",
          toString(PathShortener::kPartialShortcut),
          toString(PathShortener::kNodePruning),
          toString(PathShortener::kElasticStrips),
          toString(OmplPeerKind::kRrtConnectSimplifyMax),
          toString(OmplPeerKind::kRrtConnectShortcut),
          toString(OmplPeerKind::kRrtConnectRope),
          toString(OmplPeerKind::kInformedRrtStar),
          toString(OmplPeerKind::kBitStar),
          toString(OmplPeerKind::kRrtRope)};
}

bool isAnytimePlanner(const std::string& given) {
  const std::string name = canonicalPlannerName(given);
  return name == toString(OmplPeerKind::kInformedRrtStar) ||
         name == toString(OmplPeerKind::kBitStar) || name == "rrt-star" ||
         name == "informed-rrt-star" || name == "informed-rrt-star-noeps";
}

std::string canonicalPlannerName(const std::string& name) {
  // "-eps" and "-noeps" name both settings of the epsilon step, whichever is a planner's own.
  if (name == "rrt-rope-fast-eps") return "rrt-rope-eps";
  if (name == "rrt-connect-noeps") return "rrt-connect";
  if (name == "informed-rrt-star-eps") return "informed-rrt-star";
  if (name == "rrt-star-eps") return "rrt-star";
  if (name == "rrt-eps") return "rrt";
  return name;
}

namespace {

// The options of the RRT-Rope variants by name; nullopt for any other planner.
std::optional<RrtRopeOptions> ropeOptions(const std::string& name, double delta_m,
                                          std::uint64_t seed) {
  RrtRopeOptions o = RrtRopeOptions::fast(delta_m, seed);
  if (name == "rrt-rope") return RrtRopeOptions::standard(delta_m, seed);
  if (name == "rrt-rope-fast") return o;
  if (name == "rrt-rope-paper") return RrtRopeOptions::paper(delta_m, seed);
  if (name == "rrt-rope-informed") {  // the paper's Sec. VI continuation
    o.informed_continuation = true;
    return o;
  }
  if (name == "rrt-rope-escape") {  // every way out of a local minimum, then taut corners
    o.restarts = 3;
    o.informed_continuation = true;
    o.shortening.taut_corners = true;
    o.shortening.taut_clearance_m = 0.1;
    return o;
  }
  if (name == "rrt-rope-eps") {
    o.use_epsilon = true;
    return o;
  }
  return std::nullopt;
}

}  // namespace

std::string ropePlannerList() {
  std::vector<std::string> rope;
  for (const auto& n : plannerNames()) {
    if (ropeOptions(n, 0.6, 1)) rope.push_back(n);
  }
  std::string list;
  for (std::size_t k = 0; k < rope.size(); ++k) {
    list += (k == 0 ? "" : k + 1 == rope.size() ? " or " : ", ") + rope[k];
  }
  return list;
}

std::unique_ptr<Planner> makePlanner(const std::string& given, const PlannerConfig& config) {
  const std::string name = canonicalPlannerName(given);
  if (config.delta_auto) {
    // The candidates' own deltas replace config.delta_m.
    const std::optional<RrtRopeOptions> rope = ropeOptions(name, 0.6, config.seed);
    if (!rope) {
      throw std::invalid_argument("planner: delta auto needs " + ropePlannerList() + " (got '" +
                                  name + "')");
    }
    RrtRopeAutoOptions a;
    a.rope = *rope;
    a.speed_mps = config.speed_mps;
    a.model = config.delta_model;
    return std::make_unique<RrtRopeAuto>(a, name + "-auto");
  }
  if (const auto kind = omplPeerKind(name)) {
    OmplPeerOptions o;
    o.kind = *kind;
    o.seed = config.seed;
    o.delta_m = config.delta_m;
    return std::make_unique<OmplPeer>(o);
  }
  if (auto rope = ropeOptions(name, config.delta_m, config.seed)) {
    return std::make_unique<RrtRope>(*rope, name);
  }
  RrtRopeOptions o;
  o.delta_m = config.delta_m;
  o.seed = config.seed;
  o.epsilon_m = config.delta_m;
  if (name == "rrt-connect" || name == "rrt-connect-eps") {
    o.shorten = false;
    o.use_epsilon = name == "rrt-connect-eps";
    return std::make_unique<RrtRope>(o, name);
  }
  // The paper's baselines: epsilon steps of delta_m, as in its comparisons.
  if (name == "rrt") {
    RrtOptions r;
    r.epsilon_m = config.delta_m;
    r.seed = config.seed;
    return std::make_unique<Rrt>(r, name);
  }
  if (name == "rrt-star" || name == "informed-rrt-star" || name == "informed-rrt-star-noeps") {
    RrtStarOptions r;
    r.epsilon_m = config.delta_m;
    r.seed = config.seed;
    r.informed = name != "rrt-star";
    r.use_epsilon = name != "informed-rrt-star-noeps";
    return std::make_unique<RrtStar>(r, name);
  }
  if (name == "a-star") {  // coarser than 0.2 m where the map's box needs it
    AStarOptions a;
    a.coarsen_to_fit = true;
    return std::make_unique<AStar>(a, name);
  }
  for (const PathShortener k : {PathShortener::kPartialShortcut, PathShortener::kNodePruning,
                                PathShortener::kElasticStrips}) {
    if (name != toString(k)) continue;
    ShortenedRrtConnectOptions r;
    r.shortener = k;
    r.delta_m = config.delta_m;
    r.seed = config.seed;
    return std::make_unique<ShortenedRrtConnect>(r, name);
  }
  std::string known;
  for (const auto& n : plannerNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("planner: unknown name '" + given + "' (known: " + known + ")");
}

}  // namespace rope::planner
