#pragma once
// Command-line parsing shared by the rope_* binaries (CLI11): a usage error is one line and exit
// code kExitUsage (not CLI11's own 104-114), --help ends with the exit codes, and ranged or
// unsigned flags are checked after parsing with the text the user wrote (InputError naming the
// flag, exit code kExitBadInput).
#include "rope/sim/core/cli.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/core/limits.h"

#include <CLI/CLI.hpp>

#include <charconv>
#include <cstdint>
#include <iostream>
#include <limits>
#include <optional>
#include <string>

namespace rope::sim {

/// Parses argv. Returns the exit code when the binary must stop now: 0 after --help (printed with
/// the exit codes at the end), kExitUsage after a usage error (printed as one line
/// "<prog>: error: <what> (see --help)"); nothing when the run goes on.
inline std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv,
                                           const std::string& prog) {
  app.footer(exitCodesHelp());
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << prog << ": error: " << e.what() << " (see --help)\n";
    return int{kExitUsage};
  }
  return std::nullopt;
}

/// A flag's description with its documented range: "<what>, in [0.0001, 100] m".
inline std::string ranged(const std::string& what, const Range& r) {
  return what + ", in " + r.text();
}

/// The last value given for `flag` as the user wrote it ("" when it was not given).
inline std::string written(CLI::App& app, const std::string& flag) {
  const CLI::Option* o = app.get_option(flag);
  return o->results().empty() ? std::string() : o->results().back();
}

/// When `flag` was given, checks its value against `r`.
/// @throws InputError naming the flag and quoting its text.
inline void checkFlag(CLI::App& app, const std::string& flag, double value, const Range& r) {
  if (app.count(flag) == 0) return;
  checkRange(r, value, written(app, flag), "", flag);
}

/// When `flag` was given, checks that its text is a decimal integer in [0, max]: CLI11 turns
/// "-1" into 2^64 - 1 and saturates what overflows.
/// @throws InputError naming the flag and quoting its text.
inline void checkUnsignedFlag(CLI::App& app, const std::string& flag,
                              std::uint64_t max = std::numeric_limits<std::uint64_t>::max()) {
  if (app.count(flag) == 0) return;
  const std::string text = written(app, flag);
  std::uint64_t v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || ptr != end) {
    throw InputError("", flag, text, "must be a non-negative integer");
  }
  if (ec == std::errc::result_out_of_range || v > max) {
    throw InputError("", flag, text, "must be at most " + std::to_string(max));
  }
}

/// The check of a flag that takes a number or the word `auto` (--delta): text that is neither
/// is a usage error, as for a plain number flag (kExitUsage).
inline CLI::Validator numberOrAuto() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0.0;
        if (text == "auto" || CLI::detail::lexical_cast(text, v)) return {};
        return "expected a number or auto";
      },
      "NUMBER|auto");
}

/// The value of a numberOrAuto flag that was given: nullopt for `auto`, else the number checked
/// against `r`. @throws InputError naming the flag and quoting its text.
inline std::optional<double> numberOrAutoValue(CLI::App& app, const std::string& flag,
                                               const std::string& text, const Range& r) {
  if (text == "auto") return std::nullopt;
  double v = 0.0;
  if (!CLI::detail::lexical_cast(text, v)) {
    throw InputError("", flag, text, "expected a number or auto");
  }
  checkFlag(app, flag, v, r);
  return v;
}

}  // namespace rope::sim
