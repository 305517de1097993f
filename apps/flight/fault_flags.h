#pragma once
// --fault NAME=VALUE, the faults a flight is flown with (FaultOptions), on rope_fly and
// rope_bench_fly's command lines, and their record in metrics.json.

#include "rope/sim/flight/flight.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace rope::sim {

/// Adds the repeatable flag --fault NAME=VALUE to `app`, its texts collected in `specs`.
void addFaultFlag(CLI::App& app, std::vector<std::string>& specs);

/// The faults of --fault's texts, each NAME=VALUE setting the FaultOptions field NAME (a later
/// one of the same name wins), then checked as the flight checks them.
/// @throws InputError naming --fault and the field: a text without '=', an unknown name, a
///         value that is not a number (an integer for the integer fields) or out of its range.
[[nodiscard]] FaultOptions parseFaults(const std::vector<std::string>& specs);

/// The fields of `faults` that differ from FaultOptions{}, as "NAME=VALUE" separated by spaces
/// ("" when none): what a table of flights says it was flown with.
[[nodiscard]] std::string faultsText(const FaultOptions& faults);

/// Every field of `faults` by its --fault name (metrics.json's "faults").
[[nodiscard]] nlohmann::json faultsJson(const FaultOptions& faults);

}  // namespace rope::sim
