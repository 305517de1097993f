#include "rope/sim/core/limits.h"

#include "rope/sim/core/errors.h"

#include <sstream>

namespace rope::sim {

std::string numberText(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string Range::text() const {
  std::ostringstream t;  // not string + string: g++ 12 flags that with a false -Wrestrict
  t << (min_open ? "(" : "[") << min << ", " << max << "]";
  if (unit[0] != '\0') t << ' ' << unit;
  return t.str();
}

void checkRange(const Range& r, double value, const std::string& written, const std::string& file,
                const std::string& field) {
  if (!r.contains(value)) {
    std::string problem("must be in ");
    problem.append(r.text());
    throw InputError(file, field, written, problem);
  }
}

}  // namespace rope::sim
