// The figures of a study in the report: which ones each study gets
// (configs/report.toml), how its points are named, and drawing them from a
// study directory with report/figure.h.
#ifndef QPOLE_REPORT_STUDY_FIGURES_H_
#define QPOLE_REPORT_STUDY_FIGURES_H_

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "studies/study_data.h"
#include "plot/figure.h"

namespace qpole {

enum class FigureKind {
  kCurves,     // mean rolling return per episode with its 95% band, clamped
               // to the possible returns (EpisodeReturnRange)
  kMetric,     // a metric's mean per point with 95% bootstrap error bars
  kTargets,    // DQN target vs Double DQN target (targets.csv) against the
               // fraction of each run's training (its updates in equal bins)
  kQVsReturn,  // greedy Q estimate vs true discounted return per point
  kEvalCurves, // periodic greedy evaluations (eval.csv) against env steps:
               // IQM over seeds with a 95% stratified bootstrap band
};

// One figure of a study (see configs/report.toml for the fields).
struct FigureSpec {
  FigureKind kind = FigureKind::kCurves;
  std::string number;  // the seed report's figure number; "" beyond it
  // The page's name for it (LoadReportConfig): `number` alone when it is the
  // only figure of the config with that number, else `number` and a letter
  // in config order ("3a", "3b", ...); "" when `number` is. A per_point
  // figure's panels add ".1", ".2", ... on the page.
  std::string report_label;
  std::string title;
  std::string x_label;
  std::string y_label;
  std::string metric = "final_avg_return";  // kMetric
  std::string axis;                         // kMetric; "" = the first axis
  bool log_x = false;                       // kMetric
  bool per_point = false;                   // kCurves, kTargets: a panel per point
  bool gap = false;                         // kTargets: the difference, all points
  bool minmax = false;                      // kCurves: rolling max and min too
  std::string x = "episode";                // kCurves: "episode" | "env_steps"
  std::vector<double> thresholds = {195, 475};  // reference lines (returns)
  // kCurves, kEvalCurves, kMetric: only these points, in this order, named
  // by their sweep label (a variant's name); empty = every point.
  std::vector<std::string> only;
};

// How one study is shown.
struct StudySpec {
  std::string name;
  std::string title;  // "" = the study's name
  // Shown under the study's description: what the page's reader must know
  // of how the study departs from what it reproduces ("" = nothing).
  std::string note;
  // Point names: text with {config.key} placeholders ("" = the sweep label).
  std::string label;
  // config key -> (value as SettingValue::ToString -> name).
  std::map<std::string, std::map<std::string, std::string>> names;
  std::vector<FigureSpec> figures;
};

struct ReportConfig {
  std::vector<StudySpec> studies;  // report order
  // The spec of study `name`, or nullptr.
  const StudySpec* Find(const std::string& name) const;
};

// Reads configs/report.toml. Throws Error naming the file, the study and the
// key for invalid TOML, unknown keys, a missing name, a duplicate study, an
// unknown figure kind or x, a censored metric in a metric figure, or `only`
// that is not a list of strings. Sets each figure's report_label.
ReportConfig LoadReportConfig(const std::filesystem::path& file);

// The spec of a study report.toml does not list: its learning curves.
StudySpec DefaultStudySpec(const std::string& name);

// The name of each point of `study` under spec.label (the sweep's labels
// when the template is empty, names a key no point has, or gives two points
// the same name).
std::vector<std::string> PointLabels(const StudySpec& spec, const StudyData& study);

struct DrawnFigure {
  const FigureSpec* spec = nullptr;
  std::string title;     // the drawn title (per_point panels add the point)
  std::string basename;  // files dir/basename.{csv,gp,png,svg}
  std::filesystem::path png;
  bool drawn = false;    // false: nothing to draw, see `note`
  std::string note;      // e.g. "no run has targets.csv"
  bool panel = false;    // one of several per_point panels
};

// Draws every figure of `spec` for `study` into `dir` (study/figures/ in the
// report), basenames "<nn>-<kind>[-<point>]". A figure with no data (e.g.
// no targets.csv) is returned undrawn with a note. Throws Error when a file
// cannot be read or written, or gnuplot fails.
std::vector<DrawnFigure> DrawStudyFigures(const StudyData& study, const StudySpec& spec,
                                          const std::vector<std::string>& labels,
                                          const std::filesystem::path& dir,
                                          const FigureOptions& options = {});

// The x label of a targets figure that report.toml gives none.
inline constexpr const char* kTargetsXLabel =
    "fraction of training (update / the run's number of updates)";

// A closed range of values; either end may be infinite.
struct ValueRange {
  double lo = 0;
  double hi = 0;
};

// The range an episode's return can take under a point's resolved config,
// so also the range of any mean of returns: with Gymnasium's reward (+1 per
// step) [0, env.max_episode_steps], [0, inf) without a time limit
// (max_episode_steps = 0 or absent); with env.sutton_barto_reward (0 per
// step, -1 at termination) [-1, 0]. This is episodes.csv's return, the one
// every curve shows: the tabular penalty (-300 for an early failure) changes
// only the reward the agent learns from (its shaped_return column).
ValueRange EpisodeReturnRange(const SettingValues& config);

// Sentences for a study's section on the statistics its runs leave without
// meaning, as quick mode's do (`qpole reproduce --quick`: 60-episode DQN
// runs, 2 seeds): runs with fewer episodes than their summary window
// (summary.json's "window", output.window) make the final window average
// the mean of all their episodes, the AUC's number, and the thresholds
// unreachable (only full windows count, stats.h FirstCrossing); fewer than 4
// seeds at a point make the IQM the mean (it trims floor(n / 4) from each
// end). Empty when neither applies.
std::vector<std::string> StatisticCaveats(const StudyData& study);

// The seed of the bootstrap intervals that figures compute themselves (for
// metrics that summary.json does not summarise).
inline constexpr uint64_t kFigureBootstrapSeed = 20231216;

}  // namespace qpole

#endif  // QPOLE_REPORT_STUDY_FIGURES_H_
