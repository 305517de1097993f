#pragma once
/// @file
/// OMPL 1.5 planners on the project's collision checker, as peers of RRT-Rope (target
/// rope::planner_ompl; the core rope::planner does not depend on OMPL).
///
/// The checker is wrapped as an OMPL StateValidityChecker (isFree) and MotionValidator
/// (isSegmentFree, which is exact or conservative, so OMPL's motions are never sampled at a
/// resolution) over RealVectorStateSpace(3) with the checker's bounds.
///
/// @par Reproducibility
/// OMPL draws every seed from one process-wide generator, ompl::RNG::setSeed, which takes effect
/// only if called before any OMPL random generator exists, and only once. The first OmplPeer
/// solve() in a process calls it with that peer's seed (fixedOmplSeed() reports it); later seeds
/// are ignored. So one rope_plan run (one process) is reproducible for a given --seed, and a
/// benchmark run is reproducible as a whole for the same flags (same order of queries), but the
/// i-th OMPL query of a process depends on the queries before it. A peer never reseeds.

#include "rope/planner/planner.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rope::planner {

/// Which OMPL pipeline.
enum class OmplPeerKind {
  kRrtConnectSimplifyMax,  ///< "ompl-rrtconnect-simplifymax": RRTConnect + simplifyMax
  kRrtConnectShortcut,     ///< "ompl-rrtconnect-shortcut": RRTConnect + shortcutPath
  kRrtConnectRope,         ///< "ompl-rrtconnect-rope": RRTConnect + our path-only rope shortener
  kInformedRrtStar,        ///< "ompl-informedrrtstar": runs until the termination condition
  kBitStar,                ///< "ompl-bitstar": runs until the termination condition
  /// "ompl-rrtrope": rope::geometric::RRTRope, RRT-Rope as an OMPL planner, with its default
  /// (the rope, the taut step, restarts when they can pay) at delta_m
  kRrtRope,
};

/// Options of an OMPL peer.
struct OmplPeerOptions {
  OmplPeerKind kind = OmplPeerKind::kRrtConnectSimplifyMax;
  std::uint64_t seed = 1;  ///< see the file comment: fixed once per process
  double delta_m = 0.6;    ///< node spacing for kRrtConnectRope and kRrtRope
  /// RRTConnect / InformedRRTstar range (max extension), metres; <= 0 keeps OMPL's default
  /// (a fifth of the space's longest extent).
  double range_m = 0.0;
};

/// An OMPL planner behind the Planner interface. find_s is OMPL's solve time (for the anytime
/// planners, the time until the termination condition, i.e. the budget), shorten_s the
/// simplification and certification time. point_checks/segment_checks count calls made through
/// the validity and motion checkers. The returned path is certified like RRT-Rope's
/// (firstUncertifiedSegment); a failure gives kUncertified.
class OmplPeer final : public Planner {
 public:
  explicit OmplPeer(OmplPeerOptions options);
  [[nodiscard]] std::string name() const override;
  [[nodiscard]] PlanResult solve(const CollisionChecker& checker, const Vec3& start,
                                 const Vec3& goal,
                                 const TerminationCondition& termination) override;

 private:
  OmplPeerOptions options_;
};

/// The --planner name of a kind.
[[nodiscard]] std::string toString(OmplPeerKind kind);
/// The kind of a name, if it names an OMPL peer.
[[nodiscard]] std::optional<OmplPeerKind> omplPeerKind(const std::string& name);
/// The seed given to ompl::RNG::setSeed in this process, if any peer has solved yet.
[[nodiscard]] std::optional<std::uint64_t> fixedOmplSeed();

}  // namespace rope::planner
