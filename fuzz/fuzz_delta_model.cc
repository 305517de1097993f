// libFuzzer harness: rope::sim::readDeltaModel (the delta model file of `delta: auto`,
// worlds/delta_model.json or rope_paper's) on arbitrary bytes, keeping rrt-rope's points.
// Contract checked: it returns a model (empty when every point is another planner's) that
// validates, whose delta for any query distance and speed is finite and within the
// model's own deltas, or throws rope::sim::InputError; any other exception, crash, leak or
// undefined behaviour is a finding.

#include "fuzz_input_file.h"
#include "rope/sim/scenario/delta_model.h"
#include "rope/sim/core/errors.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = rope::fuzz::writeInput("delta_model.json", data, size);
  rope::planner::DeltaModel model;
  try {
    model = rope::sim::readDeltaModel(file, "rrt-rope").model;
  } catch (const rope::sim::InputError&) {
    return 0;  // the documented outcome for a bad file
  }
  if (model.empty()) return 0;  // points of other planners only
  try {
    model.validate();
  } catch (const std::invalid_argument&) {
    ROPE_FUZZ_CHECK(false);
  }
  double lo = model.points.front().delta_m, hi = lo;
  for (const auto& p : model.points) {
    lo = std::min(lo, p.delta_m);
    hi = std::max(hi, p.delta_m);
  }
  for (const double d : {1e-3, 1.0, 30.0, 1e6}) {
    for (const double v : {0.01, 2.0, 100.0}) {
      const double delta = model.deltaFor(d, v);
      ROPE_FUZZ_CHECK(std::isfinite(delta) && delta >= lo * (1 - 1e-12) &&
                      delta <= hi * (1 + 1e-12));
    }
  }
  return 0;
}
