// The verdict of a claim (verdicts/claims.h) from a study's runs, and the
// verdicts on plain samples that it rests on.
//
// A claim compares grid points of one study on one metric. Verdicts are
// decided by intervals, never by point estimates alone, and a claim gets one
// of four verdicts: it holds; it does not hold (the opposite is
// significant); no meaningful difference (the effect is shown to be smaller
// than the claim's equivalence margin: two one-sided tests, Schuirmann 1987,
// Lakens 2017); or inconclusive (none of these at this number of seeds).
//
// Each judgement is made at a level alpha (kFamilyAlpha with fixed seeds; a
// look's share of it with --decide: verdicts/sequential.h). The tests
// and intervals are stats/hypothesis_tests.h's. For every comparison:
//   "X beats Y" uses the probability of improvement P(X > Y) (Agarwal et al.
//   2021, Sec. 4.3; ties count 1/2, "lower is better" metrics are negated)
//   with Brunner and Munzel (2000)'s t interval, its variance floored by two
//   pseudo-placements per point (BrunnerMunzel):
//     X significantly beats Y   when the 1 - alpha interval lies above 1/2
//     Y significantly beats X   when it lies below 1/2
//     X and Y are equivalent    when the 1 - 2 alpha interval lies inside
//                               (1/2 - m, 1/2 + m), m the margin (default
//                               kProbabilityMargin: Vargha and Delaney 2000
//                               call A = 0.56 a small effect)
//   best   does not hold when some other point significantly beats the point;
//          else no meaningful difference when the point is equivalent to some
//          other point (it cannot then be meaningfully better than all: one
//          equivalent point refutes "best", whichever point it is); else holds
//          when the point significantly beats every other point; otherwise
//          inconclusive. Its k - 1 superiority tests are one family and its
//          k - 1 equivalence tests another, each judged by Holm's step-down
//          (Holm 1979) at alpha: ranked by p-value, the r-th (0-based) at
//          level alpha / (k - 1 - r), none after the first that is not
//          significant.
//   worst  the same with the roles swapped.
//   better the same with one comparison: does not hold, no meaningful
//          difference, holds, inconclusive, in that order of precedence.
//   ratio  from the bootstrap-t interval of log(mean(point) / mean(other))
//          (StudentizedLogRatio), mapped back by exp: no meaningful
//          difference when its 1 - 2 alpha interval lies inside [1 / (1 + m),
//          1 + m] (default m kRatioMargin; only for a claimed range that
//          excludes that band); else holds when the 1 - alpha interval lies
//          inside [ratio_low, ratio_high], does not hold when it misses that
//          range; otherwise inconclusive.
//   above  per point, the bootstrap-t interval of the mean (StudentizedMean)
//          against the threshold, and for equivalence inside threshold +- m
//          sd (default m kStandardizedMargin, Cohen's small d; sd the
//          point's sample standard deviation) or +- m in the metric's units
//          when the claim sets `margin`. Does not hold when the mean lies
//          significantly below the threshold at some point; else no
//          meaningful difference when it is equivalent to the threshold at
//          some point; else holds when it lies significantly above at every
//          point; otherwise inconclusive. With k > 1 points the k tests of
//          each kind are one family under Holm's step-down at alpha. A point
//          whose runs all have one value gets no interval (inconclusive).
//   rate   counts, not means: a run reaches when its metric is >= `at` (<=
//          where lower is better; a diverged run never reaches). One-sample
//          (against `threshold`): Clopper and Pearson (1934)'s exact
//          interval of the fraction reaching; two-sample (against `other`):
//          Newcombe (1998)'s hybrid score interval (his method 10, from
//          Wilson 1927 score intervals) of the difference of the two
//          fractions, against 0. Does not hold when the 1 - alpha interval
//          lies below the threshold (below 0); else no meaningful
//          difference when the 1 - 2 alpha interval lies inside threshold +-
//          m (inside +- m; default m kRateMargin); else holds when the 1 -
//          alpha interval lies above; otherwise inconclusive. Runs that all
//          reach (ten at 500) are a count like any other: 10 of 10 has the
//          exact interval [0.69, 1] at 95 %.
// Every verdict needs at least kMinRunsForVerdict runs at each point it
// compares; with fewer the verdict is inconclusive whatever the intervals
// say.
// Censored metrics (episodes_to_*): a run that never reached the threshold
// counts as +inf, which the probability of improvement handles by rank; they
// may not be used with ratio or above. A run whose metric is not finite (it
// diverged: summary.json holds null) counts as the worst outcome in a
// rank-based comparison (best, worst, better) and as a run that does not
// reach in a rate, and makes a mean-based one (ratio, above) not measured;
// the measured lines count such runs.
#ifndef QPOLE_VERDICTS_FINDINGS_H_
#define QPOLE_VERDICTS_FINDINGS_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "studies/study_data.h"
#include "verdicts/claims.h"
#include "stats/stats.h"

namespace qpole {

// Family-wise error rate of the comparisons behind one verdict, for each kind
// of wrong decision, over all looks.
inline constexpr double kFamilyAlpha = 0.05;

enum class Verdict { kHolds, kDoesNotHold, kNoDifference, kInconclusive, kNotMeasured };

// "holds", "does not hold", "no meaningful difference", "inconclusive",
// "not measured".
std::string VerdictName(Verdict verdict);

// The values of one point: its label and one value per finished run (+inf
// for a censored metric never reached).
struct PointSample {
  std::string label;
  // One value per run; a diverged run's value is the worst outcome (-inf, or
  // +inf where lower is better) and is counted in `diverged`.
  std::vector<double> values;
  // The mean with its interval as the study's summary.json has it, shown
  // instead of a fresh bootstrap so the report quotes one interval per point
  // and metric; nullopt: bootstrapped here.
  std::optional<Estimate> mean = std::nullopt;
  // Runs whose metric was not finite (included in values as the worst).
  size_t diverged = 0;
};

// One pairwise comparison behind a verdict.
struct Comparison {
  std::string label;     // "α = 0.5 vs α = 0.1"
  Estimate probability;  // P(first beats second) with the interval judged
  double confidence = 0.95;  // that interval's level (Holm-adjusted for best/worst)
  double p_value = 1.0;      // two-sided bootstrap p-value of P = 1/2
  // The equivalence test: the interval at equivalence_confidence (1 - 2 x its
  // Holm level), its p-value (the larger of the two one-sided ones against
  // 1/2 -+ margin), and whether it showed equivalence.
  Estimate equivalence;
  double equivalence_confidence = 0.9;
  double equivalence_p_value = 1.0;
  bool equivalent = false;
};

// Default equivalence margins (see the file comment and Claim::margin).
inline constexpr double kProbabilityMargin = 0.06;    // |P(X > Y) - 1/2|
inline constexpr double kRatioMargin = 0.1;           // ratio in [1/1.1, 1.1]
inline constexpr double kStandardizedMargin = 0.2;    // |mean - threshold| / sd
// |rate - threshold| or |rate difference|: ten percentage points, about
// Cohen's small effect h = 0.2 near a rate of 1/2 (docs/statistics.md).
inline constexpr double kRateMargin = 0.1;

// How one verdict is judged.
struct JudgeOptions {
  double alpha = kFamilyAlpha;   // the level of this judgement, in (0, 1/2)
  std::optional<double> margin;  // the claim's margin; nullopt: the default
  BootstrapOptions bootstrap;    // resamples, seed and first stream index
};

// The margin a claim of `kind` is judged with, and how the report states it
// ("P(X > Y) within 1/2 +- 0.06 (Vargha and Delaney 2000)").
double MarginFor(ClaimKind kind, const std::optional<double>& margin);
std::string DescribeMargin(ClaimKind kind, const std::optional<double>& margin);

// Fewer runs than this at a compared point make any verdict inconclusive.
inline constexpr size_t kMinRunsForVerdict = 5;

struct Finding {
  Verdict verdict = Verdict::kNotMeasured;
  // What qpole measured, as short lines of text: per point its mean (or
  // median for censored metrics) with the 95% interval, and for a ratio the
  // ratio of means with its interval (its level stated when not 95%). An
  // above claim's points show instead the interval of the mean the verdict
  // judged, at the level it was judged at (Holm's step of the look's
  // alpha), labelled with that level.
  std::vector<std::string> measured;
  // The probabilities of improvement the verdict rests on (best, worst,
  // better), one line each in `comparison_lines`.
  std::vector<Comparison> comparisons;
  std::vector<std::string> comparison_lines;
  Estimate ratio;     // kind ratio
  // Kind rate: the rate (one-sample) or the difference of the two rates
  // (two-sample) with the interval the verdict judged, at rate_confidence.
  Estimate rate;
  double rate_confidence = 0.95;
  std::string reason;  // one sentence: why this verdict
  double alpha = kFamilyAlpha;  // the level the verdict was judged at
  std::string margin;           // the equivalence margin, as DescribeMargin states it
  size_t seeds = 0;             // runs per compared point (the fewest) it used
  // Sequential judgements (JudgeClaimSequential): the look (from 1) that
  // gave the verdict, or the last one judged, of `looks` planned; 0 with
  // fixed seeds.
  size_t look = 0;
  size_t looks = 0;
  // Inconclusive at the last planned look: an estimate of the seeds per point
  // a decision would need at the observed effect and spread (normal
  // approximation at the last look's level, Bonferroni over the claim's
  // comparisons); nullopt otherwise or when no decision is in reach at the
  // observed effect. Extending inconclusive studies to it decides about 70-75
  // % of them: an estimate, not a promise.
  std::optional<double> seeds_needed;
};

// Verdicts on plain samples (the rules in the file comment).
// options.bootstrap gives the seed and first stream index; each interval uses
// its own stream index from there. REQUIRES: index (and other) <
// samples.size(), every sample non-empty and free of NaN, samples.size() >= 2
// for best/worst, 0 < options.alpha < 1/2.
Finding JudgeBest(const std::vector<PointSample>& samples, size_t index,
                  bool higher_is_better, const JudgeOptions& options);
Finding JudgeWorst(const std::vector<PointSample>& samples, size_t index,
                   bool higher_is_better, const JudgeOptions& options);
Finding JudgeBetter(const PointSample& point, const PointSample& other,
                    bool higher_is_better, const JudgeOptions& options);
// REQUIRES: finite values, all > 0 (so that every resample's log ratio of
// means exists).
Finding JudgeRatio(const PointSample& point, const PointSample& other, double ratio_low,
                   double ratio_high, const JudgeOptions& options);
// REQUIRES: finite values.
Finding JudgeAbove(const std::vector<PointSample>& samples, double threshold,
                   const JudgeOptions& options);
// rate, one-sample: the fraction of `point`'s runs reaching `at` against
// `threshold`. REQUIRES: 0 < threshold < 1.
Finding JudgeRateThreshold(const PointSample& point, double at, double threshold,
                           bool higher_is_better, const JudgeOptions& options);
// rate, two-sample: `point`'s fraction reaching `at` against `other`'s.
Finding JudgeRateDifference(const PointSample& point, const PointSample& other, double at,
                            bool higher_is_better, const JudgeOptions& options);

// Judges `claim` on `study` (nullptr: the study was not run, kNotMeasured),
// each point's values read from its runs' summary.json (PointMetricValues).
// Also kNotMeasured, with the reason, when a point is not found, a point has
// no finished run with the metric, or a ratio's denominator is not positive.
// The bootstrap seed is fixed (kFindingsBootstrapSeed); `claim_index`
// separates the streams of different claims (ClaimStreamIndex).
// Only runs with seed index < seed_limit count (SIZE_MAX: every finished
// run), and the judgement is at level `alpha`; `look` (0-based) separates the
// bootstrap streams of the looks of one claim.
Finding JudgeClaim(const Claim& claim, size_t claim_index, const StudyData* study,
                   const std::vector<std::string>& point_labels,
                   size_t seed_limit = SIZE_MAX, double alpha = kFamilyAlpha,
                   size_t look = 0);

// The claim_index a report passes for `claim`: CRC-32C of its id, so that a
// claim's bootstrap streams do not depend on its place in the claims file or
// on which claims are judged with it.
uint64_t ClaimStreamIndex(const Claim& claim);

// The seed of every findings bootstrap, so verdicts are reproducible.
inline constexpr uint64_t kFindingsBootstrapSeed = 20231215;

// The rules above as HTML-free sentences, for the report.
std::vector<std::string> VerdictRules();

// What the error rates cover in a report of `claims` claims, one sentence
// for the top of its findings: each claim is held at kFamilyAlpha per kind
// of wrong verdict, nothing covers the claims together, and the expected
// number of wrong verdicts of a kind if every claim sat at its least
// favourable truth is claims x kFamilyAlpha.
std::string ReportErrorStatement(size_t claims);

}  // namespace qpole

#endif  // QPOLE_VERDICTS_FINDINGS_H_
