// The statistical building blocks of the verdict rules (report/findings.h):
// families of bootstrap tests under Holm's step-down procedure (Holm 1979),
// superiority and equivalence (two one-sided tests, Schuirmann 1987); the
// mean's resamples behind ratio and above claims; and the normal-
// approximation estimate of the seeds a decision would need. Each works
// from resamples the caller draws, so its results are the bits of those.
#ifndef QPOLE_REPORT_VERDICT_TESTS_H_
#define QPOLE_REPORT_VERDICT_TESTS_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "experiment/stats.h"

namespace qpole {

// One bootstrap test of a family judged by Holm's step-down procedure.
struct HolmTest {
  HolmStep step;
  double p_value = 1.0;
  Estimate interval;  // the percentile interval at 1 - step.level
  int decided = 0;    // +1: significantly above the null value, -1: below, 0: not decided
};
// One equivalence test (two one-sided tests, Schuirmann 1987) of a family
// judged by Holm's step-down procedure.
struct EquivalenceTest {
  HolmStep step;
  double p_value = 1.0;  // max of the one-sided bootstrap p-values
  Estimate interval;     // the percentile interval at 1 - 2 step.level
  bool equivalent = false;
};

// Holm's step-down (Holm 1979) at `alpha` over the tests "statistic i equals
// `null_value`", test i given by its observed statistic points[i] and its
// bootstrap resamples[i]: p-values by BootstrapPValue, test i judged by its
// percentile interval at 1 - (its Holm level); in rank order, and once one is
// not significant, none of higher rank is.
std::vector<HolmTest> HolmStepDown(const std::vector<double>& points,
                                   const std::vector<std::vector<double>>& resamples,
                                   double null_value, double alpha);

// The fraction of `statistics` at or beyond `bound` on one side (equal ones
// count half): the one-sided bootstrap p-value of "statistic beyond bound".
double OneSidedPValue(std::span<const double> statistics, double bound, bool below);

// Holm's step-down at `alpha` over the equivalence tests "statistic i lies in
// (low, high)": test i's p-value is the larger of its two one-sided bootstrap
// p-values, and it shows equivalence when its percentile interval at 1 - 2
// (its Holm level) lies inside (low, high); in rank order, none after the
// first that does not.
std::vector<EquivalenceTest> HolmEquivalence(const std::vector<double>& points,
                                             const std::vector<std::vector<double>>& resamples,
                                             double low, double high, double alpha);

// The standard error behind a percentile interval at `confidence`, read as a
// normal interval.
double StandardErrorOf(const Estimate& e, double confidence);

// Seeds per point at which z * se (se scaling as 1 / sqrt(seeds)) shrinks to
// `distance`: n (z se / distance)^2, at least n; +inf when distance <= 0.
double SeedsFor(size_t n, double se, double distance, double z);

// The estimate a finding stores: nullopt when no decision is in reach
// (`seeds` infinite), else `seeds` rounded up.
std::optional<double> SeedsEstimate(double seeds);

// Resamples of the mean (and of the standard deviation, ddof 1) of `values`:
// each draws values.size() runs uniformly with replacement from
// MakeStream(seed, kBootstrap, stream), as StratifiedBootstrapCi does, so the
// means are the bits of its statistics.
void MeanResamples(const std::vector<double>& values, const BootstrapOptions& b, uint64_t stream,
                   std::vector<double>& means, std::vector<double>& sds);

// (mean - threshold) / sd, with 0 / 0 = 0 and x / 0 = +-1e300 (finite, so
// that interpolated quantiles never meet inf - inf).
double Standardized(double mean, double sd, double threshold);

}  // namespace qpole

#endif  // QPOLE_REPORT_VERDICT_TESTS_H_
