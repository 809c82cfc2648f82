// The verdict rules' error rates, measured by simulation: synthetic studies
// with a known truth, drawn from distributions shaped like CartPole returns
// (bounded in [0, 500], skewed, with ties at 500) or skewed without bound,
// put through the same verdict code as real claims (JudgeBetter, JudgeBest,
// JudgeWorst, JudgeRatio, JudgeAbove, JudgeRateThreshold,
// JudgeRateDifference, JudgeSequential) with seeds chosen by
// the data (DoublingLookPlan) or at fixed seeds.
//
// A point's return is 500 with probability `solved` (a solved run: ties at
// the time limit) and otherwise a failure drawn from its FailureShape, all
// times `scale`. Two points of one failure shape and scale with solved
// fractions q_x and q_y have
//   P(X > Y) + P(X = Y) / 2 = 1/2 + (q_x - q_y) / 2
// exactly (the continuous parts are identically distributed, so each wins
// half of their pairs), which sets the effect of rank-based cases: q_x =
// q_y + 2 (A - 1/2) for a probability of improvement A.
#ifndef QPOLE_VERDICTS_VERDICT_SIMULATION_H_
#define QPOLE_VERDICTS_VERDICT_SIMULATION_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "verdicts/findings.h"

namespace qpole {

// How a run that does not reach the time limit scores.
enum class FailureShape {
  kSquared,      // 500 U^2, U uniform in [0, 1): most failures early, a long tail up
  kLow,          // 10 + 20 U: the pole falls within 10-30 steps
  kExponential,  // -ln(1 - U), Exp(1): skewed and unbounded (mean-based claims)
};
// "squared", "low", "exponential"; nullopt for another name.
std::string FailureShapeName(FailureShape shape);
std::optional<FailureShape> ParseFailureShape(const std::string& name);

struct PointShape {
  double solved = 0.3;  // probability of exactly 500 (before scale)
  FailureShape failures = FailureShape::kSquared;
  double scale = 1.0;   // every value is multiplied by it
  double Mean() const;    // the true mean
  double StdDev() const;  // the true standard deviation
};

struct SimulationCase {
  std::string name;  // "better, A = 0.56 (the margin)"
  ClaimKind kind = ClaimKind::kBetter;
  // Point 0 is the named point (the first of better and ratio); for best and
  // worst every other point is compared with it.
  std::vector<PointShape> points;
  // above: the mean's threshold; rate with one point: the fraction of runs.
  double threshold = 0.0;
  // rate: a run reaches when its value is >= at; at 500 a run reaches
  // exactly when it is solved, so the true rate is PointShape::solved.
  // One point: against `threshold`; two: point 0's rate against point 1's.
  double at = 500.0;
  double ratio_low = 0.0, ratio_high = 0.0;  // ratio
  // The verdict that would be wrong here, for the table ("holds", ...).
  std::string wrong;
};

struct SimulationOptions {
  size_t studies = 1000;    // simulated studies per case
  // The plan: DoublingLookPlan(first_seeds, max_seeds), or one look at
  // kFamilyAlpha (FixedSeedPlan) when first_seeds == max_seeds.
  size_t first_seeds = 10;
  size_t max_seeds = 320;
  int resamples = kDefaultBootstrapResamples;
  uint64_t seed = 1;        // every draw derives from it and the study's index
  // The equivalence margin (nullopt: the kind's default); a wider one on P
  // lets a small simulation reach equivalence verdicts.
  std::optional<double> margin;
  int threads = 1;          // results do not depend on it
};

struct SimulationResult {
  SimulationCase sim;
  size_t studies = 0;
  size_t holds = 0, does_not_hold = 0, no_difference = 0, inconclusive = 0;
  double mean_seeds = 0;  // seeds per point at the verdict (the cap when inconclusive)
  // The rate of `count` over `studies` and its binomial standard error
  // sqrt(p (1 - p) / n).
  double Rate(size_t count) const;
  double StandardError(size_t count) const;
};

// The cases of docs/statistics.md's tables with the reference point's
// solved fraction `solved` and failure shape `failures`: better and best of
// 5 at no effect, at the equivalence margin (A = 0.56) and at A = 0.6, 0.64
// and 0.71 (those whose solved fraction stays a probability); best of 5 in
// its least favourable configuration (tied with one other point, far above
// the other three, which have the same shape at a tenth of its scale); worst of 5 at no effect and at the margin; above with the
// threshold at the true mean and at the equivalence margin (d = 0.2); ratio
// with the truth at the edge of the claimed range and at the edge of the
// no-difference band.
std::vector<SimulationCase> StandardSimulationCases(double solved, FailureShape failures);

// The rate claims' hard cases (docs/statistics.md), every run reaching
// exactly when it scores 500 (at = 500), failures of shape `failures`:
// one-sample with the true rate at the threshold (0.5 and 0.9; a false
// "holds" or "does not hold"), at threshold + margin (0.9 against 0.8;
// a false "no meaningful difference") and at 1.0 against 0.9, every run
// at 500 (power); two-sample at equal rates (0.5, 0.9, and 1.0 where
// every run ties at 500), at the margin (1.0 against 0.9, 0.6 against
// 0.5) and at 1.0 against 0.6 (power). The margin is the default, 0.1.
std::vector<SimulationCase> RateSimulationCases(FailureShape failures);

// Runs `options.studies` studies of `sim`. Deterministic given the options
// (not on threads). REQUIRES: sim.points.size() >= 2 (1 for above, 1 or 2
// for rate), solved
// fractions in [0, 1], options.studies >= 1, 1 <= first_seeds <= max_seeds.
SimulationResult SimulateVerdicts(const SimulationCase& sim, const SimulationOptions& options);

}  // namespace qpole

#endif  // QPOLE_VERDICTS_VERDICT_SIMULATION_H_
