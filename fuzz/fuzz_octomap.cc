// libFuzzer harness: the .bt path of rope_plan, rope::sim::PlanningMap::load on arbitrary bytes
// written to a `.bt` file: OctoMap's OcTree::readBinary, then the rasterisation and the distance
// transform of the planning map.
//
// Contract checked: load either returns a map with a finite, non-empty bounding box and a positive
// resolution or throws rope::sim::InputError; any other exception, crash, leak, undefined
// behaviour or an allocation above libFuzzer's -malloc_limit_mb is a finding.

#include "fuzz_input_file.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/map/planning_map.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iostream>
#include <streambuf>

namespace {
/// A stream buffer that drops everything.
class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return traits_type::not_eof(c); }
};
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // OctoMap reports read errors on std::cerr before returning false; rope turns that false into
  // an InputError. Keep the fuzzer's output readable (and fast).
  static NullBuffer sink;
  std::cerr.rdbuf(&sink);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = rope::fuzz::writeInput("map.bt", data, size);
  try {
    // A small cap on the known space keeps every input fast under the sanitizers (a 109-byte
    // file with one free leaf of 2^12 m spent minutes and GBs at the binaries' cap; the cap's
    // error path is what the fuzzer should reach, not its far side).
    rope::sim::PlanningMapOptions options;
    options.max_known_blocks = 64;
    const auto map = rope::sim::PlanningMap::load(path, options);
    ROPE_FUZZ_CHECK(map != nullptr);
    ROPE_FUZZ_CHECK(std::isfinite(map->resolution_m()) && map->resolution_m() > 0.0);
    const auto b = map->bounds();
    ROPE_FUZZ_CHECK(b.min_m.allFinite() && b.max_m.allFinite());
    ROPE_FUZZ_CHECK((b.max_m.array() > b.min_m.array()).all());
    // One query at the centre: the distance lookups a planner makes first.
    const rope::planner::Vec3 c = 0.5 * (b.min_m + b.max_m);
    ROPE_FUZZ_CHECK(!std::isnan(map->clearance_m(c)));
    (void)map->isSegmentFree(b.min_m, b.max_m);
  } catch (const rope::sim::InputError&) {
    // The documented outcome for a bad file.
  }
  return 0;
}
