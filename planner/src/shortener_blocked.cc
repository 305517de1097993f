// The rope shortener's blocked-segment tests: probe points, witnesses of blocked space, the
// hints of the last exact refusals and the memory of blocked pairs.

#include "shortener.h"

#include "rope/planner/certify.h"
#include <algorithm>
#include <cmath>

namespace rope::planner::detail {

// Early exit for blocked segments. First the witnesses (no lookup), then isFree where the
// segment passes the hints of the last exact refusals (hintsBlock) and, for a chord between
// path elements i < j, the turning elements between them (cornersBlock); then at the
// midpoint, the quarter points, the eighths and the sixteenths (at most 15 points, no closer
// than 0.25 m). One blocked point proves the segment blocked, for a few lookups instead of a
// clearance walk; when all are free the exact check decides. (On the env2 map, 15 points
// were faster than 7: many blocked pairs pass the coarser probe and cost a walk.) A segment
// longer than 4 m that passes them is probed near its ends too, at 1/8, 1/4, 1/2, 1, ... m
// from each end up to a sixteenth of its length: a long candidate to a rope corner on a wall
// is blocked just before the corner, and the exact walk from the far end took 20-120 us on
// stope-depth-200 to get there.
bool Shortener::probedBlocked(const Vec3& a, const Vec3& b, std::size_t i, std::size_t j) {
  witness_refused_ = false;
  if (!opt_.probe_blocked) return false;
  if (tick()) return true;  // blocked as far as a stopping caller cares
  if (witnessBlocks(a, b)) {
    ++stats_.witness_hits;
    return true;
  }
  if (hintsBlock(a, b)) return true;
  if (i != kNoSpan && cornersBlock(a, b, i, j)) return true;
  const double length = (b - a).norm();
  for (int level = 1; level <= 4; ++level) {
    const int n = 1 << level;
    if (level > 1 && length / n < 0.25) break;
    for (int k = 1; k < n; k += 2) {
      if (probeBlocked(a + (b - a) * (static_cast<double>(k) / n))) return true;
    }
  }
  if (length > 4.0) {
    const Vec3 u = (b - a) / length;
    for (double s = 0.125; s < length / 16.0; s *= 2.0) {
      if (probeBlocked(b - s * u) || probeBlocked(a + s * u)) return true;
    }
  }
  return false;
}

// Where an exact check refused a segment (CollisionChecker::checkSegment): a witness when it
// has a blocked radius, and a hint either way.
void Shortener::rememberBlock(const Vec3& q) {
  rememberWitness(q);
  if (hints_.size() < kHints) {
    hints_.push_back(q);
  } else {
    hints_[next_hint_] = q;
  }
  next_hint_ = (next_hint_ + 1) % kHints;
}

// The chord [a, b] probed first at its points nearest to the hints that it passes within
// kHintReach_m of: the candidates of a pass run in fans from one element, and a chord the
// exact walk refused is usually refused at about the same place as its neighbours. On
// stope-depth-200 the exact refusals were most of the shortening's time (600 walks of some
// 100 m each per solve).
bool Shortener::hintsBlock(const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0.0)) return false;
  for (const Vec3& h : hints_) {
    const double t = (h - a).dot(ab) / len2;
    if (!(t > 0.0 && t < 1.0)) continue;
    const Vec3 q = a + t * ab;
    if ((q - h).squaredNorm() < kHintReach_m * kHintReach_m && probeBlocked(q)) return true;
  }
  return false;
}

// One probe point: whether isFree refuses it (then its blocked ball becomes a witness).
// Each lookup is a unit of work: a candidate may take a few dozen.
bool Shortener::probeBlocked(const Vec3& q) {
  if (tick()) return true;  // blocked as far as a stopping caller cares
  ++stats_.probe_points;
  if (checker_.isFree(q)) return false;
  rememberWitness(q);
  return true;
}

// The chord [a, b] of path elements i < j, probed first where it passes the turning elements
// between them (the points of the chord nearest to them, at most kCornerProbes, from i on): a
// rope bends round what holds it, so a chord across a bend meets the obstacle there. On the
// env2 map, after the first pass, these points prove blocked nearly every chord that the
// witnesses do not, in one or two lookups where the midpoint-first probe took about eight.
bool Shortener::cornersBlock(const Vec3& a, const Vec3& b, std::size_t i, std::size_t j) {
  if (turns_dirty_) {
    turns_.clear();
    for (std::size_t k = 1; k + 1 < path_.size(); ++k) {
      if (turnsAt(k)) turns_.push_back(k);
    }
    turns_dirty_ = false;
  }
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0.0)) return false;
  auto it = std::upper_bound(turns_.begin(), turns_.end(), i);
  for (int n = 0; it != turns_.end() && *it < j && n < kCornerProbes; ++it, ++n) {
    const double t = (path_[*it].p - a).dot(ab) / len2;
    if (t > 0.0 && t < 1.0 && probeBlocked(a + t * ab)) return true;
  }
  return false;
}

void Shortener::rememberWitness(const Vec3& q) {
  if (opt_.witnesses == 0) return;
  const auto [centre, r] = checker_.blockedBall(q);
  if (!(r > 0.0)) return;
  if (witnesses_.size() < opt_.witnesses) witnesses_.emplace_back();
  witnesses_[next_witness_].p = centre;
  witnesses_[next_witness_].radius2_m2 = r * r;
  last_hit_ = next_witness_;  // the newest is the likeliest to block the next candidates
  next_witness_ = (next_witness_ + 1) % opt_.witnesses;
}

// Whether [a, b] passes strictly within a witness's radius of it (then it is blocked). The
// witness that proved the last candidate blocked is tried first: a pass's candidates from one
// node run along the path, and one obstacle hides many of them in a row.
bool Shortener::witnessBlocks(const Vec3& a, const Vec3& b) {
  witness_refused_ = false;
  if (witnesses_.empty()) return false;
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!blocks(witnesses_[last_hit_], a, b, ab, len2)) {
    std::size_t k = 0;
    for (; k < witnesses_.size(); ++k) {
      if (k != last_hit_ && blocks(witnesses_[k], a, b, ab, len2)) break;
    }
    if (k == witnesses_.size()) return false;
    last_hit_ = k;
  }
  witness_refused_ = true;
  return true;
}

bool Shortener::segmentFree(const Vec3& a, const Vec3& b) {
  if (probedBlocked(a, b) || tick()) return false;
  ++stats_.segment_checks;
  return checker_.isSegmentFree(a, b);
}

// The pieces a shortcut will leave in the path, each certified on its own (see
// ShortenOptions::certify_pieces) unless that is left to the certification of the returned
// path (ShortenOptions::defer_piece_certification).
bool Shortener::piecesCertified(const Vec3& from, const std::vector<Vec3>& via, const Vec3& to) {
  // Cheap guard first: every intermediate node must itself be free.
  for (const auto& p : via) {
    if (tick()) return false;
    ++stats_.probe_points;
    if (!checker_.isFree(p)) return false;
  }
  if (!opt_.certify_pieces || opt_.defer_piece_certification || via.empty()) return true;
  Vec3 prev = from;
  for (std::size_t k = 0; k <= via.size(); ++k) {
    const Vec3& next = k < via.size() ? via[k] : to;
    ++stats_.piece_certifications;
    if (certifySegmentByClearance(checker_, prev, next, budget_.poll) == Certification::kBlocked) {
      return false;
    }
    prev = next;
  }
  return !stopped();
}

// Whether the shortcut between path elements a and b may be taken (blocked pairs are
// remembered: node positions never move).
// The probe runs first: it is about as cheap as the memory lookup and settles most pairs;
// only pairs that needed the exact check are remembered.
bool Shortener::shortcutFree(std::size_t i, std::size_t j, std::vector<Vec3>& between) {
  const Elem& a = path_[i];
  const Elem& b = path_[j];
  if (probedBlocked(a.p, b.p, i, j)) return false;
  const std::uint64_t k = key(a, b);
  if (blocked_.count(k) != 0) {
    ++stats_.cached_blocked_hits;
    return false;
  }
  // The nodes the shortcut would insert must fit the budget before anything is checked.
  const auto pieces = piecesWithin((b.p - a.p).norm());
  if (!pieces) return false;
  ++stats_.segment_checks;
  const CollisionChecker::SegmentVerdict verdict = checker_.checkSegment(a.p, b.p);
  if (verdict.located) rememberBlock(verdict.blocked_at);
  if (verdict.free) {
    between.clear();
    const auto count = static_cast<double>(*pieces);
    for (std::uint64_t n = 1; n < *pieces; ++n) {
      if (tick()) return false;
      between.push_back(a.p + (b.p - a.p) * (static_cast<double>(n) / count));
    }
    if (piecesCertified(a.p, between, b.p)) return takeNodes(*pieces);
  }
  if (stopped()) return false;  // a stopped check proves nothing: not remembered
  blocked_.insert(k);
  return false;
}

// Every piece of from -> via... -> to (and each certified, as piecesCertified).
bool Shortener::chainFree(const Vec3& from, const std::vector<Vec3>& via, const Vec3& to) {
  Vec3 prev = from;
  for (std::size_t k = 0; k <= via.size(); ++k) {
    const Vec3& next = k < via.size() ? via[k] : to;
    if (!segmentFree(prev, next)) return false;
    if (opt_.certify_pieces && !opt_.defer_piece_certification &&
        !std::isnan(checker_.clearance_m(prev)) &&
        certifySegmentByClearance(checker_, prev, next, budget_.poll) == Certification::kBlocked) {
      return false;
    }
    prev = next;
  }
  return !stopped();
}

}  // namespace rope::planner::detail
