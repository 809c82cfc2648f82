#include "studies/aggregate.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <nlohmann/json.hpp>

#include "core/csv.h"
#include "core/error.h"
#include "core/format.h"
#include "core/io.h"
#include "core/random.h"
#include "studies/study.h"

namespace qpole {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr uint64_t kBootstrapPath = 9;  // Stream::kBootstrap

// Shortest round-trip decimal; "" for NaN, "inf"/"-inf" for infinities.
// A JSON number, or null when undefined.
Json JNum(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

RunMetric ReadMetricFrom(const Json& j, const std::string& metric) {
  RunMetric m;
  if (const DerivedMetric* d = FindDerivedMetric(metric)) {
    const RunMetric a = ReadMetricFrom(j, d->minuend);
    const RunMetric b = ReadMetricFrom(j, d->subtrahend);
    m.diverged = a.diverged || b.diverged;
    m.present = a.present && b.present && !m.diverged;
    if (m.present) m.value = a.value - b.value;
    return m;
  }
  for (int t : {195, 475}) {
    const std::string ts = std::to_string(t);
    const bool episodes = metric == "episodes_to_" + ts;
    const bool steps = metric == "env_steps_to_" + ts;
    if (!episodes && !steps) continue;
    auto it = j.find("avg_" + ts);
    if (it == j.end() || !it->is_object() || !it->contains("reached")) return m;
    m.present = true;
    m.reached = it->at("reached").is_boolean() && it->at("reached").get<bool>();
    if (m.reached) {
      // A reached crossing without its field (found by fuzz/csv_fuzz.cc) is
      // malformed, not an uncaught json exception.
      const auto v = it->find(episodes ? "episode" : "env_steps");
      if (v == it->end() || !v->is_number()) {
        throw Error("summary.json: 'avg_" + ts + "' is malformed");
      }
      m.value = v->get<double>() + (episodes ? 1.0 : 0.0);
    }
    return m;
  }
  const std::string path = metric == "eval_mean" ? "eval.mean" : metric;
  const Json* node = &j;
  size_t start = 0;
  while (true) {
    size_t dot = path.find('.', start);
    std::string part = path.substr(start, dot == std::string::npos ? dot : dot - start);
    if (!node->is_object()) return m;
    auto it = node->find(part);
    if (it == node->end()) return m;
    node = &*it;
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (node->is_null()) {  // NaN and infinities are written as null
    m.diverged = true;
    return m;
  }
  if (!node->is_number()) {
    throw Error("summary.json: metric '" + metric + "' is not a number");
  }
  m.present = true;
  m.value = node->get<double>();
  return m;
}

struct Curve {
  std::vector<double> returns;
  std::vector<double> total_steps;
};

// The return and total_steps columns of a run's episodes.csv.
Curve ReadEpisodes(const fs::path& file) {
  auto cols = ReadCsvColumns(ReadFile(file), {"return", "total_steps"},
                             "'" + file.string() + "'", CsvCells::kStrict);
  return Curve{std::move(cols[0]), std::move(cols[1])};
}

Json Interval(const Estimate& e) { return Json::array({JNum(e.lower), JNum(e.upper)}); }

}  // namespace

const std::vector<DerivedMetric>& DerivedMetrics() {
  static const std::vector<DerivedMetric> metrics = {
      {"peak_drop", "best_avg_return", "final_avg_return"},
      {"rise", "final_avg_return", "auc"},
      {"shift_drop", "eval_mean", "eval_shift.mean"}};
  return metrics;
}

const DerivedMetric* FindDerivedMetric(const std::string& metric) {
  for (const DerivedMetric& d : DerivedMetrics()) {
    if (metric == d.name) return &d;
  }
  return nullptr;
}

bool IsCensoredMetric(const std::string& metric) {
  return metric == "episodes_to_195" || metric == "episodes_to_475" ||
         metric == "env_steps_to_195" || metric == "env_steps_to_475";
}

RunMetric ReadMetric(const std::string& summary_json, const std::string& metric) {
  Json j;
  try {
    j = Json::parse(summary_json);
  } catch (const Json::exception& e) {
    throw Error(std::string("summary.json is not valid JSON: ") + e.what());
  }
  return ReadMetricFrom(j, metric);
}

RunMetric ReadSummaryMetric(const Json& summary, const std::string& metric) {
  return ReadMetricFrom(summary, metric);
}

MetricSummary SummarizeMetric(const std::vector<RunMetric>& values, bool censored,
                              const BootstrapOptions& bootstrap) {
  MetricSummary s;
  s.censored = censored;
  std::vector<double> v;
  for (const RunMetric& m : values) {
    if (!m.present) continue;
    ++s.n;
    if (censored && !m.reached) {
      v.push_back(kInf);
    } else {
      ++s.reached;
      v.push_back(m.value);
    }
  }
  if (s.n == 0) return s;
  s.median = Median(v);
  if (censored) {
    s.fraction_reached = static_cast<double>(s.reached) / static_cast<double>(s.n);
    s.median_reached = std::isfinite(s.median);
    return s;
  }
  s.mean = Mean(v);
  s.iqm = InterquartileMean(v);
  s.std = StdDev(v);
  BootstrapOptions b = bootstrap;
  s.mean_ci = StratifiedBootstrapCi(v, Aggregate::kMean, b);
  b.stream_index = bootstrap.stream_index + 1;
  s.iqm_ci = StratifiedBootstrapCi(v, Aggregate::kInterquartileMean, b);
  return s;
}

namespace {

// The study.json of the study directory `dir`, parsed.
Json ReadStudyJson(const fs::path& dir) {
  const fs::path study_file = dir / "study.json";
  std::error_code ec;
  if (!fs::exists(study_file, ec)) {
    throw Error("'" + dir.string() + "' is not a study directory (no study.json); "
                "'qpole sweep STUDY --out DIR' makes one");
  }
  try {
    return Json::parse(ReadFile(study_file));
  } catch (const Json::exception& e) {
    throw Error("'" + study_file.string() + "' is not valid JSON: " + e.what());
  }
}

// Per point, the finished runs (those with a summary.json) in seed order
// (study.json lists its runs seed-major); counts them in result.runs_finished.
std::vector<std::vector<const Json*>> FinishedRuns(const Json& study, const fs::path& dir,
                                                   AggregateResult& result) {
  const size_t points = study.at("points").size();
  std::vector<std::vector<const Json*>> finished(points);
  std::error_code ec;
  for (const Json& r : study.at("runs")) {
    const size_t p = r.at("point").get<size_t>();
    if (p >= points) throw Error("'" + (dir / "study.json").string() + "' is malformed");
    if (fs::exists(dir / "runs" / r.at("id").get<std::string>() / "summary.json", ec)) {
      finished[p].push_back(&r);
      ++result.runs_finished;
    }
  }
  return finished;
}

// What a point's finished runs wrote, read back.
struct PointRuns {
  std::vector<Json> summaries;
  std::vector<Curve> curves;
  Json ids = Json::array(), seeds = Json::array();
  int64_t window = 100;  // the last run's summary.json window
};

PointRuns ReadPointRuns(const std::vector<const Json*>& finished, const fs::path& dir) {
  PointRuns out;
  for (const Json* r : finished) {
    const fs::path run_dir = dir / "runs" / r->at("id").get<std::string>();
    Json j = ReadRunSummary(run_dir);
    out.window = j.value("window", int64_t{100});
    out.summaries.push_back(std::move(j));
    out.curves.push_back(ReadEpisodes(run_dir / "episodes.csv"));
    out.ids.push_back(r->at("id"));
    out.seeds.push_back(r->at("seed"));
  }
  return out;
}

// The mean learning curve of point `pid`'s runs: appends curves/<pid>.csv
// to `curve_files` and returns summary.json's "curve" entry; null where no
// run has an episode.
Json MeanCurve(const PointRuns& runs, const std::string& pid, double confidence,
               const fs::path& dir, std::vector<std::pair<fs::path, std::string>>& curve_files) {
  const std::vector<Curve>& curves = runs.curves;
  if (curves.empty()) return nullptr;
  size_t length = curves[0].returns.size();
  for (const Curve& c : curves) length = std::min(length, c.returns.size());
  if (length == 0) return nullptr;
  std::vector<std::vector<double>> rolling;
  for (const Curve& c : curves) {
    std::vector<double> r(c.returns.begin(), c.returns.begin() + length);
    rolling.push_back(RollingMean(r, static_cast<size_t>(std::max<int64_t>(runs.window, 1))));
  }
  CurveBand band = MeanBand(rolling, confidence);
  std::string ccsv = "episode,mean,lower,upper,env_steps_mean,runs\n";
  for (size_t i = 0; i < length; ++i) {
    double steps = 0;
    for (const Curve& c : curves) steps += c.total_steps[i];
    steps /= static_cast<double>(curves.size());
    ccsv += std::to_string(i + 1) + "," + CsvNumber(band.mean[i]) + "," + CsvNumber(band.lower[i]) +
            "," + CsvNumber(band.upper[i]) + "," + CsvNumber(steps) + "," +
            std::to_string(curves.size()) + "\n";
  }
  curve_files.emplace_back(dir / "curves" / (pid + ".csv"), std::move(ccsv));
  return {{"file", "curves/" + pid + ".csv"},
          {"episodes", length},
          {"window", runs.window},
          {"band", "Student-t " + CsvNumber(confidence * 100) + "% interval of the mean across runs"}};
}

// One metric of one point: its summary.json entry and its summary.csv row.
struct PointMetric {
  Json entry;
  std::string csv_row;   // with its line end
  bool present = false;  // some run's summary.json has the metric
};

PointMetric SummarizePointMetric(const Json& point, const std::vector<std::string>& axis_keys,
                                 const std::string& name, const std::vector<Json>& summaries,
                                 const BootstrapOptions& boot) {
  PointMetric out;
  const bool censored = IsCensoredMetric(name);
  std::vector<RunMetric> values;
  Json per_run = Json::array();
  for (const Json& j : summaries) {
    RunMetric v = ReadMetricFrom(j, name);
    out.present = out.present || v.present;
    values.push_back(v);
    per_run.push_back(v.present && v.reached ? Json(v.value) : Json(nullptr));
  }
  MetricSummary s = SummarizeMetric(values, censored, boot);
  const bool any = s.n > 0;
  Json& e = out.entry;
  e["n"] = s.n;
  std::vector<std::string> row = {point.at("id").get<std::string>(),
                                  point.at("label").get<std::string>()};
  for (const std::string& key : axis_keys) {
    const Json& v = point.at("axes").at(key);
    row.push_back(v.is_string() ? v.get<std::string>() : v.dump());
  }
  row.push_back(name);
  row.push_back(std::to_string(s.n));
  auto num = [&](double v) { return any ? CsvNumber(v) : std::string(); };
  if (censored) {
    e["reached"] = s.reached;
    e["fraction_reached"] = any ? Json(s.fraction_reached) : Json(nullptr);
    e["median"] = any && s.median_reached ? Json(s.median) : Json(nullptr);
    e["median_reached"] = any && s.median_reached;
    e["censoring"] =
        "runs that never reached the threshold count as +inf; the median is null "
        "(not reached) unless more than half of the runs reached it";
    // mean, median, iqm, std, four interval ends, reached, fraction.
    for (const std::string& f : {std::string(), num(s.median), std::string(),
                                 std::string(), std::string(), std::string(),
                                 std::string(), std::string(),
                                 std::to_string(s.reached), num(s.fraction_reached)}) {
      row.push_back(f);
    }
  } else {
    e["mean"] = any ? JNum(s.mean) : Json(nullptr);
    e["median"] = any ? JNum(s.median) : Json(nullptr);
    e["iqm"] = any ? JNum(s.iqm) : Json(nullptr);
    e["std"] = any ? JNum(s.std) : Json(nullptr);
    e["mean_ci"] = any ? Interval(s.mean_ci) : Json(nullptr);
    e["iqm_ci"] = any ? Interval(s.iqm_ci) : Json(nullptr);
    for (double v : {s.mean, s.median, s.iqm, s.std, s.mean_ci.lower, s.mean_ci.upper,
                     s.iqm_ci.lower, s.iqm_ci.upper}) {
      row.push_back(num(v));
    }
    row.push_back("");
    row.push_back("");
  }
  for (size_t i = 0; i < row.size(); ++i) {
    if (i) out.csv_row.push_back(',');
    out.csv_row.append(CsvField(row[i]));
  }
  out.csv_row.push_back('\n');
  e["values"] = per_run;
  return out;
}

// summary.json's whole document.
Json SummaryJson(const Json& study, const AggregateResult& result,
                 const AggregateOptions& options, uint64_t bootstrap_seed,
                 const std::vector<std::string>& metrics, Json points) {
  Json out;
  out["format"] = "qpole-summary/1";
  out["study"] = {{"name", study.at("name")},
                  {"description", study.at("description")},
                  {"file", study.at("file")},
                  {"base", study.at("base")},
                  {"seed", study.at("seed")},
                  {"seeds", study.at("seeds")},
                  {"seed_list", study.at("seed_list")},
                  {"quick", study.at("quick")},
                  {"fingerprint", study.at("fingerprint")},
                  {"settings", study.at("settings")},
                  {"axes", study.at("axes")}};
  out["runs_planned"] = result.runs_planned;
  out["runs_finished"] = result.runs_finished;
  out["bootstrap"] = {{"method", "stratified bootstrap percentile interval"},
                      {"resamples", options.resamples},
                      {"confidence", options.confidence},
                      {"seed", bootstrap_seed}};
  Json jmetrics = Json::array();
  for (const std::string& m : metrics) {
    jmetrics.push_back({{"name", m}, {"censored", IsCensoredMetric(m)}});
  }
  out["metrics"] = jmetrics;
  out["points"] = std::move(points);
  return out;
}

}  // namespace

AggregateResult AggregateStudy(const fs::path& dir, const AggregateOptions& options) {
  const Json study = ReadStudyJson(dir);
  const Json& points = study.at("points");
  const Json& runs = study.at("runs");
  const std::vector<std::string> metrics = study.at("metrics").get<std::vector<std::string>>();
  const uint64_t study_seed = study.at("seed").get<uint64_t>();
  std::vector<std::string> axis_keys;
  for (const Json& a : study.at("axes")) axis_keys.push_back(a.at("key").get<std::string>());

  BootstrapOptions boot;
  boot.resamples = options.resamples;
  boot.confidence = options.confidence;
  const std::array<uint64_t, 1> boot_path = {kBootstrapPath};
  boot.seed = DeriveSeed(study_seed, boot_path);

  AggregateResult result;
  result.points = points.size();
  result.runs_planned = runs.size();
  const std::vector<std::vector<const Json*>> finished = FinishedRuns(study, dir, result);

  std::vector<bool> metric_seen(metrics.size(), false);
  Json out_points = Json::array();
  std::string csv = "point,label";
  for (const std::string& k : axis_keys) csv.append(",").append(CsvField(k));
  csv += ",metric,n,mean,median,iqm,std,mean_ci_low,mean_ci_high,iqm_ci_low,iqm_ci_high,"
         "reached,fraction_reached\n";
  std::vector<std::pair<fs::path, std::string>> curve_files;
  for (size_t p = 0; p < points.size(); ++p) {
    const Json& point = points[p];
    const std::string pid = point.at("id").get<std::string>();
    const PointRuns point_runs = ReadPointRuns(finished[p], dir);
    Json jp;
    jp["id"] = pid;
    jp["index"] = p;
    jp["label"] = point.at("label");
    jp["axes"] = point.at("axes");
    jp["runs_planned"] = runs.size() / std::max<size_t>(points.size(), 1);
    jp["runs_finished"] = finished[p].size();
    jp["runs"] = point_runs.ids;
    jp["seeds"] = point_runs.seeds;
    jp["curve"] = MeanCurve(point_runs, pid, options.confidence, dir, curve_files);
    Json jm = Json::object();
    for (size_t m = 0; m < metrics.size(); ++m) {
      BootstrapOptions b = boot;
      b.stream_index = (p * metrics.size() + m) * 2;
      PointMetric pm = SummarizePointMetric(point, axis_keys, metrics[m], point_runs.summaries, b);
      metric_seen[m] = metric_seen[m] || pm.present;
      csv += pm.csv_row;
      jm[metrics[m]] = std::move(pm.entry);
    }
    jp["metrics"] = jm;
    out_points.push_back(jp);
  }

  const auto& standard = StandardMetrics();
  for (size_t m = 0; m < metrics.size(); ++m) {
    if (!metric_seen[m] && result.runs_finished > 0 &&
        std::find(standard.begin(), standard.end(), metrics[m]) == standard.end()) {
      throw Error("metric '" + metrics[m] + "' (study.metrics) is in no finished run's "
                  "summary.json");
    }
  }

  const Json out = SummaryJson(study, result, options, boot.seed, metrics, std::move(out_points));
  EnsureWritableDirectory(dir / "curves");
  for (const auto& [file, text] : curve_files) WriteFileAtomic(file, text);
  WriteFileAtomic(dir / "summary.csv", csv);
  WriteFileAtomic(dir / "summary.json", out.dump(2) + "\n");
  return result;
}

EvalCurve ReadEvalCurve(const fs::path& file) {
  const std::string text = ReadFile(file);
  const std::string where = "'" + file.string() + "'";
  size_t pos = text.find('\n');
  if (pos == std::string::npos || text.compare(0, pos, "env_steps,episodes,eval_mean,eval_std") != 0) {
    throw Error(where + ": expected the header 'env_steps,episodes,eval_mean,eval_std'");
  }
  EvalCurve c;
  ++pos;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string row = text.substr(pos, end - pos);
    pos = end + 1;
    if (row.empty()) continue;
    const size_t c1 = row.find(','), c2 = c1 == std::string::npos ? c1 : row.find(',', c1 + 1);
    const size_t c3 = c2 == std::string::npos ? c2 : row.find(',', c2 + 1);
    double steps = 0, mean = 0;
    const bool ok =
        c3 != std::string::npos &&
        std::from_chars(row.data(), row.data() + c1, steps).ptr == row.data() + c1 &&
        std::from_chars(row.data() + c2 + 1, row.data() + c3, mean).ptr == row.data() + c3;
    if (!ok) throw Error(where + ": malformed row '" + row + "'");
    c.env_steps.push_back(steps);
    c.mean.push_back(mean);
  }
  return c;
}

EvalGrid CommonEvalGrid(const std::vector<EvalCurve>& runs) {
  EvalGrid g;
  if (runs.empty()) return g;
  size_t n = runs[0].env_steps.size();
  for (const EvalCurve& r : runs) n = std::min(n, r.env_steps.size());
  size_t common = 0;
  while (common < n && std::all_of(runs.begin(), runs.end(), [&](const EvalCurve& r) {
           return r.env_steps[common] == runs[0].env_steps[common];
         })) {
    ++common;
  }
  g.grid.assign(runs[0].env_steps.begin(), runs[0].env_steps.begin() + common);
  for (const EvalCurve& r : runs) g.values.emplace_back(r.mean.begin(), r.mean.begin() + common);
  return g;
}

double EvalCurveAuc(const EvalCurve& curve) {
  if (curve.mean.empty()) return std::numeric_limits<double>::quiet_NaN();
  return Mean(curve.mean);
}

CurveBand IqmBand(const std::vector<std::vector<double>>& curves,
                  const BootstrapOptions& bootstrap) {
  QPOLE_CHECK(!curves.empty());
  const size_t length = curves[0].size();
  CurveBand band;
  std::vector<double> column(curves.size());
  for (size_t i = 0; i < length; ++i) {
    for (size_t r = 0; r < curves.size(); ++r) {
      QPOLE_CHECK_EQ(curves[r].size(), length);
      column[r] = curves[r][i];
    }
    BootstrapOptions b = bootstrap;
    b.stream_index = bootstrap.stream_index + i;
    const Estimate e = StratifiedBootstrapCi(column, Aggregate::kInterquartileMean, b);
    band.mean.push_back(e.point);
    band.lower.push_back(e.lower);
    band.upper.push_back(e.upper);
  }
  return band;
}

Json ReadRunSummary(const fs::path& run_dir) {
  const fs::path file = run_dir / "summary.json";
  Json j;
  try {
    j = Json::parse(ReadFile(file));
  } catch (const Json::exception& e) {
    throw Error("'" + file.string() + "' is not valid JSON: " + e.what());
  }
  std::error_code ec;
  const fs::path eval = run_dir / "eval.csv";
  if (j.is_object() && !j.contains("eval_auc") && fs::exists(eval, ec)) {
    const double auc = EvalCurveAuc(ReadEvalCurve(eval));
    if (std::isfinite(auc)) j["eval_auc"] = auc;
  }
  return j;
}

namespace {

// The JSON in `file`, or nullopt when it is missing or not JSON.
std::optional<nlohmann::ordered_json> ReadJsonFileIfExists(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  try {
    return nlohmann::ordered_json::parse(ReadFile(file));
  } catch (const nlohmann::ordered_json::exception&) {
    return std::nullopt;
  }
}

}  // namespace

bool SummaryIsStale(const fs::path& dir) {
  const std::optional<nlohmann::ordered_json> summary = ReadJsonFileIfExists(dir / "summary.json");
  const std::optional<nlohmann::ordered_json> study = ReadJsonFileIfExists(dir / "study.json");
  if (!summary || !study || !study->contains("runs") || !summary->contains("points")) return true;
  std::set<std::string> finished, summarised;
  std::error_code ec;
  for (const nlohmann::ordered_json& r : study->at("runs")) {
    const std::string id = r.value("id", "");
    if (fs::exists(dir / "runs" / id / "summary.json", ec)) finished.insert(id);
  }
  for (const nlohmann::ordered_json& p : summary->at("points")) {
    if (!p.contains("runs")) return true;
    for (const nlohmann::ordered_json& id : p.at("runs")) summarised.insert(id.get<std::string>());
  }
  return finished != summarised ||
         summary->value("runs_planned", size_t{0}) != study->at("runs").size();
}

}  // namespace qpole
