// libFuzzer harness: the parsers of the binaries' "x,y,z" flags, rope::sim::parseDoubles and
// rope::sim::parseVec3 (--start, --goal, --home, --pose). The CLI11 set-ups themselves live inside
// each binary's main() and cannot be called from here; every numeric list they take goes through
// these two functions.
//
// Input: the first byte picks the call and the count range (bit 0: parseVec3 or parseDoubles;
// bits 1-3: min_count; bits 4-7: max_count - min_count), the rest is the flag's text.
// Contract checked: the parsers either return between min_count and max_count finite numbers (3
// for parseVec3) or throw rope::sim::InputError whose message names the flag.

#include "fuzz_input_file.h"
#include "rope/sim/core/cli.h"
#include "rope/sim/core/errors.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t mode = data[0];
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  const std::string flag = "--fuzz-flag";
  try {
    if ((mode & 1U) != 0) {
      const Eigen::Vector3d v = rope::sim::parseVec3(text, flag);
      ROPE_FUZZ_CHECK(v.allFinite());
    } else {
      const std::size_t min_count = (mode >> 1U) & 7U;
      const std::size_t max_count = min_count + ((mode >> 4U) & 15U);
      const auto values = rope::sim::parseDoubles(text, flag, min_count, max_count);
      ROPE_FUZZ_CHECK(values.size() >= min_count && values.size() <= max_count);
      for (const double x : values) ROPE_FUZZ_CHECK(std::isfinite(x));
    }
  } catch (const rope::sim::InputError& e) {
    ROPE_FUZZ_CHECK(e.field() == flag);
  }
  return 0;
}
