#include "agents/lr_schedule.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace qpole {

LrScheduleKind ParseLrSchedule(std::string_view name) {
  if (name == "constant") return LrScheduleKind::kConstant;
  if (name == "linear") return LrScheduleKind::kLinear;
  QPOLE_CHECK(name == "cosine");
  return LrScheduleKind::kCosine;
}

double LrSchedule::At(int64_t env_steps) const {
  if (kind == LrScheduleKind::kConstant) return start;
  QPOLE_CHECK(span > 0);
  QPOLE_CHECK(env_steps >= 0);
  const double f =
      std::min(1.0, static_cast<double>(env_steps) / static_cast<double>(span));
  // From the end of the budget on, the floor itself: start + (end - start)
  // rounds to within a few ulp of end, not always to end.
  if (f >= 1.0) return end;
  if (kind == LrScheduleKind::kLinear) return start + (end - start) * f;
  return end + (start - end) * 0.5 * (1.0 + std::cos(3.141592653589793 * f));
}

}  // namespace qpole
