#include "rope/sim/flight/flight.h"

#include "rope/sim/core/errors.h"

#include <cmath>
#include <sstream>
#include <string>

// The checks of the flight's options and faults.

namespace rope::sim {
namespace {

void requirePositive(double v, const char* field) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw InputError("", field, std::to_string(v), "must be a positive finite number");
  }
}

void requireRange(double v, double lo, double hi, const char* field) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream s;
    s << "must be in [" << lo << ", " << hi << "]";
    std::ostringstream got;
    got << v;
    throw InputError("", std::string("faults.") + field, got.str(), s.str());
  }
}

}  // namespace

void FaultOptions::validate() const {
  requireRange(sweep_drop_probability, 0.0, 1.0, "sweep_drop_probability");
  if (sweep_drop_burst < 1 || sweep_drop_burst > 1000) {
    throw InputError("", "faults.sweep_drop_burst", std::to_string(sweep_drop_burst),
                     "must be in [1, 1000]");
  }
  requireRange(sweep_delay_s, 0.0, 60.0, "sweep_delay_s");
  if (!std::isfinite(phantom_at_s)) {
    throw InputError("", "faults.phantom_at_s", "nan", "must be finite (negative: never)");
  }
  requireRange(phantom_radius_m, 1e-3, 10.0, "phantom_radius_m");
  requireRange(phantom_ahead_m, 1e-3, 100.0, "phantom_ahead_m");
  requireRange(blind_sector_deg, 0.0, 360.0, "blind_sector_deg");
  if (!(blind_sector_from_deg >= 0.0 && blind_sector_from_deg < 360.0)) {
    throw InputError("", "faults.blind_sector_from_deg", std::to_string(blind_sector_from_deg),
                     "must be in [0, 360)");
  }
  if (plan_timeouts < 0 || plan_timeouts > 1000) {
    throw InputError("", "faults.plan_timeouts", std::to_string(plan_timeouts),
                     "must be in [0, 1000]");
  }
  if (!std::isfinite(home_blocked_at_s)) {
    throw InputError("", "faults.home_blocked_at_s", "nan", "must be finite (negative: never)");
  }
}

void FlightOptions::validate() const {
  faults.validate();
  requirePositive(control_dt_s, "control_dt_s");
  requirePositive(replan_check_period_s, "replan_check_period_s");
  if (!(recheck_margin_fraction >= 0.0 && recheck_margin_fraction <= 1.0)) {
    throw InputError("", "recheck_margin_fraction", std::to_string(recheck_margin_fraction),
                     "must be in [0, 1]");
  }
  requirePositive(plan_time_limit_s, "time_limit_s");
  requirePositive(max_mission_time_s, "max_mission_time_s");
  if (return_goal && !return_goal->allFinite()) {
    throw InputError("", "return_goal", "", "coordinates must be finite");
  }
  if (!std::isfinite(survey_s)) throw InputError("", "survey_s", "nan", "must be finite");
  if (max_replans < 0) {
    throw InputError("", "max_replans", std::to_string(max_replans), "must be >= 0");
  }
  if (max_plan_retries < 0 || max_plan_retries > 100) {
    throw InputError("", "max_plan_retries", std::to_string(max_plan_retries),
                     "must be in [0, 100]");
  }
  if (threads < 0) throw InputError("", "threads", std::to_string(threads), "must be >= 0");
}

}  // namespace rope::sim
