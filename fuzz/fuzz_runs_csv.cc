// libFuzzer harness: rope::sim::readRunsCsv (what rope_paper --merge reads from each shard) on
// arbitrary bytes. Contract checked: it returns records that write back and read again to the
// same records, or throws rope::sim::InputError; any other exception, crash, leak or undefined
// behaviour is a finding.

#include "fuzz_input_file.h"
#include "rope/sim/core/errors.h"
#include "rope/records/experiment.h"

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::vector<rope::sim::RunRecord> runs;
  try {
    runs = rope::sim::readRunsCsv(in, "runs.csv");
  } catch (const rope::sim::InputError&) {
    return 0;  // the documented outcome for a bad file
  }
  // What was read writes back (names hold no separator) and reads again to the same text.
  std::stringstream once;
  try {
    rope::sim::writeRunsCsv(once, runs);
  } catch (const std::invalid_argument&) {
    ROPE_FUZZ_CHECK(false);
  }
  std::stringstream copy(once.str());
  const auto again = rope::sim::readRunsCsv(copy, "copy");
  ROPE_FUZZ_CHECK(again.size() == runs.size());
  std::stringstream twice;
  rope::sim::writeRunsCsv(twice, again);
  ROPE_FUZZ_CHECK(twice.str() == once.str());
  return 0;
}
