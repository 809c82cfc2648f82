// A study directory (studies/sweep.h) as the report reads it: its
// study.json, its summary.json (studies/aggregate.h) and each finished
// run's summary.json, with lookups by config value.
#ifndef QPOLE_STUDIES_STUDY_DATA_H_
#define QPOLE_STUDIES_STUDY_DATA_H_

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace qpole {

// A config value as the report compares and prints it: numbers (integer or
// float alike) compare by value, strings and booleans exactly, arrays
// element by element.
struct SettingValue {
  enum class Kind { kNumber, kString, kBool, kArray };
  Kind kind = Kind::kNumber;
  double number = 0;
  std::string string;
  bool boolean = false;
  std::vector<SettingValue> elements;

  bool operator==(const SettingValue& other) const;
  // "0.5", "0.0002", "symmetric", "true", "[24, 24]".
  std::string ToString() const;
  // From a JSON value (number, string, bool, array of them). Throws Error
  // for other kinds.
  static SettingValue FromJson(const nlohmann::ordered_json& value);
};

// Dotted config keys and their values, e.g. "tabular.alpha" -> 0.5.
using SettingValues = std::map<std::string, SettingValue>;

// Every key of a TOML config text (tables flattened to dotted keys; values
// of other types, such as dates, left out). Throws Error "ORIGIN:LINE:COL:
// invalid TOML: ..." (config/toml_doc.h) when the text is not TOML.
SettingValues ParseConfigValues(const std::string& toml_text,
                                const std::string& origin = "config");

struct PointData {
  std::string id;      // "p03"
  size_t index = 0;
  std::string label;   // the sweep's label, e.g. "tabular.alpha=0.5"
  nlohmann::ordered_json axes;  // {key: value}
  SettingValues config;          // the point's resolved config
  std::string curve_file;       // relative to the study directory; "" if none
  std::vector<std::string> run_ids;  // finished runs, in seed order
  // Each finished run's summary.json, parsed, in run_ids order. A run with
  // periodic evaluations (eval.csv) also gets "eval_auc" here: the area under
  // its evaluation curve divided by its length (studies/aggregate.h
  // EvalCurveAuc), a plain metric for figures and claims.
  std::vector<nlohmann::ordered_json> run_summaries;
  // The point's entry of the study's summary.json (metrics with statistics).
  nlohmann::ordered_json summary;
};

struct StudyData {
  std::filesystem::path dir;
  std::string name;
  std::string description;
  nlohmann::ordered_json study;    // study.json
  nlohmann::ordered_json summary;  // summary.json
  std::vector<PointData> points;
  size_t runs_planned = 0;
  size_t runs_finished = 0;

  // The point whose config has every (key, value) of `selector`, or nullopt
  // when none or several do. A key that is no config key is looked up among
  // the point's axes (e.g. "variant", studies/study.h).
  std::optional<size_t> FindPoint(const SettingValues& selector) const;
};

class Study;

// The StudyData of `study` before any run: its name, description, study.json
// (studies/sweep.h StudyJson) and points (id, label, axes and resolved
// config), with no run and an empty summary. What a job checks the claims
// about the study against before it runs anything (CheckClaimsFitStudy).
StudyData PlannedStudyData(const Study& study);

// Whether `dir` is a study directory (holds study.json).
bool IsStudyDirectory(const std::filesystem::path& dir);

// The study directories of `dir`: `dir` itself when it is one, else its
// immediate subdirectories that are, ordered as `order` lists their study
// names and the rest by name. Throws Error when there is none.
std::vector<std::filesystem::path> FindStudyDirectories(
    const std::filesystem::path& dir, const std::vector<std::string>& order = {});

// Reads a study directory. Its summary.json must exist and cover the runs
// finished (run AggregateStudy first). Throws Error naming the file for a
// missing or malformed study.json, summary.json or run summary.
StudyData LoadStudyData(const std::filesystem::path& dir);

// One run's value of `metric` (studies/aggregate.h ReadMetric): nullopt
// when the run's summary lacks it; +inf for a censored metric never reached.
std::optional<double> RunMetricValue(const nlohmann::ordered_json& run_summary,
                                     const std::string& metric);

// The values of `metric` over a point's finished runs that have it, in seed
// order (+inf for a censored metric never reached).
std::vector<double> PointMetricValues(const PointData& point, const std::string& metric);

// The seed index of a run id "p03-s007" (7); nullopt for another form.
std::optional<size_t> RunSeedIndex(const std::string& run_id);

// A point's values of `metric` for the claims: the finished runs with seed
// index < seed_limit, in seed order; a run whose metric is not finite (null
// in its summary.json) counted in `diverged` and not in `values`.
struct PointMetric {
  std::vector<double> values;
  size_t diverged = 0;
};
PointMetric PointMetricSample(const PointData& point, const std::string& metric,
                              size_t seed_limit);

// A number as the report prints it: about four significant digits, no
// exponent for ordinary magnitudes ("1234", "195.3", "12.35", "0.0123"),
// "inf"/"-inf"/"nan" for non-finite values.
std::string FormatShort(double value);

}  // namespace qpole

#endif  // QPOLE_STUDIES_STUDY_DATA_H_
