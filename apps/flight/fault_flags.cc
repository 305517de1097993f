#include "fault_flags.h"

#include "rope/sim/core/errors.h"

#include <charconv>
#include <cmath>
#include <string_view>
#include <variant>

namespace rope::sim {
namespace {

// One field of FaultOptions by the name --fault gives it.
struct FaultField {
  const char* name;
  std::variant<double FaultOptions::*, int FaultOptions::*> member;
  const char* what;
};

constexpr FaultField kFields[] = {
    {"sweep_drop_probability", &FaultOptions::sweep_drop_probability,
     "chance that a burst of lost sweeps starts at a sweep, [0, 1]"},
    {"sweep_drop_burst", &FaultOptions::sweep_drop_burst, "sweeps lost per burst, [1, 1000]"},
    {"sweep_delay_s", &FaultOptions::sweep_delay_s,
     "every sweep reaches the map this late, [0, 60] s"},
    {"phantom_at_s", &FaultOptions::phantom_at_s,
     "return-leg time of a phantom obstacle on the path ahead, s (< 0: never)"},
    {"phantom_radius_m", &FaultOptions::phantom_radius_m, "its radius, (0, 10] m"},
    {"phantom_ahead_m", &FaultOptions::phantom_ahead_m, "how far ahead of the UAV, (0, 100] m"},
    {"blind_sector_deg", &FaultOptions::blind_sector_deg,
     "width of a lidar sector that returns nothing, [0, 360] deg"},
    {"blind_sector_from_deg", &FaultOptions::blind_sector_from_deg,
     "azimuth where it starts, [0, 360) deg"},
    {"plan_timeouts", &FaultOptions::plan_timeouts,
     "queries after the first plan given a deadline already passed, [0, 1000]"},
    {"home_blocked_at_s", &FaultOptions::home_blocked_at_s,
     "return-leg time at which home becomes blocked in the map, s (< 0: never)"},
};

std::string fieldNames() {
  std::string names;
  for (const FaultField& f : kFields) names += (names.empty() ? "" : ", ") + std::string(f.name);
  return names;
}

// The whole of `text` as a T (an int or a double); false when it is not one, or out of T's range.
template <class T>
bool parseWhole(std::string_view text, T& out) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return !text.empty() && ec == std::errc() && ptr == end;
}

}  // namespace

void addFaultFlag(CLI::App& app, std::vector<std::string>& specs) {
  std::string help =
      "inject a fault, NAME=VALUE, repeatable (docs/flight.md, Injected faults); NAME one of:";
  for (const FaultField& f : kFields) help += std::string("\n  ") + f.name + ": " + f.what;
  app.add_option("--fault", specs, help)
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

FaultOptions parseFaults(const std::vector<std::string>& specs) {
  FaultOptions faults;
  for (const std::string& spec : specs) {
    const std::size_t eq = spec.find('=');
    if (eq == std::string::npos) {
      throw InputError("", "--fault", spec,
                       "expected NAME=VALUE with NAME one of: " + fieldNames());
    }
    const std::string name = spec.substr(0, eq);
    const std::string value = spec.substr(eq + 1);
    const FaultField* field = nullptr;
    for (const FaultField& f : kFields) {
      if (name == f.name) field = &f;
    }
    if (field == nullptr) {
      throw InputError("", "--fault", spec,
                       "unknown fault '" + name + "'; one of: " + fieldNames());
    }
    if (const auto* integer = std::get_if<int FaultOptions::*>(&field->member)) {
      if (!parseWhole(value, faults.**integer)) {
        throw InputError("", "--fault " + name, value, "must be an integer");
      }
    } else {
      double& v = faults.*std::get<double FaultOptions::*>(field->member);
      if (!parseWhole(value, v) || !std::isfinite(v)) {
        throw InputError("", "--fault " + name, value, "must be a finite number");
      }
    }
  }
  try {
    faults.validate();
  } catch (const InputError& e) {
    // validate() names the field faults.<name>; on the command line it is --fault <name>.
    const std::string& f = e.field();
    const std::string name = f.rfind("faults.", 0) == 0 ? f.substr(7) : f;
    throw InputError("", "--fault " + name, e.value(), e.problem());
  }
  return faults;
}

std::string faultsText(const FaultOptions& faults) {
  const nlohmann::json given = faultsJson(faults);
  const nlohmann::json defaults = faultsJson(FaultOptions{});
  std::string text;
  for (const FaultField& f : kFields) {
    if (given[f.name] == defaults[f.name]) continue;
    text += (text.empty() ? "" : " ") + std::string(f.name) + "=" + given[f.name].dump();
  }
  return text;
}

nlohmann::json faultsJson(const FaultOptions& faults) {
  nlohmann::json j = nlohmann::json::object();
  for (const FaultField& f : kFields) {
    if (const auto* d = std::get_if<double FaultOptions::*>(&f.member)) {
      j[f.name] = faults.**d;
    } else {
      j[f.name] = faults.*std::get<int FaultOptions::*>(f.member);
    }
  }
  return j;
}

}  // namespace rope::sim
