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
// lr_final exactly. The arithmetic is binary64 in the order written above;
// the cosine is the C library's std::cos, as the environment's is (the same
// bits on every x86-64-v3 CPU and aarch64 with the same glibc).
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

}  // namespace qpole

#endif  // QPOLE_AGENTS_LR_SCHEDULE_H_
