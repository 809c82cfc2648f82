// The DQN family's learning-rate schedule: the rate the optimiser uses at
// each update, a function of the env steps so far (dqn.lr_schedule).
//
//   kConstant: lr0 throughout (the optimiser's rate is never changed).
//   kLinear:   lr0 + (lr_final - lr0) * t / T, and lr_final from t = T on.
//   kCosine:   lr_final + (lr0 - lr_final) * 0.5 * (1 + cos(pi * min(1, t / T)))
//              (cosine annealing without restarts: Loshchilov & Hutter 2017,
//              "SGDR", Eq. 5 with a single cycle of T env steps).
//
// t is the env steps so far and T is dqn.total_steps; from T on the rate is
// lr_final exactly (for cosine, 1 + cos(pi) is 0). The arithmetic is
// binary64 in the order written above, and the cosine is qpole's own
// (CosPiUnit: + - * / only), not std::cos, which glibc picks by CPU: the
// same bits on every machine.
#ifndef QPOLE_AGENTS_LR_SCHEDULE_H_
#define QPOLE_AGENTS_LR_SCHEDULE_H_

#include <cstdint>
#include <string_view>

namespace qpole {

enum class LrScheduleKind { kConstant, kLinear, kCosine };

// "constant" | "linear" | "cosine". REQUIRES: one of those (the config's
// Describe checks the key).
LrScheduleKind ParseLrSchedule(std::string_view name);

struct LrSchedule {
  LrScheduleKind kind = LrScheduleKind::kConstant;
  double start = 0.001;  // lr0, the rate at t = 0
  double end = 0.0;       // lr_final, reached at t = span and kept after it
  int64_t span = 0;        // T in env steps; REQUIRES: > 0 unless constant

  // The rate after `env_steps` env steps (see the header comment).
  // REQUIRES: env_steps >= 0.
  double At(int64_t env_steps) const;
};

// cos(pi * x) for x in [0, 1], to within a few ulp, with + - * / only in a
// fixed order (a Taylor series in Horner form on [0, pi/2], reflected for
// x > 1/2). Exposed for its test. REQUIRES: 0 <= x <= 1.
double CosPiUnit(double x);

}  // namespace qpole

#endif  // QPOLE_AGENTS_LR_SCHEDULE_H_
