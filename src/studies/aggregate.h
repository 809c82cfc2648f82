// Summaries of a study directory (studies/sweep.h) over whatever runs have
// finished: per point and metric, robust aggregates with stratified bootstrap
// intervals (stats/stats.h), censored summaries of the time to reach a
// threshold, and a mean learning curve with a band across seeds.
//
// Files written into the study directory (each atomically):
//   curves/<point>.csv  episode (1-based), mean, lower, upper (MeanBand, 95%)
//                       of the runs' rolling mean return over `window`
//                       episodes, env_steps_mean (mean total env steps after
//                       that episode) and runs; the curves are cut to the
//                       shortest finished run of the point
//   summary.csv         one row per (point, metric): point, label, one column
//                       per axis (its value as JSON, strings unquoted), metric, n, mean,
//                       median, iqm, std, mean_ci_low, mean_ci_high,
//                       iqm_ci_low, iqm_ci_high, reached, fraction_reached
//   summary.json        study (name, description, file, base, seed, seeds,
//                       quick, fingerprint, axes), bootstrap settings, metric
//                       list, and per point: id, index, label, axes, runs
//                       planned and finished, their ids and seeds, the curve
//                       file, and per metric the statistics below with the
//                       per-run values (in seed order; null = not reached)
// Numbers are shortest round-trip decimals; undefined values (std of one run,
// statistics of no run) are null in JSON and empty in CSV. The output depends
// only on the finished runs' files, never on how or when they were produced.
//
// Metrics (studies/study.h StandardMetrics), read from each run's
// summary.json: final_avg_return, best_avg_return, auc, eval_mean (eval.mean);
// censored: episodes_to_195 / episodes_to_475 (avg_T.episode + 1: episodes
// trained when the 100-episode average first reached T) and
// env_steps_to_195 / env_steps_to_475 (avg_T.env_steps). Any other metric
// name is a field of summary.json, dotted for nested fields ("eval.std").
//
// Plain metrics: n, mean, median, IQM, std (ddof 1), and 95% stratified
// bootstrap percentile intervals of the mean and of the IQM. Censored
// metrics: n, reached, fraction_reached and the median with unreached runs
// counted as +inf (null / "inf" unless more than half reached); mean, IQM
// and their intervals are omitted, since they are undefined with censoring.
//
// Bootstrap: BootstrapOptions{resamples, confidence, seed = DeriveSeed(
// study_seed, {9}) (a one-element path, so never a run seed), stream_index =
// (point * metrics + metric) * 2 + {0: mean, 1: IQM}}.
#ifndef QPOLE_STUDIES_AGGREGATE_H_
#define QPOLE_STUDIES_AGGREGATE_H_

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "stats/stats.h"

namespace qpole {

// Whether `metric` is a time to reach a threshold, censored when never reached.
bool IsCensoredMetric(const std::string& metric);

// A metric no summary stores, read from a run's summary as the difference
// of two of its fields, so that a claim or a study's metrics can name it:
//   peak_drop = best_avg_return - final_avg_return: how far a run fell from
//               its best 100-episode average by the end (0: it ended at its
//               best); a measure of stability
//   rise      = final_avg_return - auc: how far its last average stands above
//               the mean of its learning curve (> 0: rewards rose over
//               training)
//   shift_drop = eval_mean - eval_shift.mean: how much the kept network's
//               greedy return falls on the shifted env (eval.shift_*) from
//               the one it was trained on (0: no loss; lower generalises
//               better); only in runs with eval.shift_episodes > 0
struct DerivedMetric {
  const char* name;
  const char* minuend;
  const char* subtrahend;
};
const std::vector<DerivedMetric>& DerivedMetrics();
// The derived metric named `metric`, or nullptr.
const DerivedMetric* FindDerivedMetric(const std::string& metric);

// One run's value of a metric.
struct RunMetric {
  bool present = false;  // false: the run's summary has no such field
  bool reached = true;   // censored metrics: false when never reached
  double value = 0.0;    // meaningful when present && reached
  // The field is there but null: the value was NaN or infinite (the run
  // diverged), which summary.json writes as null. present is then false.
  bool diverged = false;
};

// Reads `metric` from the text of a run's summary.json. Throws Error when the
// text is not JSON or the field is not a number.
RunMetric ReadMetric(const std::string& summary_json, const std::string& metric);
// The same from a parsed summary (ReadRunSummary). Throws Error when the
// field is not a number.
RunMetric ReadSummaryMetric(const nlohmann::ordered_json& summary, const std::string& metric);

// Statistics of one metric at one point.
struct MetricSummary {
  size_t n = 0;          // runs with a value
  bool censored = false;
  // Plain metrics (n >= 1; std needs n >= 2, else NaN).
  double mean = 0, median = 0, iqm = 0, std = 0;
  Estimate mean_ci, iqm_ci;
  // Censored metrics.
  size_t reached = 0;
  double fraction_reached = 0;
  bool median_reached = false;  // false: the median is +inf (not reached)
};

// Summarises the values of runs that have the metric (`present`). For plain
// metrics `bootstrap` is used for mean_ci with its stream_index and for
// iqm_ci with stream_index + 1. With no present value, n == 0 and the rest
// is meaningless.
MetricSummary SummarizeMetric(const std::vector<RunMetric>& values, bool censored,
                              const BootstrapOptions& bootstrap);

struct AggregateOptions {
  int resamples = kDefaultBootstrapResamples;  // bootstrap resamples per interval
  double confidence = 0.95; // interval coverage (bootstrap and curve band)
};

struct AggregateResult {
  size_t points = 0;
  size_t runs_planned = 0;   // runs listed in study.json
  size_t runs_finished = 0;  // of those, with a summary.json
};

// Summarises the study directory `dir` (which must hold study.json) into the
// files above. Throws Error when `dir` is not a study directory, a finished
// run's files cannot be read, or a non-standard metric is missing from every
// finished run.
AggregateResult AggregateStudy(const std::filesystem::path& dir,
                               const AggregateOptions& options = {});

// Whether `dir`'s summary.json is missing or covers other runs than those
// finished now (or another number planned), so that AggregateStudy must run
// before anything reads the summary.
bool SummaryIsStale(const std::filesystem::path& dir);

// ---------------------------------------------------------------------------
// Learning curves from periodic greedy evaluations (dqn.eval_every).

// One run's periodic evaluations (its eval.csv: env_steps, episodes,
// eval_mean, eval_std), in file order.
struct EvalCurve {
  std::vector<double> env_steps;  // env steps trained when evaluated
  std::vector<double> mean;       // mean greedy return of that evaluation
};

// Reads `file` (an eval.csv). Throws Error naming the file when it cannot be
// read, lacks a column or holds a non-number.
EvalCurve ReadEvalCurve(const std::filesystem::path& file);

// Curves of several runs on their common env-step grid: the longest prefix
// of evaluations taken at the same env steps in every run (runs of one
// config evaluate at every multiple of eval_every, so only the last ones past
// the step budget can differ). grid[i] is an env-step count; values[r][i] run
// r's evaluation there.
struct EvalGrid {
  std::vector<double> grid;
  std::vector<std::vector<double>> values;  // runs x grid
};
EvalGrid CommonEvalGrid(const std::vector<EvalCurve>& runs);

// Area under an evaluation curve divided by its length: the mean of its
// evaluations (they are equally spaced in env steps). NaN for no evaluation.
double EvalCurveAuc(const EvalCurve& curve);

// A run's summary.json, parsed, with the derived metric "eval_auc"
// (EvalCurveAuc of its eval.csv) added where the run has an eval.csv and
// the summary no such field: the metric the ablation's claims compare, which
// studies and tunings can then summarise and rank by like any other. Throws
// Error naming the file when summary.json is not valid JSON.
nlohmann::ordered_json ReadRunSummary(const std::filesystem::path& run_dir);

// Per grid index, the interquartile mean across runs with a stratified
// bootstrap percentile interval (stats/stats.h, Agarwal et al. 2021),
// index i drawn from stream bootstrap.stream_index + i. Returned in
// CurveBand's fields (mean = the IQM). REQUIRES: !curves.empty(), all curves
// of one length.
CurveBand IqmBand(const std::vector<std::vector<double>>& curves,
                  const BootstrapOptions& bootstrap);

}  // namespace qpole

#endif  // QPOLE_STUDIES_AGGREGATE_H_
