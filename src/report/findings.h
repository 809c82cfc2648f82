// The seed report's findings as data (configs/claims.toml) and their
// verdicts from a study's runs.
//
// A claim compares grid points of one study on one metric. Verdicts are
// decided by 95% intervals, never by point estimates alone:
//   "X beats Y" uses the probability of improvement P(X > Y) (Agarwal et al.
//   2021, Sec. 4.3; ties count 1/2, "lower is better" metrics are negated)
//   with its stratified bootstrap interval [lo, hi]:
//     X significantly beats Y        when lo > 1/2
//     Y significantly beats X        when hi < 1/2
//   best   holds when the point significantly beats every other point; does
//          not hold when some other point significantly beats it; otherwise
//          inconclusive. Its k - 1 comparisons are one family (Holm 1979,
//          family-wise error kFamilyAlpha): ranked by bootstrap p-value, the
//          r-th (0-based) is judged by its interval at confidence
//          1 - kFamilyAlpha / (k - 1 - r), and once one is not significant
//          none after it is.
//   worst  the same with the roles swapped.
//   better holds when `point` significantly beats `other`; does not hold when
//          `other` significantly beats `point`; otherwise inconclusive.
//   ratio  from the bootstrap interval [lo, hi] of mean(point) / mean(other)
//          (both resampled independently): holds only when [lo, hi] lies
//          inside [ratio_low, ratio_high]; does not hold when it misses
//          [ratio_low, ratio_high]; otherwise inconclusive.
//   above  from the bootstrap interval [lo, hi] of the mean at the point (at
//          every point when none is given): holds when lo > threshold (at
//          every point); does not hold when hi < threshold (at some point);
//          otherwise inconclusive. With k > 1 points the k tests are one
//          family, judged by Holm's step-down as best's are: ranked by
//          bootstrap p-value of "mean = threshold", the r-th (0-based) by its
//          interval at 1 - kFamilyAlpha / (k - r), none decided after the
//          first that is neither above nor below. One point: its 95% interval
//          (the summary's where given).
// Every verdict needs at least kMinRunsForVerdict runs at each point it
// compares: with fewer, a percentile bootstrap is overconfident (two runs
// each that never overlap give the interval [1, 1]), so the verdict is
// inconclusive whatever the intervals say.
// Censored metrics (episodes_to_*): a run that never reached the threshold
// counts as +inf, which the probability of improvement handles by rank; they
// may not be used with ratio or above.
#ifndef QPOLE_REPORT_FINDINGS_H_
#define QPOLE_REPORT_FINDINGS_H_

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "experiment/stats.h"
#include "report/study_data.h"

namespace qpole {

enum class ClaimKind { kBest, kWorst, kBetter, kRatio, kAbove };

// "best", "worst", "better", "ratio", "above" (as in claims.toml).
std::string ClaimKindName(ClaimKind kind);

// One claim of the seed report (see configs/claims.toml for the fields).
struct Claim {
  std::string id;
  std::string text;
  std::string figure;  // the seed report's figure number; "" beyond it
  std::string study;
  std::string metric;
  bool higher_is_better = true;
  ClaimKind kind = ClaimKind::kBest;
  SettingValues point;  // best/worst/above: the point; better/ratio: the first
  SettingValues other;  // better/ratio: the second point
  // best/worst: the points `point` is compared with (it is one of them or
  // added); empty = every point of the study. Those the study lacks are left
  // out of the comparison, and the verdict's reason names them.
  std::vector<SettingValues> among;
  double ratio = 2.0, ratio_low = 2.0, ratio_high = 2.0;  // ratio
  double threshold = 0.0;                                 // above
  std::string note;
};

// Reads a claims file. Throws Error naming the file, the claim and the key
// for invalid TOML, an unknown key, a missing id/text/study/metric/kind, a
// duplicate id, an unknown kind or `better`, a kind that lacks `point` or
// `other`, `among` on a kind other than best/worst or with fewer than two
// points, or a ratio range that does not hold ratio_low <= ratio <=
// ratio_high with ratio_low > 0.
std::vector<Claim> LoadClaims(const std::filesystem::path& file);

enum class Verdict { kHolds, kDoesNotHold, kInconclusive, kNotMeasured };

// "holds", "does not hold", "inconclusive", "not measured".
std::string VerdictName(Verdict verdict);

// The values of one point: its label and one value per finished run (+inf
// for a censored metric never reached).
struct PointSample {
  std::string label;
  std::vector<double> values;
  // The mean with its interval as the study's summary.json has it, shown
  // instead of a fresh bootstrap so the report quotes one interval per point
  // and metric; nullopt: bootstrapped here.
  std::optional<Estimate> mean = std::nullopt;
};

// One pairwise comparison behind a verdict.
struct Comparison {
  std::string label;     // "α = 0.5 vs α = 0.1"
  Estimate probability;  // P(first beats second) with the interval judged
  double confidence = 0.95;  // that interval's level (Holm-adjusted for best/worst)
  double p_value = 1.0;      // two-sided bootstrap p-value of P = 1/2 (best/worst)
};

// Family-wise error rate of the comparisons behind one best/worst verdict.
inline constexpr double kFamilyAlpha = 0.05;

// Fewer runs than this at a compared point make any verdict inconclusive.
inline constexpr size_t kMinRunsForVerdict = 5;

struct Finding {
  Verdict verdict = Verdict::kNotMeasured;
  // What qpole measured, as short lines of text: per point its mean (or
  // median for censored metrics) with the 95% interval, and for a ratio the
  // ratio of means with its interval.
  std::vector<std::string> measured;
  // The probabilities of improvement the verdict rests on (best, worst,
  // better), one line each in `comparison_lines`.
  std::vector<Comparison> comparisons;
  std::vector<std::string> comparison_lines;
  Estimate ratio;     // kind ratio
  std::string reason;  // one sentence: why this verdict
};

// Verdicts on plain samples (the rules in the file comment). `bootstrap`
// gives the seed and first stream index; each interval uses its own stream
// index from there. REQUIRES: index (and other) < samples.size(), every
// sample non-empty, samples.size() >= 2 for best/worst.
Finding JudgeBest(const std::vector<PointSample>& samples, size_t index,
                  bool higher_is_better, const BootstrapOptions& bootstrap);
Finding JudgeWorst(const std::vector<PointSample>& samples, size_t index,
                   bool higher_is_better, const BootstrapOptions& bootstrap);
Finding JudgeBetter(const PointSample& point, const PointSample& other,
                    bool higher_is_better, const BootstrapOptions& bootstrap);
// REQUIRES: finite values, mean(other) > 0 and so for every resample (all
// other.values > 0).
Finding JudgeRatio(const PointSample& point, const PointSample& other, double ratio_low,
                   double ratio_high, const BootstrapOptions& bootstrap);
// REQUIRES: finite values.
Finding JudgeAbove(const std::vector<PointSample>& samples, double threshold,
                   const BootstrapOptions& bootstrap);

// Judges `claim` on `study` (nullptr: the study was not run, kNotMeasured),
// each point's values read from its runs' summary.json (PointMetricValues).
// Also kNotMeasured, with the reason, when a point is not found, a point has
// no finished run with the metric, or a ratio's denominator is not positive.
// The bootstrap seed is fixed (kFindingsBootstrapSeed); `claim_index`
// separates the streams of different claims.
Finding JudgeClaim(const Claim& claim, size_t claim_index, const StudyData* study,
                   const std::vector<std::string>& point_labels);

// The seed of every findings bootstrap, so verdicts are reproducible.
inline constexpr uint64_t kFindingsBootstrapSeed = 20231215;

// The rules above as HTML-free sentences, for the report.
std::vector<std::string> VerdictRules();

}  // namespace qpole

#endif  // QPOLE_REPORT_FINDINGS_H_
