#include "agents/exploration.h"

#include <algorithm>

#include "core/error.h"

namespace qpole {

Exploration Exploration::EpsilonGreedy(std::string_view schedule, double start,
                                       double min, double decay, double linear_span) {
  Exploration e;
  QPOLE_CHECK(schedule == "step" || schedule == "episode" || schedule == "linear");
  e.kind_ = schedule == "step"      ? EpsilonScheduleKind::kStep
            : schedule == "episode" ? EpsilonScheduleKind::kEpisode
                                    : EpsilonScheduleKind::kLinear;
  QPOLE_CHECK(e.kind_ != EpsilonScheduleKind::kLinear || linear_span > 0);
  e.start_ = start;
  e.min_ = min;
  e.decay_ = decay;
  e.span_ = linear_span;
  e.epsilon_ = start;
  return e;
}

Exploration Exploration::Noisy() {
  Exploration e;
  e.noisy_ = true;
  return e;
}

void Exploration::Decay() { epsilon_ = std::max(min_, epsilon_ * decay_); }

void Exploration::AfterUpdateRound() {
  if (!noisy_ && kind_ == EpsilonScheduleKind::kStep) Decay();
}

void Exploration::AfterStep(int64_t total_steps) {
  if (noisy_ || kind_ != EpsilonScheduleKind::kLinear) return;
  const double f = std::min(1.0, static_cast<double>(total_steps) / span_);
  epsilon_ = start_ + f * (min_ - start_);
}

void Exploration::AfterEpisode() {
  if (!noisy_ && kind_ == EpsilonScheduleKind::kEpisode) Decay();
}

}  // namespace qpole
