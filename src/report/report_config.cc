#include "report/report_config.h"

#include <set>
#include <toml++/toml.h>

#include "config/toml_doc.h"
#include "core/error.h"
#include "studies/aggregate.h"

namespace qpole {
namespace fs = std::filesystem;

const StudySpec* ReportConfig::Find(const std::string& name) const {
  for (const StudySpec& s : studies) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

namespace {

// "a", "b", ..., "z", "aa", "ab", ...: the letters of the n-th figure (from
// 0) that shares a number, as spreadsheet columns are named.
std::string FigureLetters(size_t n) {
  std::string s;
  for (++n; n > 0; n = (n - 1) / 26) s.insert(s.begin(), static_cast<char>('a' + (n - 1) % 26));
  return s;
}

}  // namespace

ReportConfig LoadReportConfig(const fs::path& file) {
  const TomlDoc doc = TomlDoc::Load(file, "report config");
  const TomlTable root = doc.Root();
  root.AllowKeys({"study"});
  ReportConfig config;
  for (const TomlTable& t : root.GetTableArray("study")) {
    t.AllowKeys({"name", "title", "label", "note", "names", "figure"});
    StudySpec s;
    s.name = t.RequireString("name");
    s.note = t.GetString("note").value_or("");
    if (s.name.empty()) t.Fail("name", "the name is empty", "a study's name");
    if (config.Find(s.name)) {
      t.Fail("name", "study \"" + s.name + "\" is listed twice", "each study once");
    }
    s.title = t.GetString("title").value_or("");
    s.label = t.GetString("label").value_or("");
    if (const auto names = t.GetTable("names")) {
      for (const auto& [key, node] : names->Entries()) {
        const TomlTable values = *names->GetTable(key);
        for (const auto& [value, name] : values.Entries()) {
          s.names[key][value] = *values.GetString(value);
        }
      }
    }
    for (const TomlTable& ft : t.GetTableArray("figure")) {
      ft.AllowKeys({"kind", "number", "title", "x_label", "y_label", "metric", "axis", "log_x",
                    "per_point", "minmax", "gap", "x", "thresholds", "only"});
      FigureSpec f;
      const std::string kind =
          ft.RequireString("kind", {"curves", "metric", "targets", "q_vs_return", "eval_curves"});
      if (kind == "curves") {
        f.kind = FigureKind::kCurves;
      } else if (kind == "metric") {
        f.kind = FigureKind::kMetric;
      } else if (kind == "targets") {
        f.kind = FigureKind::kTargets;
      } else if (kind == "q_vs_return") {
        f.kind = FigureKind::kQVsReturn;
      } else {
        f.kind = FigureKind::kEvalCurves;
      }
      f.number = ft.GetString("number").value_or("");
      f.title = ft.GetString("title").value_or(s.name);
      f.x_label = ft.GetString("x_label").value_or(
          f.kind == FigureKind::kTargets ? std::string(kTargetsXLabel) : "episode");
      f.y_label = ft.GetString("y_label").value_or("return (steps)");
      f.metric = ft.GetString("metric").value_or(f.metric);
      if (f.kind == FigureKind::kMetric && IsCensoredMetric(f.metric)) {
        ft.Fail("metric", "'" + f.metric + "' is censored (a run may never reach it)",
                "a plain metric for a metric figure");
      }
      f.axis = ft.GetString("axis").value_or("");
      f.log_x = ft.GetBool("log_x").value_or(false);
      f.per_point = ft.GetBool("per_point").value_or(false);
      f.minmax = ft.GetBool("minmax").value_or(false);
      f.gap = ft.GetBool("gap").value_or(false);
      f.x = ft.GetString("x", {"episode", "env_steps"}).value_or("episode");
      if (auto th = ft.GetDoubleList("thresholds")) f.thresholds = *th;
      if (auto only = ft.GetStringList("only")) f.only = *only;
      s.figures.push_back(std::move(f));
    }
    config.studies.push_back(std::move(s));
  }
  // Letters for the figures that share one of the report's numbers.
  std::map<std::string, size_t> count;
  for (const StudySpec& s : config.studies) {
    for (const FigureSpec& f : s.figures) ++count[f.number];
  }
  std::map<std::string, size_t> seen;
  for (StudySpec& s : config.studies) {
    for (FigureSpec& f : s.figures) {
      if (f.number.empty()) continue;
      f.report_label = f.number;
      if (count[f.number] > 1) f.report_label += FigureLetters(seen[f.number]++);
    }
  }
  return config;
}

StudySpec DefaultStudySpec(const std::string& name) {
  StudySpec s;
  s.name = name;
  FigureSpec f;
  f.kind = FigureKind::kCurves;
  f.title = name + ": learning curves (mean over seeds, 95% band)";
  f.x_label = "episode";
  f.y_label = "100-episode average return (steps)";
  s.figures.push_back(f);
  return s;
}

}  // namespace qpole
