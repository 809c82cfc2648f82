// The statistical building blocks of the verdict rules (verdicts/findings.h):
// studentized statistics (an estimate, its standard error and the law of
// its pivot) with their intervals and p-values; Brunner and Munzel (2000)'s
// test of P(X > Y), whose variance keeps a floor where runs tie (at 500, the
// time limit) or few seeds leave a sample without spread; bootstrap-t
// statistics of a mean and of a ratio of means (Hall 1988); families of such
// tests under Holm's step-down procedure (Holm 1979), superiority and
// equivalence (two one-sided tests, Schuirmann 1987); and the normal-
// approximation estimate of the seeds a decision would need.
//
// Why not the percentile bootstrap the rules used before: where most runs of
// two points score exactly 500, most resamples of P(X > Y) are exactly 1/2
// and the interval shrinks to [1/2, 1/2], inside any equivalence margin, and
// at 10 seeds its tails are too thin for the small levels of the first looks
// (docs/statistics.md gives the measured error rates of both).
#ifndef QPOLE_STATS_HYPOTHESIS_TESTS_H_
#define QPOLE_STATS_HYPOTHESIS_TESTS_H_

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "stats/stats.h"

namespace qpole {

// An estimate with its standard error and the law of the pivot (estimate -
// truth) / se: Student's t with `df` degrees of freedom, or, where `pivots`
// is not empty, the more conservative of that t law and the bootstrap-t law
// of those resampled pivots, end by end: each interval end is the outer of
// the two, each one-sided p-value the larger. Bootstrap-t alone corrects the
// skew of returns with a long tail of failures, but where most runs tie at
// 500 its pivots come from few distinct resamples and its ends can fall
// inside the t interval's (measured in docs/statistics.md).
struct StudentizedStatistic {
  double point = 0.0;
  double se = 0.0;              // > 0
  double df = 0.0;              // the t law's degrees of freedom
  std::vector<double> pivots;   // sorted ascending; empty: Student's t alone

  // The two-sided interval at `confidence`: [point - q((1 + c) / 2) se,
  // point - q((1 - c) / 2) se], q the pivot's quantile (the outer end of
  // the two laws'), clipped to [low, high] (the statistic's range: a
  // probability stays in [0, 1]).
  Estimate Interval(double confidence,
                    double low = -std::numeric_limits<double>::infinity(),
                    double high = std::numeric_limits<double>::infinity()) const;
  // One-sided p-values: of "the truth lies above `bound`" (small when the
  // estimate lies far above it), P(pivot >= (point - bound) / se), and of
  // "below", P(pivot <= (point - bound) / se). The interval at 1 - 2a lies
  // above `bound` exactly when PAbove(bound) < a.
  double PAbove(double bound) const;
  double PBelow(double bound) const;
  // Two-sided p-value of "the truth equals null_value": 2 min(PAbove,
  // PBelow), at most 1.
  double TwoSidedP(double null_value) const;
};

// Brunner and Munzel (2000, "The nonparametric Behrens-Fisher problem:
// asymptotic theory and a small-sample approximation", Biometrical Journal
// 42: 17-25): p = P(X > Y) + P(X = Y) / 2 estimated by the fraction of pairs
// (ties half), its variance by the placements (each x's fraction of y below
// it, ties half; each y's fraction of x above it), var(P_x) / n_x +
// var(P_y) / n_y, and a t law with Satterthwaite's degrees of freedom.
// The variance floor: each sample's placements are augmented by one at 0
// and one at 1 before their variance is taken (as if each point had one
// more run below and one above every run of the other), the pseudo-
// observations of Agresti and Caffo (2000) for two proportions; the
// estimate p itself is not shifted. It matters where a sample's placements
// all tie (ten runs at 500: variance 0, an interval of width 0) and fades as
// 1 / n. Values may be +-inf (ranked as such). REQUIRES: x and y non-empty,
// no NaN, x.size() + y.size() > 2.
StudentizedStatistic BrunnerMunzel(std::span<const double> x, std::span<const double> y);

// The mean of `values` with its bootstrap-t law (Hall 1988, "Theoretical
// comparison of bootstrap confidence intervals", Ann. Statist. 16: 927-953;
// Efron and Tibshirani 1993, ch. 12): se = sd / sqrt(n); each of b.resamples
// resamples draws values.size() runs uniformly with replacement from
// MakeStream(b.seed, kBootstrap, stream) and gives the pivot (mean_r - mean)
// / (sd_r / sqrt(n)), +-1e300 where sd_r is 0 (by the sign of mean_r -
// mean; 0 when equal). nullopt when the values have no spread (all equal):
// no interval can be formed from identical runs. REQUIRES: values.size() >=
// 2, all finite.
std::optional<StudentizedStatistic> StudentizedMean(std::span<const double> values,
                                                    const BootstrapOptions& b,
                                                    uint64_t stream);

// The standardised distance d = (mean - threshold) / sd of `values` with its
// bootstrap-t law: se(d) by the delta method from the sample's own moments,
// sqrt((1 - d skewness + d^2 (kurtosis - 1) / 4) / n) ((1 + d^2 / 2) / n for
// normal runs; returns that mostly tie at 500 have a large kurtosis, which
// the normal formula misses), resampled as StudentizedMean; a resample without spread has the
// pivot +-1e300 by the sign of its distance. Equivalence in units of sd must
// carry the sd's own uncertainty: a band threshold +- m sd fixed at the
// sample's sd is too wide whenever that sd comes out high. nullopt when the
// values have no spread. REQUIRES: values.size() >= 2, all finite.
std::optional<StudentizedStatistic> StudentizedStandardized(std::span<const double> values,
                                                            double threshold,
                                                            const BootstrapOptions& b,
                                                            uint64_t stream);

// log(mean(x) / mean(y)) with its bootstrap-t law: se by the delta method,
// sqrt(s_x^2 / (n_x m_x^2) + s_y^2 / (n_y m_y^2)); each resample draws x's
// runs then y's, independently, from one stream. nullopt when neither
// sample has spread. REQUIRES: sizes >= 2, all values finite and > 0.
std::optional<StudentizedStatistic> StudentizedLogRatio(std::span<const double> x,
                                                        std::span<const double> y,
                                                        const BootstrapOptions& b,
                                                        uint64_t stream);

// One test of a family judged by Holm's step-down procedure.
struct HolmTest {
  HolmStep step;
  double p_value = 1.0;
  Estimate interval;  // at 1 - step.level
  int decided = 0;    // +1: significantly above the null value, -1: below, 0: not decided
};
// One equivalence test (two one-sided tests, Schuirmann 1987) of a family
// judged by Holm's step-down procedure.
struct EquivalenceTest {
  HolmStep step;
  double p_value = 1.0;  // the larger of the two one-sided p-values
  Estimate interval;     // at 1 - 2 step.level
  bool equivalent = false;
};

// Holm's step-down (Holm 1979) at `alpha` over the tests "statistic i equals
// `null_value`": p-values TwoSidedP, test i judged by its interval at 1 -
// (its Holm level), clipped to [low, high]; in rank order, and once one is
// not significant, none of higher rank is.
std::vector<HolmTest> HolmStepDown(const std::vector<StudentizedStatistic>& tests,
                                   double null_value, double alpha,
                                   double low = -std::numeric_limits<double>::infinity(),
                                   double high = std::numeric_limits<double>::infinity());

// Holm's step-down at `alpha` over the equivalence tests "statistic i lies
// in (lows[i], highs[i])": test i's p-value is max(PAbove(low), PBelow(high)),
// and it shows equivalence when its interval at 1 - 2 (its Holm level) lies
// inside; in rank order, none after the first that does not. Intervals are
// clipped to [low, high] as for HolmStepDown. REQUIRES: lows, highs of
// tests.size().
std::vector<EquivalenceTest> HolmEquivalence(
    const std::vector<StudentizedStatistic>& tests, const std::vector<double>& lows,
    const std::vector<double>& highs, double alpha,
    double low = -std::numeric_limits<double>::infinity(),
    double high = std::numeric_limits<double>::infinity());

// Intervals for proportions: how often runs reach a threshold (the rate
// claims of verdicts/findings.h). Each takes counts, so ties (every run at
// 500) are no special case: 10 of 10 is a count like any other.

// Clopper and Pearson (1934, "The use of confidence or fiducial limits
// illustrated in the case of the binomial", Biometrika 26: 404-413)'s exact
// interval for a binomial proportion from `successes` of `n` trials, two-
// sided at `confidence`: lower = BetaQuantile((1 - c) / 2, x, n - x + 1) (0
// when x = 0), upper = BetaQuantile((1 + c) / 2, x + 1, n - x) (1 when x =
// n); point = x / n. Each end misses the true proportion with probability
// at most (1 - c) / 2, whatever it is (conservative: the binomial's steps
// make it less). REQUIRES: successes <= n, n >= 1, 0 < confidence < 1.
Estimate ClopperPearsonInterval(size_t successes, size_t n, double confidence);

// Wilson (1927, "Probable inference, the law of succession, and statistical
// inference", JASA 22: 209-212)'s score interval for a binomial proportion:
// the p with |x / n - p| <= z sqrt(p (1 - p) / n), z = NormalQuantile((1 +
// c) / 2), in closed form (2 n p^ + z^2 -+ z sqrt(z^2 + 4 n p^ (1 - p^))) /
// (2 (n + z^2)); exactly 0 below at x = 0 and 1 above at x = n.
// REQUIRES: as for ClopperPearsonInterval.
Estimate WilsonInterval(size_t successes, size_t n, double confidence);

// Newcombe (1998, "Interval estimation for the difference between
// independent proportions: comparison of eleven methods", Stat. Med. 17:
// 873-890)'s hybrid score interval (his method 10) for p1 - p2 from x1 of n1
// and x2 of n2 independent trials: with each proportion's Wilson interval
// [l_i, u_i] at `confidence`, d = p1^ - p2^,
//   lower = d - sqrt((p1^ - l1)^2 + (u2 - p2^)^2),
//   upper = d + sqrt((u1 - p1^)^2 + (p2^ - l2)^2),
// within [-1, 1]. Its coverage is close to nominal but not exact
// (docs/statistics.md measures it where runs tie at 500). z comes from
// NormalQuantile (Acklam's approximation, relative error below 1.2e-9:
// interval ends move by less than 1e-9, far below what one run changes).
// REQUIRES: x1 <= n1, x2 <= n2, n1, n2 >= 1, 0 < confidence < 1.
Estimate NewcombeDifferenceInterval(size_t x1, size_t n1, size_t x2, size_t n2,
                                    double confidence);

// Seeds per point at which z * se (se scaling as 1 / sqrt(seeds)) shrinks to
// `distance`: n (z se / distance)^2, at least n; +inf when distance <= 0.
double SeedsFor(size_t n, double se, double distance, double z);

// The estimate a finding stores: nullopt when no decision is in reach
// (`seeds` infinite), else `seeds` rounded up.
std::optional<double> SeedsEstimate(double seeds);

}  // namespace qpole

#endif  // QPOLE_STATS_HYPOTHESIS_TESTS_H_
