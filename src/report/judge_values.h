// `qpole judge`: the verdict rules of verdicts/findings.h applied to runs that
// qpole did not make, e.g. per-seed results of Stable-Baselines3 or CleanRL,
// given as a values file (CSV, long format, one row per run):
//
//   point,seed,final_return,episodes_to_195
//   ppo,0,500,61
//   ppo,1,487.5,74
//   dqn,0,212,inf
//   ...
//
// `point` names the configuration (any text without a comma), `seed` is an
// integer, and every other column is a metric, which claims name by its
// header. Cells are trimmed of spaces and tabs; empty lines are skipped. A
// cell is a finite number, or
//   inf        in a censored metric (studies/aggregate.h
//              IsCensoredMetric: episodes_to_195, env_steps_to_475, ...):
//              the run never reached the threshold;
//   diverged   in any other metric: the run's value is not finite, which a
//              rank claim (best, worst, better) counts as the worst run and
//              a mean claim (ratio, above) refuses, as for a study's run
//              whose summary.json holds null.
// Anything else (nan, inf in a plain metric, an empty cell) is refused.
//
// The values become the StudyData that `qpole report` would load from a
// study directory whose runs carry them: one point per `point` (in order of
// first appearance, its axis "variant" = the name, so that claims select it
// by { variant = "NAME" }), its runs sorted by seed, run k of a point the
// seed index k. The claims are then judged by the same JudgeClaimSequential,
// so a verdict, its reason and its comparisons are the bytes the report
// would give. One difference: a values file has no summary.json (no
// PointData::summary "metrics"), so every interval is computed by the
// findings with kFindingsBootstrapSeed, where the report quotes a point's
// mean interval from its study's summary.json (bootstrapped from the study's
// seed) whenever that summarises the same runs. The `measured` lines' mean
// intervals, and a one-point `above` claim's interval at fixed seeds (which
// findings.cc takes from there), may then differ by resampling noise.
#ifndef QPOLE_REPORT_JUDGE_VALUES_H_
#define QPOLE_REPORT_JUDGE_VALUES_H_

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/study_data.h"
#include "verdicts/claims.h"
#include "verdicts/findings.h"
#include "verdicts/sequential.h"

namespace qpole {

// The study a values text describes (see the file comment): study.json's
// fields name (`name`), metrics (the metric columns, in header order), seeds
// (the fewest runs of a point) and points; each point's run summaries hold
// its metrics. Messages start with `what` (e.g. "'runs.csv'"). Throws Error
// for: no header row, or no row after it; a missing `point` or `seed`
// column (naming the columns present); no metric column; an empty or
// repeated column name; a row with another number of cells than the header;
// an empty point name; a seed that is not an integer; a (point, seed) given
// twice; a cell that is not a value (naming row, line, column and the cell);
// a non-whole episodes_to_* value; columns that overlap as summary.json
// fields ('eval' and 'eval.std', or 'eval_mean' and 'eval.mean').
StudyData StudyDataFromValues(std::string_view text, const std::string& what,
                              const std::string& name);

// What `qpole judge` is asked (the CLI fills it; Python could too); the
// judge job (jobs/judge_job.h) runs it.
struct JudgeRequest {
  std::filesystem::path values;  // VALUES.csv
  std::filesystem::path claims;  // CLAIMS.toml (claims.toml's format; `study` optional)
  // Judge at the planned looks of DecidePlan(seeds, max_seeds) on the first
  // seeds of each point, stopping at the first decided look, as `qpole sweep
  // --decide` would have with these runs; false: once, on every row.
  bool decide = false;
  std::optional<size_t> seeds;      // --decide's first look; default 10
  std::optional<size_t> max_seeds;  // --decide's cap; default kDefaultMaxSeeds
  // Where the judge job writes findings.json and report.html; empty: nowhere.
  std::filesystem::path out;
};

// The judged claims.
struct JudgeOutcome {
  StudyData study;            // StudyDataFromValues of the values file
  std::vector<Claim> claims;  // in claims file order; `study` filled in
  std::vector<Finding> findings;  // findings[i] judges claims[i]
  LookPlan plan;              // DecidePlan, or FixedSeedPlan(seeds per point)
  bool decided_by_data = false;
  std::filesystem::path values, claims_file;
};

// Reads the request's files, checks everything, then judges every claim
// (JudgeClaimSequential). A claim without `study` gets the values file's
// stem ("runs" for runs.csv). Throws Error (before judging) as
// StudyDataFromValues and LoadClaims do, and naming the claim for: a metric
// that is no column (naming the columns), a selector (point, other, among)
// that is no point of the values (naming the points); a compared point with
// fewer runs than kMinRunsForVerdict or, with decide, than the first look's
// seeds; --seeds or --max-seeds without decide; a plan DecidePlan refuses.
JudgeOutcome JudgeValues(const JudgeRequest& request);

// findings.json's content (report/study_report.h): format, bootstrap (its
// seed), rules (VerdictRules), seeds (the plan), values (the files, the
// metrics, and per point its name, runs and seeds) and per claim FindingJson.
// Deterministic.
nlohmann::ordered_json JudgeFindingsJson(const JudgeOutcome& outcome);

// A self-contained HTML page: the findings table of report.html
// (FindingsTableRowsHtml), the verdict rules and the points with their runs.
// Deterministic (no timings).
std::string JudgeReportHtml(const JudgeOutcome& outcome);

// Writes dir/findings.json and dir/report.html (each atomically), creating
// dir. Throws Error naming the directory when it cannot be made.
void WriteJudgeReport(const JudgeOutcome& outcome, const std::filesystem::path& dir);

}  // namespace qpole

#endif  // QPOLE_REPORT_JUDGE_VALUES_H_
