// configs/report.toml as the report reads it: which figures each study
// gets, each figure's fields, and its name on the page (report_label).
#ifndef QPOLE_REPORT_REPORT_CONFIG_H_
#define QPOLE_REPORT_REPORT_CONFIG_H_

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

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

// The x label of a targets figure that report.toml gives none.
inline constexpr const char* kTargetsXLabel =
    "fraction of training (update / the run's number of updates)";

}  // namespace qpole

#endif  // QPOLE_REPORT_REPORT_CONFIG_H_
