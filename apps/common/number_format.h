#pragma once
// The numbers of the binaries' tables, labels and verdict texts, formatted in one place so that
// the same value reads the same in every output.

#include <cmath>
#include <iomanip>
#include <ios>
#include <sstream>
#include <string>

namespace rope::sim::bench {

/// v as a default-formatted stream writes it: 6 significant digits, "nan" and "inf" as such
/// ("0.6", "27.2858", "1e-06").
inline std::string streamed(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

/// v with `precision` significant digits in the stream's default notation ("0.398",
/// "1.84e+03"), or "n/a" when v is not finite (a statistic of no samples).
inline std::string num(double v, int precision = 3) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream o;
  o << std::setprecision(precision) << v;
  return o.str();
}

/// v with `digits` digits after the point ("0.400"), or "n/a" when v is not finite.
inline std::string fixedNum(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

/// 100 v with 3 significant digits and a percent sign ("0.398%"), "n/a%" when not finite.
inline std::string pct(double v) { return num(100.0 * v, 3) + "%"; }

}  // namespace rope::sim::bench
