// The verdict rules' error rates, measured by simulation: synthetic studies
// with a known effect, drawn from distributions shaped like CartPole returns
// (bounded in [0, 500], skewed, with ties at 500), put through the same
// verdict code as real claims (JudgeBetter, JudgeBest, JudgeSequential) with
// seeds chosen by the data (DoublingLookPlan).
//
// A point's return is 500 with probability q (a solved run: ties) and
// otherwise 500 U^2, U uniform in [0, 1) (skewed towards low returns). Two
// points with the same shape and probabilities q_x and q_y have
//   P(X > Y) + P(X = Y) / 2 = 1/2 + (q_x - q_y) / 2
// exactly (the continuous parts are identically distributed, so each wins
// half of their pairs), which sets the effect: q_y = kBaseSolved and q_x =
// kBaseSolved + 2 (A - 1/2) for a probability of improvement A.
#ifndef QPOLE_REPORT_VERDICT_SIMULATION_H_
#define QPOLE_REPORT_VERDICT_SIMULATION_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "report/findings.h"

namespace qpole {

// The solved fraction of the reference point.
inline constexpr double kBaseSolved = 0.3;

struct SimulationCase {
  std::string name;     // "better, A = 0.5 (no effect)"
  ClaimKind kind = ClaimKind::kBetter;  // kBetter (2 points) or kBest
  size_t points = 2;    // kBest: the named point and points - 1 others
  // P(named point > each other point); the others are all alike.
  double effect = 0.5;
};

struct SimulationOptions {
  size_t studies = 1000;    // simulated studies per case
  size_t first_seeds = 10;  // the plan: DoublingLookPlan(first_seeds, max_seeds)
  size_t max_seeds = 320;
  int resamples = kDefaultBootstrapResamples;
  uint64_t seed = 1;        // every draw derives from it and the study's index
  // The equivalence margin on P (nullopt: kProbabilityMargin); a wider one
  // lets a small simulation reach equivalence verdicts.
  std::optional<double> margin;
  int threads = 1;          // results do not depend on it
};

struct SimulationResult {
  SimulationCase sim;
  size_t studies = 0;
  size_t holds = 0, does_not_hold = 0, no_difference = 0, inconclusive = 0;
  double mean_seeds = 0;  // seeds per point at the verdict (the cap when inconclusive)
  // The binomial standard error of a rate p over `studies`: sqrt(p (1 - p) / n).
  double Rate(size_t count) const;
  double StandardError(size_t count) const;
};

// The cases of docs/statistics.md's table: better and best over 5 points, at
// no effect, at the equivalence margin (A = 0.56, Vargha and Delaney's small
// effect), and at medium (0.64) and large (0.71) effects.
std::vector<SimulationCase> StandardSimulationCases();

// Runs `options.studies` studies of `sim`. Deterministic given the options
// (not on threads). REQUIRES: sim.effect in [0.5 - kBaseSolved / 2, 0.5 +
// (1 - kBaseSolved) / 2] (so q_x is a probability), sim.points >= 2,
// options.studies >= 1, 1 <= first_seeds < max_seeds.
SimulationResult SimulateVerdicts(const SimulationCase& sim, const SimulationOptions& options);

}  // namespace qpole

#endif  // QPOLE_REPORT_VERDICT_SIMULATION_H_
