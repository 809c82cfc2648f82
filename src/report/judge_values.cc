#include "report/judge_values.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <utility>

#include "core/csv.h"
#include "core/error.h"
#include "core/io.h"
#include "studies/aggregate.h"
#include "studies/study.h"
#include "verdicts/decide_plan.h"
#include "report/findings_html.h"
#include "report/study_report.h"
#include "stats/stats.h"

namespace qpole {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {


std::string JoinQuoted(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "'" : ", '") + n + "'";
  return s;
}

// "row 3 (line 4)": the data row (from 1) and the line of the file.
std::string RowName(size_t row, size_t line) {
  return "row " + std::to_string(row) + " (line " + std::to_string(line) + ")";
}

// One cell of a metric column.
struct Cell {
  enum class Kind { kValue, kNotReached, kDiverged } kind = Kind::kValue;
  double value = 0;
};

Cell ParseCell(const std::string& cell, const std::string& metric, bool censored,
               const std::string& where) {
  if (cell == "diverged") {
    if (censored) {
      throw Error(where + ": 'diverged' in the censored metric '" + metric +
                  "'; allowed: a number, or inf for a run that never reached the threshold");
    }
    return {Cell::Kind::kDiverged, 0};
  }
  if (cell == "inf" && censored) return {Cell::Kind::kNotReached, 0};
  double v = 0;
  const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  const bool number = !cell.empty() && r.ec == std::errc() && r.ptr == cell.data() + cell.size();
  if (!number || !std::isfinite(v)) {
    const std::string what = cell.empty()          ? "is empty"
                             : number              ? "'" + cell + "' is not finite"
                                                   : "'" + cell + "' is not a number";
    throw Error(where + ", column '" + metric + "': " + what + "; allowed: a finite number" +
                (censored ? ", or inf for a run that never reached the threshold"
                          : ", or diverged for a run whose metric is not finite (a rank "
                            "claim counts it as the worst run, a ratio or above claim "
                            "refuses it)"));
  }
  if (censored && metric.rfind("episodes_to_", 0) == 0 && v != std::floor(v)) {
    throw Error(where + ", column '" + metric + "': '" + cell +
                "' is not a whole number of episodes; allowed: an integer, or inf");
  }
  return {Cell::Kind::kValue, v};
}

// Stores `cell` where ReadSummaryMetric (studies/aggregate.h) reads
// `metric` in a run's summary.json.
void StoreMetric(Json& summary, const std::string& metric, const Cell& cell) {
  for (const char* t : {"195", "475"}) {
    const std::string ts = t;
    const bool episodes = metric == "episodes_to_" + ts;
    if (!episodes && metric != "env_steps_to_" + ts) continue;
    Json& crossing = summary["avg_" + ts];
    if (!crossing.is_object()) crossing = Json::object();
    crossing["reached"] = cell.kind == Cell::Kind::kValue;
    if (cell.kind == Cell::Kind::kValue) {
      // summary.json holds the 0-based episode; the metric counts episodes.
      crossing[episodes ? "episode" : "env_steps"] = episodes ? cell.value - 1 : cell.value;
    }
    return;
  }
  const std::string path = metric == "eval_mean" ? "eval.mean" : metric;
  Json* node = &summary;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    const std::string part = path.substr(start, dot == std::string::npos ? dot : dot - start);
    if (!node->is_object()) *node = Json::object();
    node = &(*node)[part];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  *node = cell.kind == Cell::Kind::kDiverged ? Json(nullptr) : Json(cell.value);
}

// Whether ReadSummaryMetric gives back what StoreMetric stored.
bool ReadsBack(const Json& summary, const std::string& metric, const Cell& cell) {
  RunMetric m;
  try {
    m = ReadSummaryMetric(summary, metric);
  } catch (const Error&) {
    return false;
  }
  switch (cell.kind) {
    case Cell::Kind::kDiverged: return m.diverged;
    case Cell::Kind::kNotReached: return m.present && !m.reached;
    case Cell::Kind::kValue: return m.present && m.reached && m.value == cell.value;
  }
  return false;
}

struct Row {
  int64_t seed = 0;
  size_t row = 0, line = 0;
  std::vector<Cell> cells;  // per metric column
};

// The selectors a claim compares, and whether it compares every point.
std::vector<const SettingValues*> Selectors(const Claim& c, bool& all_points) {
  std::vector<const SettingValues*> out;
  if (!c.point.empty()) out.push_back(&c.point);
  if (!c.other.empty()) out.push_back(&c.other);
  for (const SettingValues& s : c.among) out.push_back(&s);
  all_points = ((c.kind == ClaimKind::kBest || c.kind == ClaimKind::kWorst) && c.among.empty()) ||
               (c.kind == ClaimKind::kAbove && c.point.empty());
  return out;
}

std::string DescribeSelector(const SettingValues& sel) {
  std::string s;
  for (const auto& [k, v] : sel) {
    s += (s.empty() ? "" : ", ") + k + " = " +
         (v.kind == SettingValue::Kind::kString ? "\"" + v.string + "\"" : v.ToString());
  }
  return "{ " + s + " }";
}

// A values file's columns: point, seed and the metrics, in header order.
struct ValuesColumns {
  size_t point = 0, seed = 0;
  std::vector<size_t> metric_cols;
  std::vector<std::string> metrics;
};

// Reads and checks the header (names unique and non-empty, point and seed
// present, at least one metric).
ValuesColumns ReadValuesHeader(const std::vector<std::string>& header, const std::string& what) {
  std::set<std::string> seen;
  for (const std::string& h : header) {
    if (h.empty()) {
      throw Error(what + ": the header has an empty column name (columns: " + JoinQuoted(header) +
                  "); allowed: point,seed,<metric>[,<metric>...]");
    }
    if (!seen.insert(h).second) {
      throw Error(what + ": the header names column '" + h + "' twice (columns: " +
                  JoinQuoted(header) + ")");
    }
  }
  auto column = [&](const std::string& key) {
    auto it = std::find(header.begin(), header.end(), key);
    if (it == header.end()) {
      throw Error(what + ": no '" + key + "' column (columns: " + JoinQuoted(header) +
                  "); the header must be point,seed,<metric>[,<metric>...]");
    }
    return static_cast<size_t>(it - header.begin());
  };
  ValuesColumns c;
  c.point = column("point");
  c.seed = column("seed");
  for (size_t i = 0; i < header.size(); ++i) {
    if (i == c.point || i == c.seed) continue;
    c.metric_cols.push_back(i);
    c.metrics.push_back(header[i]);
  }
  if (c.metrics.empty()) {
    throw Error(what + ": no metric column (columns: " + JoinQuoted(header) +
                "); the header must be point,seed,<metric>[,<metric>...]");
  }
  return c;
}

// Each row, checked, into `rows` by point (`names`: points in order of
// first appearance); a point's seed given twice is an error.
void ReadValuesRows(const CsvTable& table, const ValuesColumns& c, const std::string& what,
                    std::vector<std::string>& names, std::map<std::string, std::vector<Row>>& rows) {
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const CsvTable::Row& in = table.rows[r];
    const std::string where = what + ": " + RowName(r + 1, in.line);
    if (in.cells.size() != table.header.size()) {
      throw Error(where + " has " + std::to_string(in.cells.size()) + " cell(s); the header has " +
                  std::to_string(table.header.size()) + " (" + JoinQuoted(table.header) + ")");
    }
    const std::string& point = in.cells[c.point];
    if (point.empty()) throw Error(where + ", column 'point': empty; allowed: a point's name");
    Row row;
    row.row = r + 1;
    row.line = in.line;
    const std::string& seed = in.cells[c.seed];
    const auto sr = std::from_chars(seed.data(), seed.data() + seed.size(), row.seed);
    if (seed.empty() || sr.ec != std::errc() || sr.ptr != seed.data() + seed.size()) {
      throw Error(where + ", column 'seed': '" + seed + "' is not an integer; allowed: the "
                  "run's seed, an integer");
    }
    for (size_t m = 0; m < c.metrics.size(); ++m) {
      row.cells.push_back(ParseCell(in.cells[c.metric_cols[m]], c.metrics[m],
                                    IsCensoredMetric(c.metrics[m]), where));
    }
    auto [it, added] = rows.try_emplace(point);
    if (added) names.push_back(point);
    for (const Row& other : it->second) {
      if (other.seed == row.seed) {
        throw Error(where + ": point '" + point + "' seed " + seed + " is given twice (also " +
                    RowName(other.row, other.line) + "); allowed: one row per run");
      }
    }
    it->second.push_back(std::move(row));
  }
}

}  // namespace

StudyData StudyDataFromValues(std::string_view text, const std::string& what,
                              const std::string& name) {
  const CsvTable table = ReadCsvTable(text, what);
  const std::vector<std::string>& header = table.header;
  const ValuesColumns columns = ReadValuesHeader(header, what);
  const std::vector<std::string>& metrics = columns.metrics;
  if (table.rows.empty()) {
    throw Error(what + ": no run (no row after the header " + JoinQuoted(header) + ")");
  }
  // Rows per point, points in order of first appearance.
  std::vector<std::string> names;
  std::map<std::string, std::vector<Row>> rows;
  ReadValuesRows(table, columns, what, names, rows);

  StudyData d;
  d.name = name;
  d.description = "runs read from " + what;
  Json study_points = Json::array();
  for (size_t p = 0; p < names.size(); ++p) {
    std::vector<Row>& runs = rows.at(names[p]);
    std::sort(runs.begin(), runs.end(),
              [](const Row& a, const Row& b) { return a.seed < b.seed; });
    PointData point;
    char id[32];
    std::snprintf(id, sizeof id, "p%02zu", p);
    point.id = id;
    point.index = p;
    point.label = names[p];
    point.axes = Json::object({{kVariantAxis, names[p]}});
    Json ids = Json::array(), seeds = Json::array();
    for (size_t k = 0; k < runs.size(); ++k) {
      char run_id[48];
      std::snprintf(run_id, sizeof run_id, "%s-s%03zu", id, k);
      Json summary = Json::object();
      for (size_t m = 0; m < metrics.size(); ++m) StoreMetric(summary, metrics[m], runs[k].cells[m]);
      for (size_t m = 0; m < metrics.size(); ++m) {
        if (!ReadsBack(summary, metrics[m], runs[k].cells[m])) {
          throw Error(what + ": column '" + metrics[m] + "' overlaps another metric column as a "
                      "field of a run's summary.json (as 'eval' and 'eval.std', or 'eval_mean' "
                      "and 'eval.mean' do; columns: " + JoinQuoted(header) + "); rename one");
        }
      }
      point.run_ids.push_back(run_id);
      point.run_summaries.push_back(std::move(summary));
      ids.push_back(run_id);
      seeds.push_back(runs[k].seed);
    }
    // No "metrics": a values file has no summary.json, so every interval is
    // bootstrapped by the findings (verdicts/findings.h PointSample::mean).
    point.summary = {{"id", point.id},       {"index", p},
                     {"label", point.label}, {"axes", point.axes},
                     {"runs_finished", runs.size()}, {"runs", ids},
                     {"seeds", seeds}};
    study_points.push_back({{"id", point.id}, {"label", point.label}, {"axes", point.axes}});
    d.runs_finished += runs.size();
    d.points.push_back(std::move(point));
  }
  d.runs_planned = d.runs_finished;
  size_t fewest = d.points.empty() ? 0 : SIZE_MAX;
  for (const PointData& p : d.points) fewest = std::min(fewest, p.run_ids.size());
  d.study = {{"name", name},       {"description", d.description},
             {"metrics", metrics}, {"seeds", fewest}, {"points", study_points}};
  d.summary = {{"runs_planned", d.runs_planned}, {"runs_finished", d.runs_finished}};
  return d;
}

JudgeOutcome JudgeValues(const JudgeRequest& request) {
  JudgeOutcome out;
  out.values = request.values;
  out.claims_file = request.claims;
  if (!request.decide && (request.seeds || request.max_seeds)) {
    throw Error(std::string(request.seeds ? "--seeds" : "--max-seeds") +
                " is given without --decide; without it every run is judged at once");
  }
  std::optional<LookPlan> decide_plan;
  if (request.decide) {
    decide_plan = DecidePlan(request.seeds.value_or(kDefaultFirstSeeds),
                             request.max_seeds.value_or(kDefaultMaxSeeds));
  }
  const std::string what = "'" + request.values.string() + "'";
  out.study = StudyDataFromValues(ReadFile(request.values), what, request.values.stem().string());
  StudyData& d = out.study;
  d.study["values"] = request.values.string();
  out.claims = LoadClaims(request.claims, ClaimsFileOptions{.require_study = false});
  const std::string claims_what = "'" + request.claims.string() + "'";

  const std::vector<std::string> metrics = d.study.at("metrics").get<std::vector<std::string>>();
  std::vector<std::string> point_names;
  for (const PointData& p : d.points) point_names.push_back(p.label);
  const size_t first = decide_plan ? decide_plan->seeds.front() : kMinRunsForVerdict;
  std::vector<bool> compared(d.points.size(), false);
  for (Claim& c : out.claims) {
    if (c.study.empty()) c.study = d.name;
    const std::string where = claims_what + ", claim '" + c.id + "'";
    if (std::find(metrics.begin(), metrics.end(), c.metric) == metrics.end()) {
      std::vector<std::string> columns = {"point", "seed"};
      columns.insert(columns.end(), metrics.begin(), metrics.end());
      throw Error(where + ": metric '" + c.metric + "' is no column of " + what +
                  " (columns: " + JoinQuoted(columns) + ")");
    }
    bool all_points = false;
    std::vector<size_t> points;
    for (const SettingValues* sel : Selectors(c, all_points)) {
      const std::optional<size_t> p = d.FindPoint(*sel);
      if (!p) {
        throw Error(where + ": no point of " + what + " is " + DescribeSelector(*sel) +
                    " (points: " + JoinQuoted(point_names) + "); name a point as { " +
                    kVariantAxis + " = \"NAME\" }, NAME a value of the point column");
      }
      points.push_back(*p);
    }
    if (all_points) {
      for (size_t p = 0; p < d.points.size(); ++p) points.push_back(p);
    }
    for (size_t p : points) {
      compared[p] = true;
      const size_t runs = d.points[p].run_ids.size();
      if (runs < first) {
        throw Error(where + ": point '" + d.points[p].label + "' has " + std::to_string(runs) +
                    " run(s) in " + what + "; " +
                    (decide_plan ? "--decide's first look needs " + std::to_string(first) +
                                       " (--seeds)"
                                 : "a verdict needs at least " +
                                       std::to_string(kMinRunsForVerdict)) +
                    " per point");
      }
    }
  }
  // The seeds of the study: the fewest runs of a compared point, so that
  // every judged look has its seeds at every point a claim compares.
  size_t seeds = SIZE_MAX;
  for (size_t p = 0; p < d.points.size(); ++p) {
    if (compared[p]) seeds = std::min(seeds, d.points[p].run_ids.size());
  }
  d.study["seeds"] = seeds;
  out.decided_by_data = decide_plan.has_value();
  out.plan = decide_plan ? *decide_plan : FixedSeedPlan(seeds);
  for (const Claim& c : out.claims) {
    out.findings.push_back(
        JudgeClaimSequential(c, ClaimStreamIndex(c), &d, point_names, out.plan));
  }
  return out;
}

nlohmann::ordered_json JudgeFindingsJson(const JudgeOutcome& o) {
  Json fj;
  fj["format"] = "qpole-findings/1";
  // The methods are stated by the rules themselves (VerdictRules), which
  // follow verdicts/findings.h wherever it changes.
  fj["bootstrap"] = {{"resamples", BootstrapOptions{}.resamples},
                     {"seed", kFindingsBootstrapSeed},
                     {"point_means", "computed here with this seed (a values file has no "
                                     "summary.json)"},
                     {"stream", "per claim: CRC-32C of its id << 16, plus look << 10"}};
  fj["rules"] = VerdictRules();
  fj["error_control"] = ReportErrorStatement(o.claims.size());
  fj["seeds"] = Json::array({{{"study", o.study.name},
                              {"seeds_chosen_by_data", o.decided_by_data},
                              {"rule", DescribePlan(o.plan)},
                              {"looks", o.plan.seeds},
                              {"levels", o.plan.levels}}});
  Json points = Json::array();
  for (const PointData& p : o.study.points) {
    points.push_back({{"point", p.label}, {"runs", p.run_ids.size()},
                      {"seeds", p.summary.at("seeds")}});
  }
  fj["values"] = {{"file", o.values.string()}, {"claims", o.claims_file.string()},
                  {"metrics", o.study.study.at("metrics")}, {"points", points}};
  Json claims = Json::array();
  for (size_t i = 0; i < o.claims.size(); ++i) claims.push_back(FindingJson(o.claims[i], o.findings[i]));
  fj["claims"] = claims;
  return fj;
}

std::string JudgeReportHtml(const JudgeOutcome& o) {
  auto esc = [](std::string_view s) { return HtmlEscape(s); };
  size_t counts[5] = {0, 0, 0, 0, 0};
  for (const Finding& f : o.findings) ++counts[static_cast<int>(f.verdict)];
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       "<title>qpole judge: " + esc(o.values.filename().string()) + "</title>\n<style>";
  h += ReportCss();
  h += "</style>\n</head>\n<body>\n";
  h += "<h1>The claims of <code>" + esc(o.claims_file.string()) + "</code> judged on <code>" +
       esc(o.values.string()) + "</code></h1>\n";
  h += "<p>qpole " + esc(QpoleVersion()) + ", <code>qpole judge</code>: the verdict rules of "
       "<code>qpole report</code> applied to " + std::to_string(o.study.runs_finished) +
       " run(s) at " + std::to_string(o.study.points.size()) + " point(s) given as numbers.</p>\n";
  h += "<h2 id=\"findings\">Findings</h2>\n";
  h += "<p>" + std::to_string(o.claims.size()) + " claims: " + std::to_string(counts[0]) +
       " hold, " + std::to_string(counts[1]) + " do not hold, " + std::to_string(counts[2]) +
       " no meaningful difference, " + std::to_string(counts[3]) + " inconclusive" +
       (counts[4] ? ", " + std::to_string(counts[4]) + " not measured" : std::string()) +
       ".</p>\n";
  h += "<p class=\"small\">" + esc(ReportErrorStatement(o.claims.size())) + "</p>\n";
  h += "<table class=\"findings\"><tr><th>#</th><th style=\"width:28%\">the claim</th>"
       "<th>figure</th><th style=\"width:38%\">what qpole measured (95% intervals)</th>"
       "<th style=\"width:24%\">verdict</th></tr>\n";
  h += FindingsTableRowsHtml(o.claims, o.findings);
  h += "</table>\n";
  h += "<h3>How the verdicts are decided</h3>\n<ul>\n";
  for (const std::string& r : VerdictRules()) h += "<li>" + esc(r) + "</li>\n";
  h += "<li>Seeds: " + esc(DescribePlan(o.plan)) + ".</li>\n";
  h += "<li>A values file has no summary.json: every interval, a point's mean included, is "
       "computed here with the findings' seed.</li>\n</ul>\n";
  h += "<h2 id=\"" + esc(StudyAnchor(o.study.name)) + "\">The runs</h2>\n";
  h += "<table><tr><th>point</th><th>runs</th><th>seeds</th></tr>\n";
  for (const PointData& p : o.study.points) {
    const Json& seeds = p.summary.at("seeds");
    std::string list;
    for (size_t k = 0; k < seeds.size(); ++k) {
      if (k == 8 && seeds.size() > 10) {
        list += ", ..., " + seeds.back().dump();
        break;
      }
      list += (k ? ", " : "") + seeds[k].dump();
    }
    h += "<tr><td>" + esc(p.label) + "</td><td class=\"num\">" +
         std::to_string(p.run_ids.size()) + "</td><td>" + esc(list) + "</td></tr>\n";
  }
  h += "</table>\n<p class=\"small\">The same verdicts, with every interval, are in "
       "<code>findings.json</code>.</p>\n</body>\n</html>\n";
  return h;
}

void WriteJudgeReport(const JudgeOutcome& outcome, const fs::path& dir) {
  EnsureWritableDirectory(dir);
  WriteFileAtomic(dir / "findings.json", JudgeFindingsJson(outcome).dump(2) + "\n");
  WriteFileAtomic(dir / "report.html", JudgeReportHtml(outcome));
}

}  // namespace qpole
