// Statistics for reporting a study: robust aggregates with stratified
// bootstrap confidence intervals, probability of improvement, and learning
// curve summaries.
//
// Conventions follow Agarwal et al. 2021, "Deep Reinforcement Learning at the
// Edge of the Statistical Precipice" (NeurIPS), and its rliable library:
//   * scores are a runs x tasks matrix; qpole usually has one task (CartPole)
//     but every function takes the general case;
//   * the interquartile mean is scipy.stats.trim_mean(scores, 0.25) over all
//     scores of all tasks;
//   * confidence intervals are percentile intervals of a stratified bootstrap:
//     runs are resampled with replacement, independently within each task.
// One difference from rliable: Aggregate::kMedian is the median of all
// scores, not rliable's aggregate_median (the median of per-task means, which
// with one task is just the mean).
//
// Every random draw comes from MakeStream(seed, Stream::kBootstrap, index), so
// the same inputs and options give the same bits on every platform.
#ifndef QPOLE_STATS_STATS_H_
#define QPOLE_STATS_STATS_H_

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace qpole {

// ---------------------------------------------------------------------------
// Plain aggregates of one sample. Each REQUIRES: !values.empty().

// Arithmetic mean, summed left to right.
double Mean(std::span<const double> values);

// Median; the mean of the two middle values when the size is even.
double Median(std::span<const double> values);

// Interquartile mean: scipy.stats.trim_mean(values, 0.25), i.e. the mean of
// the sorted values after dropping floor(n / 4) from each end. For n < 4
// nothing is dropped.
double InterquartileMean(std::span<const double> values);

// Sample standard deviation (ddof = 1). Returns NaN when values.size() == 1,
// as numpy does.
double StdDev(std::span<const double> values);

// Quantile q in [0, 1] with linear interpolation between order statistics
// (numpy.quantile's default "linear" method: position q * (n - 1)).
double Quantile(std::span<const double> values, double q);

// The aggregates a bootstrap interval can be computed for.
enum class Aggregate { kMean, kMedian, kInterquartileMean, kStdDev };

// "mean", "median", "iqm", "std".
std::string_view AggregateName(Aggregate aggregate);

// Applies `aggregate` to `values`. REQUIRES: !values.empty().
double ComputeAggregate(Aggregate aggregate, std::span<const double> values);

// ---------------------------------------------------------------------------
// Score matrices and bootstrap intervals.

// Scores of one algorithm: runs x tasks. Every task has the same number of
// runs (rliable's layout).
class ScoreMatrix {
 public:
  // A runs x tasks matrix of zeros. REQUIRES: runs >= 1, tasks >= 1.
  ScoreMatrix(size_t runs, size_t tasks);

  // One task; scores[i] is run i. REQUIRES: !scores.empty().
  static ScoreMatrix SingleTask(std::span<const double> scores);

  // rows[run][task]. REQUIRES: at least one row, all rows of one non-zero
  // length.
  static ScoreMatrix FromRows(const std::vector<std::vector<double>>& rows);

  size_t runs() const { return runs_; }
  size_t tasks() const { return tasks_; }
  double at(size_t run, size_t task) const;
  void set(size_t run, size_t task, double value);
  // The runs of one task, contiguous.
  std::span<const double> Task(size_t task) const;
  // All scores, task by task.
  std::span<const double> AllScores() const { return values_; }

 private:
  size_t runs_;
  size_t tasks_;
  std::vector<double> values_;  // task-major: values_[task * runs_ + run]
};

// Resamples of every interval qpole reports (aggregate, findings).
inline constexpr int kDefaultBootstrapResamples = 10000;

// How a bootstrap interval is computed.
struct BootstrapOptions {
  // Number of bootstrap resamples (rliable's `reps`; it defaults to 50000).
  // With 2,000, interval ends moved by 1-5 % of their width between bootstrap
  // seeds, enough to flip a verdict whose interval touches a threshold.
  int resamples = kDefaultBootstrapResamples;
  // Coverage of the two-sided percentile interval, in (0, 1).
  double confidence = 0.95;
  // Seed of the resampling stream: MakeStream(seed, Stream::kBootstrap,
  // stream_index).
  uint64_t seed = 0;
  // Distinguishes independent intervals drawn from one seed (e.g. one index
  // per algorithm and metric in a report).
  uint64_t stream_index = 0;
};

// A point estimate with its confidence interval.
struct Estimate {
  double point = 0.0;  // the statistic of the observed data
  double lower = 0.0;  // lower end of the percentile interval
  double upper = 0.0;  // upper end of the percentile interval
};

// `aggregate` of all scores with a stratified bootstrap percentile interval:
// each of options.resamples resamples draws, for each task in order, runs()
// run indices uniformly with replacement (Pcg64::UniformInt), applies
// `aggregate` to all the resampled scores, and the interval is the
// Quantile((1 - confidence) / 2) and Quantile((1 + confidence) / 2) of the
// resampled statistics.
// REQUIRES: options.resamples >= 1, 0 < options.confidence < 1.
Estimate StratifiedBootstrapCi(const ScoreMatrix& scores, Aggregate aggregate,
                               const BootstrapOptions& options = {});

// Convenience for one task.
Estimate StratifiedBootstrapCi(std::span<const double> scores,
                               Aggregate aggregate,
                               const BootstrapOptions& options = {});

// Probability of improvement P(X > Y) (Agarwal et al. 2021, Eq. in Sec. 4.3):
// for each task the Mann-Whitney U statistic of x over y divided by
// x.runs() * y.runs(), i.e. the fraction of pairs (x_i, y_j) with
// x_i > y_j, ties counting 1/2; then averaged over tasks.
// REQUIRES: x.tasks() == y.tasks().
double ProbabilityOfImprovement(const ScoreMatrix& x, const ScoreMatrix& y);

// ProbabilityOfImprovement with a stratified bootstrap percentile interval:
// each resample draws x's runs (task by task) then y's runs (task by task),
// independently, as rliable's StratifiedIndependentBootstrap does.
// REQUIRES: x.tasks() == y.tasks(); options as for StratifiedBootstrapCi.
Estimate ProbabilityOfImprovementCi(const ScoreMatrix& x, const ScoreMatrix& y,
                                    const BootstrapOptions& options = {});

// The options.resamples bootstrap statistics behind
// ProbabilityOfImprovementCi (the same draws, in draw order), so that one set
// of resamples can give intervals at several confidence levels. Costs
// O(runs + distinct values) per resample (counts of y's draws by rank), with
// the same bits as pairwise counting.
// REQUIRES: as for ProbabilityOfImprovementCi, and no NaN score.
std::vector<double> ProbabilityOfImprovementResamples(const ScoreMatrix& x,
                                                      const ScoreMatrix& y,
                                                      const BootstrapOptions& options = {});

// The percentile interval of bootstrap `statistics` at `confidence`:
// [Quantile((1 - c) / 2), Quantile((1 + c) / 2)], with `point` as given.
// REQUIRES: !statistics.empty(), 0 < confidence < 1.
Estimate PercentileIntervalOf(double point, std::span<const double> statistics,
                              double confidence);

// Two-sided bootstrap p-value of "the statistic equals null_value": twice the
// smaller of the fractions of `statistics` below and above null_value (one
// equal to it counts half to each), at most 1. The percentile interval at
// confidence 1 - a excludes null_value about when this is below a.
// REQUIRES: !statistics.empty().
double BootstrapPValue(std::span<const double> statistics, double null_value);

// Holm's step-down procedure (Holm 1979, "A simple sequentially rejective
// multiple test procedure", Scand. J. Statist. 6: 65-70), which keeps the
// family-wise error rate of m tests at alpha: sort the p-values ascending
// (ties by index); the test of rank r (0-based) is made at level
// alpha / (m - r), and rejects only if every test of lower rank rejected.
struct HolmStep {
  size_t rank = 0;     // 0 = smallest p-value
  double level = 0.0;  // alpha / (m - rank)
};
// One step per p-value, in the order given. REQUIRES: 0 < alpha < 1.
std::vector<HolmStep> HolmLevels(std::span<const double> p_values, double alpha);
// Whether each hypothesis is rejected: p <= its level, and so for every test
// of lower rank. REQUIRES: 0 < alpha < 1.
std::vector<bool> HolmReject(std::span<const double> p_values, double alpha);

// ---------------------------------------------------------------------------
// Learning curves. A curve is one run's sequence of episode returns.

// Rolling statistics over the last `window` episodes: out[i] is the statistic
// of values[max(0, i - window + 1) .. i]. The first window - 1 entries use the
// episodes so far (a shorter window), so out has values.size() entries.
// REQUIRES: window >= 1.
std::vector<double> RollingMean(std::span<const double> values, size_t window);
std::vector<double> RollingMax(std::span<const double> values, size_t window);
std::vector<double> RollingMin(std::span<const double> values, size_t window);

// Area under the learning curve, normalised by its length: the mean return
// over all episodes. REQUIRES: !returns.empty().
double AreaUnderCurve(std::span<const double> returns);

// When a run first reached a threshold; censored when it never did.
struct ThresholdCrossing {
  bool reached = false;
  // 0-based index of the first episode i whose rolling mean reached the
  // threshold. Meaningful only when `reached`.
  size_t episode = 0;
};

// The first episode i >= window - 1 at which the mean of the last `window`
// returns (returns[i - window + 1 .. i]) is >= threshold (CartPole-v0's
// "solved" uses threshold 195, v1's 475, window 100). Only full windows
// count, so a run shorter than `window` never reaches. REQUIRES: window >= 1.
ThresholdCrossing FirstCrossing(std::span<const double> returns,
                                double threshold, size_t window = 100);

// Summary over runs of censored crossing episodes.
struct CrossingSummary {
  size_t runs = 0;              // number of runs summarised
  size_t reached = 0;           // runs that reached the threshold
  double fraction_reached = 0;  // reached / runs
  // Median crossing episode over all runs, unreached runs counting as +inf.
  // When that median is infinite, median_reached is false and median_episode
  // is meaningless: report "not reached".
  bool median_reached = false;
  double median_episode = 0;
};

// REQUIRES: !crossings.empty().
CrossingSummary SummarizeCrossings(std::span<const ThresholdCrossing> crossings);

// Per-episode mean across runs with a pointwise confidence band.
struct CurveBand {
  std::vector<double> mean;
  std::vector<double> lower;
  std::vector<double> upper;
};

// Given R curves of equal length, the per-index mean and a Student-t interval
// mean +- t_{(1 + confidence) / 2, R - 1} * s / sqrt(R), s the sample standard
// deviation across runs at that index. Chosen over a per-point bootstrap
// because it costs O(R * length), and with few runs (R ~ 5-20) it covers
// better than a percentile bootstrap, which is too narrow for small samples.
// With R == 1 there is no spread: lower == upper == mean.
// REQUIRES: !curves.empty(), all curves of the same length,
// 0 < confidence < 1.
CurveBand MeanBand(std::span<const std::vector<double>> curves,
                   double confidence = 0.95);

// `band` with lower and upper clamped to [lo, hi], the range the estimated
// quantity is known to lie in (e.g. a mean of returns that are never
// negative). Intersecting a confidence interval with the parameter's range
// never lowers its coverage: the true value is always inside that range. The
// mean is left as it is. REQUIRES: lo <= hi (either may be infinite).
CurveBand ClampBand(CurveBand band, double lo, double hi);

// Quantile p of the standard normal distribution: Acklam's rational
// approximation (relative error below 1.2e-9), from + - * /, sqrt and qpole's
// Log, so the same bits on every CPU. For estimates (seeds a decision would
// need) and for the z of the Wilson and Newcombe intervals of rate claims
// (hypothesis_tests.h: an interval end moves by less than 1e-9); the other
// verdicts take no normal quantile. REQUIRES: 0 < p < 1.
double NormalQuantile(double p);

// Lan and DeMets (1983, "Discrete sequential boundaries for clinical
// trials", Biometrika 70: 659-663)'s Pocock-type alpha-spending function: the
// error rate spent by information fraction t, alpha * ln(1 + (e - 1) t), 0 at
// t = 0 and alpha at t = 1. REQUIRES: 0 < alpha < 1, 0 <= t <= 1.
double PocockTypeSpending(double alpha, double t);

// Quantile p of Student's t distribution with `dof` degrees of freedom,
// by bisection on the CDF (regularised incomplete beta function); accurate to
// about 1e-12 relative. REQUIRES: 0 < p < 1, dof > 0.
double StudentTQuantile(double p, double dof);

// The CDF of Student's t distribution with `dof` degrees of freedom at t (the
// same function StudentTQuantile inverts). REQUIRES: dof > 0, t not NaN.
double StudentTCdf(double t, double dof);

// The CDF of the Beta(a, b) distribution at x: the regularised incomplete
// beta function I_x(a, b), by the continued fraction StudentTCdf uses (0
// for x <= 0, 1 for x >= 1). REQUIRES: a > 0, b > 0, x not NaN.
double BetaCdf(double x, double a, double b);

// Quantile p of the Beta(a, b) distribution: the x in [0, 1] with
// BetaCdf(x, a, b) = p, by bisection on BetaCdf down to one ulp (0 for p =
// 0, 1 for p = 1). The Clopper-Pearson interval's ends
// (stats/hypothesis_tests.h). REQUIRES: 0 <= p <= 1, a > 0, b > 0.
double BetaQuantile(double p, double a, double b);

}  // namespace qpole

#endif  // QPOLE_STATS_STATS_H_
