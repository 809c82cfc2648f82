#include "agents/lr_schedule.h"

#include <algorithm>

#include "core/error.h"

namespace qpole {

LrScheduleKind ParseLrSchedule(std::string_view name) {
  if (name == "constant") return LrScheduleKind::kConstant;
  if (name == "linear") return LrScheduleKind::kLinear;
  QPOLE_CHECK(name == "cosine");
  return LrScheduleKind::kCosine;
}

double CosPiUnit(double x) {
  QPOLE_CHECK(x >= 0.0 && x <= 1.0);
  // cos(pi x) = -cos(pi (1 - x)); 1 - x is exact for x in [1/2, 1].
  const bool reflect = x > 0.5;
  const double r = reflect ? 1.0 - x : x;
  const double u = 3.141592653589793 * r;  // in [0, pi/2]
  const double z = u * u;
  // cos u = 1 - z/(1*2) (1 - z/(3*4) (1 - z/(5*6) (...))), 13 terms: the first
  // omitted term, (pi/2)^26 / 26!, is below 1e-21.
  double c = 1.0;
  for (int k = 13; k >= 1; --k) {
    const double d = static_cast<double>((2 * k - 1) * (2 * k));
    c = 1.0 - z / d * c;
  }
  return reflect ? -c : c;
}

double LrSchedule::At(int64_t env_steps) const {
  if (kind == LrScheduleKind::kConstant) return start;
  QPOLE_CHECK(span > 0);
  QPOLE_CHECK(env_steps >= 0);
  const double f =
      std::min(1.0, static_cast<double>(env_steps) / static_cast<double>(span));
  // From the end of the budget on, the floor itself: start + (end - start)
  // rounds to within a few ulp of end, not always to end.
  if (kind == LrScheduleKind::kLinear) return f < 1.0 ? start + (end - start) * f : end;
  return end + (start - end) * 0.5 * (1.0 + CosPiUnit(f));
}

}  // namespace qpole
