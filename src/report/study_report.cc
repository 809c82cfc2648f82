#include "report/study_report.h"

#include <sys/utsname.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/error.h"
#include "core/format.h"
#include "core/io.h"
#include "studies/aggregate.h"
#include "run/progress.h"
#include "studies/project_paths.h"
#include "studies/study_data.h"
#include "studies/sweep.h"
#include "report/animation.h"
#include "report/findings_html.h"
#include "report/seed_setup.h"
#include "verdicts/decide_plan.h"
#include "report/study_figures.h"

#ifndef QPOLE_GIT_COMMIT
#define QPOLE_GIT_COMMIT "unknown"
#endif
#ifndef QPOLE_VERSION
#define QPOLE_VERSION "unknown"
#endif

namespace qpole {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

std::string Esc(std::string_view s) { return HtmlEscape(s); }

std::optional<Json> ReadJsonIfExists(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  try {
    return Json::parse(ReadFile(file));
  } catch (const Json::exception&) {
    return std::nullopt;
  }
}

std::optional<std::string> ReadTextIfExists(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  return ReadFile(file);
}



std::string Plural(size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

struct Machine {
  std::string uname, cpu;
  unsigned cores = 0;
};

Machine DescribeMachine() {
  Machine m;
  struct utsname u;
  if (uname(&u) == 0) {
    m.uname = std::string(u.sysname) + " " + u.nodename + " " + u.release + " " + u.version +
              " " + u.machine;
  }
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) {
        m.cpu = line.substr(colon + 1);
        m.cpu.erase(0, m.cpu.find_first_not_of(' '));
      }
      break;
    }
  }
  if (m.cpu.empty()) m.cpu = "unknown";
  m.cores = std::thread::hardware_concurrency();
  return m;
}

const char kCss[] = R"css(
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 0 auto;
       max-width: 1180px; padding: 0 24px 48px; color: #1f2328; line-height: 1.45; }
h1 { font-size: 1.7em; margin-top: 1.2em; }
h2 { border-bottom: 1px solid #d0d7de; padding-bottom: .2em; margin-top: 2.2em; }
h3 { margin-top: 1.4em; }
table { border-collapse: collapse; margin: .6em 0 1.2em; font-size: .92em; }
th, td { border: 1px solid #d0d7de; padding: 4px 8px; vertical-align: top; text-align: left; }
th { background: #f6f8fa; }
td.num { text-align: right; white-space: nowrap; font-variant-numeric: tabular-nums; }
.small { font-size: .85em; color: #57606a; }
.measured { margin: 0; padding-left: 1.1em; font-size: .88em; }
.verdict { display: inline-block; padding: 1px 8px; border-radius: 10px; font-weight: 600;
           white-space: nowrap; }
.holds { background: #dafbe1; color: #116329; border: 1px solid #4ac26b; }
.does-not-hold { background: #ffebe9; color: #a40e26; border: 1px solid #ff8182; }
.inconclusive { background: #fff8c5; color: #7d4e00; border: 1px solid #d4a72c; }
.no-difference { background: #ddf4ff; color: #0a3069; border: 1px solid #54aeff; }
.not-measured { background: #eaeef2; color: #57606a; border: 1px solid #afb8c1; }
figure { margin: 1em 0 1.6em; }
figure img { max-width: 100%; height: auto; border: 1px solid #eaeef2; }
figcaption { font-size: .9em; color: #57606a; }
.panels { display: flex; flex-wrap: wrap; gap: 8px; }
.panels figure { width: calc(33% - 8px); margin: 0; }
pre { background: #f6f8fa; padding: 8px 10px; overflow-x: auto; font-size: .82em;
      border-radius: 4px; }
code { font-size: .9em; }
details { margin: .4em 0; }
summary { cursor: pointer; }
.note { background: #fff8c5; padding: 6px 10px; border-radius: 4px; }
)css";

// Writes the render check into #render-check once every image has loaded:
// how many figures there are and how many decoded with a non-zero size (the
// browser test reads it back with --dump-dom).
const char kRenderCheck[] = R"js(
window.addEventListener('load', function () {
  var imgs = document.querySelectorAll('img.figure');
  var ok = 0;
  for (var i = 0; i < imgs.length; i++) {
    if (imgs[i].complete && imgs[i].naturalWidth > 0 && imgs[i].naturalHeight > 0) ok++;
  }
  var el = document.getElementById('render-check');
  el.setAttribute('data-figures', String(imgs.length));
  el.setAttribute('data-rendered', String(ok));
  el.textContent = ok + ' of ' + imgs.length + ' figures rendered.';
});
)js";


// "12.3 [10.1, 14.5]" from a summary.json metric entry, or "—".
std::string MeanCell(const Json& metrics, const std::string& metric, const char* stat,
                     const char* ci) {
  if (!metrics.is_object() || !metrics.contains(metric)) return "&mdash;";
  const Json& m = metrics.at(metric);
  if (!m.contains(stat) || !m.at(stat).is_number()) return "&mdash;";
  std::string s = FormatShort(m.at(stat).get<double>());
  if (m.contains(ci) && m.at(ci).is_array() && m.at(ci)[0].is_number()) {
    s += " <span class=\"small\">[" + FormatShort(m.at(ci)[0].get<double>()) + ", " +
         FormatShort(m.at(ci)[1].get<double>()) + "]</span>";
  }
  return s;
}

std::string ReachedCell(const Json& metrics, const std::string& metric) {
  if (!metrics.is_object() || !metrics.contains(metric)) return "&mdash;";
  const Json& m = metrics.at(metric);
  if (!m.contains("reached")) return "&mdash;";
  return std::to_string(m.at("reached").get<size_t>()) + "/" +
         std::to_string(m.at("n").get<size_t>());
}

std::string MedianCell(const Json& metrics, const std::string& metric) {
  if (!metrics.is_object() || !metrics.contains(metric)) return "&mdash;";
  const Json& m = metrics.at(metric);
  if (!m.contains("median")) return "&mdash;";
  if (!m.at("median").is_number()) return "not reached";
  return FormatShort(m.at("median").get<double>());
}

struct StudySection {
  StudyData data;
  const StudySpec* spec = nullptr;
  std::vector<std::string> labels;
  std::vector<DrawnFigure> figures;
  std::optional<Json> timing;  // the study's timing.json
  double run_seconds = 0;      // sum of the runs' wall times
  // How its claims are judged: decide.json's looks, else fixed seeds.
  LookPlan plan;
  bool decided_by_data = false;
};

std::string SweepCommand(const StudyData& d) {
  std::string cmd = "qpole sweep " + ShellQuote(d.study.value("file", "STUDY.toml")) +
                    " --out " + ShellQuote(d.dir.string()) + " --seeds " +
                    std::to_string(d.study.value("seeds", size_t{0}));
  if (d.study.value("quick", false)) cmd += " --quick";
  return cmd;
}

// Whether some figure of the page is one of the seed report's.
bool HasReportFigure(const std::vector<StudySection>& sections) {
  for (const StudySection& s : sections) {
    for (const DrawnFigure& f : s.figures) {
      if (!f.spec->report_label.empty()) return true;
    }
  }
  return false;
}

// The page's name of each drawn figure, per section: "Fig. 3a" from its
// spec's report_label, a per_point figure's panels "Fig. 3c.1", "Fig. 3c.2",
// ...; a figure beyond the report "Fig. Q1", "Fig. Q2", ... in page order,
// or "Fig. 1", "Fig. 2", ... on a page that has none of the report's.
std::vector<std::vector<std::string>> PageFigureLabels(const std::vector<StudySection>& sections) {
  const bool any_report = HasReportFigure(sections);
  size_t own = 0;
  std::vector<std::vector<std::string>> labels;
  for (const StudySection& s : sections) {
    std::vector<std::string>& l = labels.emplace_back();
    const FigureSpec* spec = nullptr;
    std::string base;
    size_t panel = 0;
    for (const DrawnFigure& f : s.figures) {
      if (f.spec != spec) {
        spec = f.spec;
        base = !spec->report_label.empty() ? spec->report_label
                                           : (any_report ? "Q" : "") + std::to_string(++own);
        panel = 0;
      }
      l.push_back("Fig. " + base + (f.panel ? "." + std::to_string(++panel) : ""));
    }
  }
  return labels;
}

// "fig-3c.1" for "Fig. 3c.1": the figure's id on the page.
std::string FigureId(const std::string& label) { return "fig-" + label.substr(label.find(' ') + 1); }

std::string FigureHtml(const DrawnFigure& f, const std::string& label, const fs::path& report_dir,
                       const fs::path& study_dir) {
  const std::string caption = Esc(label) + ". " + Esc(f.title);
  if (!f.drawn) {
    return "<p class=\"note\">" + caption + ": not drawn: " + Esc(f.note) + "</p>\n";
  }
  const std::string png = ReadFile(f.png);
  std::error_code ec;
  fs::path rel = fs::relative(study_dir / "figures", report_dir, ec);
  if (ec) rel = study_dir / "figures";
  const std::string base = (rel / f.basename).generic_string();
  return "<figure id=\"" + Esc(FigureId(label)) + "\"><img class=\"figure\" width=\"900\" height=\"560\" alt=\"" + Esc(f.title) +
         "\" src=\"data:image/png;base64," + Base64(png) + "\"><figcaption>" + caption +
         " <span class=\"small\">Data: <code>" + Esc(base) + ".csv</code>; also " +
         "<code>" + Esc(base) + ".svg</code>, redrawn by <code>" + Esc(base) +
         ".gp</code>.</span></figcaption></figure>\n";
}

// The study's window (output.window) as its runs' summaries record it:
// "100"; "50 or 100" when runs differ; "" when none says.
std::string StudyWindow(const StudyData& d) {
  std::set<int64_t> windows;
  for (const PointData& p : d.points) {
    for (const Json& r : p.run_summaries) {
      if (r.is_object() && r.contains("window") && r.at("window").is_number_integer()) {
        windows.insert(r.at("window").get<int64_t>());
      }
    }
  }
  std::string out;
  for (int64_t w : windows) out += (out.empty() ? "" : " or ") + std::to_string(w);
  return out;
}

// "100-episode " (to go before "average return"), or "" when no run
// records its window.
std::string WindowWords(const StudyData& d) {
  const std::string w = StudyWindow(d);
  return w.empty() ? "" : w + "-episode ";
}

std::string SummaryTable(const StudySection& s) {
  std::string h =
      "<table><tr><th>point</th><th>seeds</th><th>final " + WindowWords(s.data) +
      "average return: mean [95% CI]</th><th>IQM [95% CI]</th>"
      "<th>AUC (mean return over training) [95% CI]</th>"
      "<th>greedy evaluation return [95% CI]</th><th>reached 195</th><th>median episodes to "
      "195</th><th>reached 475</th></tr>\n";
  for (size_t p = 0; p < s.data.points.size(); ++p) {
    const PointData& pt = s.data.points[p];
    const Json& m = pt.summary.contains("metrics") ? pt.summary.at("metrics") : Json();
    h += "<tr><td>" + Esc(s.labels[p]) + "</td><td class=\"num\">" +
         std::to_string(pt.run_ids.size()) + "</td><td class=\"num\">" +
         MeanCell(m, "final_avg_return", "mean", "mean_ci") + "</td><td class=\"num\">" +
         MeanCell(m, "final_avg_return", "iqm", "iqm_ci") + "</td><td class=\"num\">" +
         MeanCell(m, "auc", "mean", "mean_ci") + "</td><td class=\"num\">" +
         MeanCell(m, "eval_mean", "mean", "mean_ci") + "</td><td class=\"num\">" +
         ReachedCell(m, "episodes_to_195") + "</td><td class=\"num\">" +
         MedianCell(m, "episodes_to_195") + "</td><td class=\"num\">" +
         ReachedCell(m, "episodes_to_475") + "</td></tr>\n";
  }
  h += "</table>\n";
  return h;
}

// Whether the report is the seed report's reproduction: a reproduction
// directory (its reproduce.json) whose studies came from the project's own
// configs/studies, as `qpole reproduce` runs them by default.
bool IsSeedReproduction(const std::optional<Json>& reproduce) {
  if (!reproduce || !reproduce->is_object() || !reproduce->contains("studies_dir") ||
      !reproduce->at("studies_dir").is_string()) {
    return false;
  }
  const fs::path recorded = reproduce->at("studies_dir").get<std::string>();
  // DefaultReproduceOptions records it relative when found in the current
  // directory, which a later `qpole report` may not share.
  if (recorded == fs::path("configs/studies")) return true;
  try {
    std::error_code ec;
    return fs::equivalent(recorded, ResolveProjectPath("configs/studies"), ec) && !ec;
  } catch (const Error&) {
    return false;  // no project studies directory here
  }
}

// The heading of a report of the user's own studies: "tabular_alpha:
// findings", or of several, "fast, slow: findings".
std::string UserReportHeading(const std::vector<std::string>& names) {
  std::string list;
  for (size_t i = 0; i < names.size() && i < 3; ++i) list += (i ? ", " : "") + names[i];
  if (names.size() > 3) list += " and " + std::to_string(names.size() - 3) + " more studies";
  return list + ": findings";
}

// The page from <!DOCTYPE> to the paragraphs on what was run, titled as the
// seed report's recheck when `seed`, else by the studies' names.
std::string PageTop(const std::vector<StudySection>& sections, size_t figures, bool seed,
                    const std::optional<Json>& reproduce,
                    const std::optional<Json>& reproduce_timing) {
  std::map<size_t, size_t> seed_counts;
  bool quick = false;
  for (const StudySection& s : sections) {
    for (const PointData& p : s.data.points) ++seed_counts[p.run_ids.size()];
    quick = quick || s.data.study.value("quick", false);
  }
  std::string seeds_text;
  for (const auto& [n, count] : seed_counts) {
    seeds_text += (seeds_text.empty() ? "" : ", ") + std::to_string(n);
  }

  std::vector<std::string> names;
  for (const StudySection& s : sections) names.push_back(s.data.name);
  const std::string heading =
      seed ? "Cart-Pole control using Q-learning: the findings, rechecked with many seeds"
           : UserReportHeading(names);
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       "<title>" +
       (seed ? std::string("qpole: reproduction of the CartPole Q-learning report")
             : "qpole: " + Esc(heading)) +
       "</title>\n<style>";
  h += kCss;
  h += "</style>\n<script>";
  h += kRenderCheck;
  h += "</script>\n</head>\n<body>\n";
  h += "<h1>" + Esc(heading) + "</h1>\n";
  h += std::string(seed ? "<p>Each experiment of the seed report (<i>AMS 691.04 project "
                          "report, Cart-Pole control using Q-Learning</i>) rerun"
                        : "<p>Run") +
       " by qpole " + Esc(QpoleVersion()) + " with " +
       Esc(seeds_text) + " seed(s) per configuration" +
       (quick ? " <b>in quick mode (shortened budgets, few seeds: a smoke test, not a "
                "result)</b>"
              : std::string()) +
       ". " + Plural(sections.size(), "study", "studies") + ", " +
       Plural(figures, "figure", "figures") + ". <span id=\"render-check\" class=\"small\"></span></p>\n";
  if (seed) {
    h += "<p>Where qpole departs from the report (the seeds, the episode cap, greedy "
         "evaluations, the target networks of Fig. 9, ...), each departure and its reason "
         "is listed in one table: <i>Where qpole departs from the report</i> in qpole's "
         "docs/reproduction.md.</p>\n";
  }
  if (reproduce && reproduce->contains("command")) {
    h += "<p>Produced by <code>" + Esc(reproduce->at("command").get<std::string>()) + "</code>";
    if (reproduce_timing) {
      h += " in " + FormatDuration(reproduce_timing->value("wall_seconds", 0.0)) + " (wall time)";
    }
    h += ".</p>\n";
  }
  return h;
}

}  // namespace

std::string_view ReportCss() { return kCss; }

std::string QpoleVersion() {
  return std::string(QPOLE_VERSION) + " (git " + QPOLE_GIT_COMMIT + ")";
}

std::string Base64(std::string_view data) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((data.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < data.size(); i += 3) {
    const uint32_t v = (static_cast<uint8_t>(data[i]) << 16) |
                       (static_cast<uint8_t>(data[i + 1]) << 8) | static_cast<uint8_t>(data[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i + 1 == data.size()) {
    const uint32_t v = static_cast<uint8_t>(data[i]) << 16;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == data.size()) {
    const uint32_t v = (static_cast<uint8_t>(data[i]) << 16) | (static_cast<uint8_t>(data[i + 1]) << 8);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

ReportOptions ProjectReportOptions(const std::string& report_config, const std::string& claims) {
  ReportOptions o;
  o.report_config = report_config.empty() ? ResolveProjectPath("configs/report.toml")
                                          : fs::path(report_config);
  o.claims = claims.empty() ? ResolveProjectPath("configs/claims.toml") : fs::path(claims);
  return o;
}

namespace {

// Loads every study directory and checks the claims against each, before
// anything is drawn.
std::vector<StudySection> LoadSections(const std::vector<fs::path>& dirs,
                                       const std::vector<Claim>& claims) {
  std::vector<StudySection> sections;
  for (const fs::path& d : dirs) {
    if (SummaryIsStale(d)) {
      throw Error("'" + (d / "summary.json").string() +
                  "' is missing or does not cover the runs finished now: aggregate the "
                  "study before its report ('qpole report' does)");
    }
    StudySection s;
    s.data = LoadStudyData(d);
    CheckClaimsFitStudy(claims, s.data);
    sections.push_back(std::move(s));
  }
  return sections;
}

// A section's spec (`defaults` holds the made-up ones: REQUIRES: reserved
// for every section, so that the pointers stay), labels, figures (figures/
// redrawn from scratch), timings and plan of looks.
void PrepareSection(StudySection& s, const ReportConfig& config, std::vector<StudySpec>& defaults,
                    const ReportOptions& options, ReportResult& result) {
  const fs::path& d = s.data.dir;
  if (options.progress) std::fprintf(stderr, "report: %s\n", d.string().c_str());
  s.spec = config.Find(s.data.name);
  if (!s.spec) {
    defaults.push_back(DefaultStudySpec(s.data.name));
    s.spec = &defaults.back();
  }
  s.labels = PointLabels(*s.spec, s.data);
  // figures/ is the report's own: redrawn from scratch so that no figure of
  // an older report.toml lingers.
  std::error_code ec;
  fs::remove_all(d / "figures", ec);
  s.figures = DrawStudyFigures(s.data, *s.spec, s.labels, d / "figures", options.figure);
  for (const DrawnFigure& f : s.figures) result.figures += f.drawn ? 1 : 0;
  s.timing = ReadJsonIfExists(d / "timing.json");
  if (std::optional<LookPlan> plan = ReadDecidePlan(d)) {
    s.plan = *plan;
    s.decided_by_data = true;
  } else {
    s.plan = FixedSeedPlan(StudySeeds(s.data));
  }
  for (const PointData& p : s.data.points) {
    for (const std::string& run : p.run_ids) {
      if (auto t = ReadJsonIfExists(d / "runs" / run / "timing.json")) {
        s.run_seconds += t->value("wall_seconds", 0.0);
      }
    }
  }
}

// Every claim judged on its study's section (not measured without one);
// their findings.json entries go to `findings_json`, their verdicts to
// `result`.
std::vector<Finding> JudgeSections(const std::vector<Claim>& claims,
                                   const std::vector<StudySection>& sections, Json& findings_json,
                                   ReportResult& result) {
  std::vector<Finding> findings;
  for (size_t i = 0; i < claims.size(); ++i) {
    const Claim& c = claims[i];
    const StudySection* s = nullptr;
    for (const StudySection& sec : sections) {
      if (sec.data.name == c.study) s = &sec;
    }
    Finding f = s ? JudgeClaimSequential(c, ClaimStreamIndex(c), &s->data, s->labels, s->plan)
                  : JudgeClaim(c, ClaimStreamIndex(c), nullptr, {});
    findings_json.push_back(FindingJson(c, f));
    result.verdicts.push_back(
        {c.id, c.text, f.verdict, f.verdict == Verdict::kNotMeasured ? size_t{0} : f.seeds});
    findings.push_back(std::move(f));
  }
  return findings;
}

// findings.json: the error control, the bootstrap, each study's looks and
// every claim's finding.
Json FindingsFile(const std::vector<Claim>& claims, const std::vector<StudySection>& sections,
                  Json findings_json) {
  Json fj;
  fj["format"] = "qpole-findings/1";
  // The seed and resamples of every interval computed here (comparisons,
  // ratios, and a point's mean when its summary has none); a point's mean
  // interval otherwise comes from its study's summary.json, whose
  // "bootstrap" names that seed.
  fj["error_control"] = ReportErrorStatement(claims.size());
  fj["bootstrap"] = {{"method", "P(X > Y): Brunner-Munzel t interval with a variance floor; "
                                "means and ratios: studentized (bootstrap-t) intervals"},
                     {"resamples", BootstrapOptions{}.resamples},
                     {"confidence", BootstrapOptions{}.confidence},
                     {"seed", kFindingsBootstrapSeed},
                     {"point_means", "from each study's summary.json (its bootstrap seed)"},
                     {"best_worst", "Holm-Bonferroni over the k - 1 comparisons, family-wise "
                                    "alpha = " + FormatShort(kFamilyAlpha) +
                                    "; each comparison's confidence is stated"},
                     {"stream", "per claim: CRC-32C of its id << 16, plus look << 10"}};
  Json rules = Json::array();
  for (const StudySection& sec : sections) {
    rules.push_back({{"study", sec.data.name},
                     {"seeds_chosen_by_data", sec.decided_by_data},
                     {"rule", DescribePlan(sec.plan)},
                     {"looks", sec.plan.seeds},
                     {"levels", sec.plan.levels}});
  }
  fj["seeds"] = rules;
  fj["claims"] = std::move(findings_json);
  return fj;
}

// The findings table, its counts and how the verdicts are decided.
std::string FindingsHtml(const std::vector<Claim>& claims, const std::vector<Finding>& findings,
                         const std::vector<StudySection>& sections, bool seed,
                         const ReportOptions& options) {
  std::string h;
  h += "<h2 id=\"findings\">Findings</h2>\n";
  bool any_decided_by_data = false;
  for (const StudySection& sec : sections) any_decided_by_data |= sec.decided_by_data;
  size_t counts[5] = {0, 0, 0, 0, 0};
  for (const Finding& f : findings) ++counts[static_cast<int>(f.verdict)];
  if (claims.empty()) {
    h += "<p>No claim of " +
         (seed ? std::string("the seed report")
               : "<code>" + Esc(options.claims.string()) + "</code>") +
         " concerns this study.</p>\n";
  } else {
    h += "<p>" + std::to_string(claims.size()) + " claims: " + std::to_string(counts[0]) +
         " hold, " + std::to_string(counts[1]) + " do not hold, " + std::to_string(counts[2]) +
         " no meaningful difference, " + std::to_string(counts[3]) +
         (any_decided_by_data ? " inconclusive at the seed cap"
                              : " inconclusive at this number of seeds") +
         (counts[4] ? ", " + std::to_string(counts[4]) + " not measured" : std::string()) +
         ".</p>\n";
    h += "<p class=\"small\">Seeds: " +
         Esc(any_decided_by_data ? "chosen by the data (--decide); each verdict below says how "
                                   "many seeds per point it took and at which look."
                                 : "fixed (each study ran the seeds it was given; rerun with "
                                   "--decide to let the data choose them).") +
         "</p>\n";
    h += "<p class=\"small\">" + Esc(ReportErrorStatement(claims.size())) + "</p>\n";
    h += "<table class=\"findings\"><tr><th>#</th><th style=\"width:28%\">claim</th>"
         "<th>source</th><th style=\"width:38%\">what qpole measured (95% intervals unless stated)"
         "</th><th style=\"width:24%\">verdict</th></tr>\n";
    h += FindingsTableRowsHtml(claims, findings, seed ? "beyond the report" : "&mdash;");
    h += "</table>\n";
  }
  h += "<h3>How the verdicts are decided</h3>\n<ul>\n";
  for (const std::string& r : VerdictRules()) h += "<li>" + Esc(r) + "</li>\n";
  {
    std::set<std::string> plans;
    for (const StudySection& sec : sections) plans.insert(DescribePlan(sec.plan));
    for (const std::string& p : plans) h += "<li>Seeds: " + Esc(p) + ".</li>\n";
  }
  h += "</ul>\n<p class=\"small\">The same verdicts, with every interval, are in "
       "<code>findings.json</code>.</p>\n";

  return h;
}

// One study's section: description, figures (named `labels`,
// PageFigureLabels), the best run's animation, the summary, and how it was
// produced.
std::string StudySectionHtml(const StudySection& s, const std::vector<std::string>& labels,
                             const fs::path& dir) {
  std::string h;
  const StudyData& d = s.data;
  h += "<h2 id=\"" + Esc(StudyAnchor(d.name)) + "\">" +
       Esc(s.spec->title.empty() ? d.name : s.spec->title) + "</h2>\n";
  h += "<p>" + Esc(d.description) + "</p>\n";
  if (!s.spec->note.empty()) h += "<p class=\"note\">" + Esc(s.spec->note) + "</p>\n";
  for (const std::string& c : StatisticCaveats(d)) h += "<p class=\"note\">" + Esc(c) + "</p>\n";
  h += "<p class=\"small\">Study <code>" + Esc(d.name) +
       "</code>: " + std::to_string(d.points.size()) + " point(s), " +
       std::to_string(d.runs_finished) + " of " + std::to_string(d.runs_planned) +
       " runs finished. Curves: the rolling " + WindowWords(d) +
       "average return, mean over seeds, "
       "with a pointwise 95% Student-t band clamped to the returns an episode can have; "
       "error bars: 95% stratified bootstrap interval of the mean over seeds.</p>\n";
  if (d.runs_finished < d.runs_planned) {
    h += "<p class=\"note\">Only " + std::to_string(d.runs_finished) + " of " +
         std::to_string(d.runs_planned) + " runs have finished; the numbers below cover "
         "those.</p>\n";
  }
  bool in_panels = false;
  for (size_t i = 0; i < s.figures.size(); ++i) {
    const DrawnFigure& f = s.figures[i];
    if (f.panel && !in_panels) {
      h += "<div class=\"panels\">\n";
      in_panels = true;
    } else if (!f.panel && in_panels) {
      h += "</div>\n";
      in_panels = false;
    }
    h += FigureHtml(f, labels[i], dir, d.dir);
  }
  if (in_panels) h += "</div>\n";
  h += BestRunAnimationHtml(d, "animation-" + d.name);
  h += "<h3>Summary over seeds</h3>\n" + SummaryTable(s);
  h += "<h3>How it was produced</h3>\n<pre>" + Esc(SweepCommand(d)) + "</pre>\n";
  const std::string file = d.study.value("file", "");
  if (auto text = ReadTextIfExists(file)) {
    h += "<details><summary>study file <code>" + Esc(file) + "</code></summary><pre>" +
         Esc(*text) + "</pre></details>\n";
  }
  const std::string base = d.study.value("base", "");
  if (auto text = ReadTextIfExists(base)) {
    h += "<details><summary>base config <code>" + Esc(base) + "</code></summary><pre>" +
         Esc(*text) + "</pre></details>\n";
  }
  const Json& points = d.study.at("points");
  for (size_t p = 0; p < points.size(); ++p) {
    h += "<details><summary>resolved config of " + Esc(s.labels[p]) + " (" +
         Esc(points[p].at("id").get<std::string>()) + "; run.seed differs per run)</summary><pre>" +
         Esc(points[p].at("config").get<std::string>()) + "</pre></details>\n";
  }
  return h;
}

// The machine, the version and the timings (the only part that differs
// between runs).
std::string ThisRunHtml(const std::vector<StudySection>& sections,
                        const std::optional<Json>& reproduce_timing) {
  std::string h;
  const Machine m = DescribeMachine();
  h += "<h2 id=\"run\">This run</h2>\n<table>\n";
  h += "<tr><th>qpole</th><td>" + Esc(QpoleVersion()) + "</td></tr>\n";
  h += "<tr><th>machine</th><td><code>" + Esc(m.uname) + "</code></td></tr>\n";
  h += "<tr><th>CPU</th><td>" + Esc(m.cpu) + ", " + std::to_string(m.cores) +
       " hardware threads</td></tr>\n";
  if (reproduce_timing) {
    h += "<tr><th>reproduction wall time</th><td>" +
         FormatDuration(reproduce_timing->value("wall_seconds", 0.0)) + " (" +
         std::to_string(reproduce_timing->value("jobs", 0)) +
         " jobs requested; 0 = all cores)</td></tr>\n";
  }
  h += "</table>\n<table><tr><th>study</th><th>runs</th><th>wall time of the last sweep</th>"
       "<th>sum of run wall times</th></tr>\n";
  for (const StudySection& s : sections) {
    h += "<tr><td>" + Esc(s.data.name) + "</td><td class=\"num\">" +
         std::to_string(s.data.runs_finished) + "</td><td class=\"num\">" +
         (s.timing ? FormatDuration(s.timing->value("wall_seconds", 0.0)) +
                         " (" + std::to_string(s.timing->value("runs_trained", 0)) + " trained)"
                   : std::string("&mdash;")) +
         "</td><td class=\"num\">" + FormatDuration(s.run_seconds) + "</td></tr>\n";
  }
  h += "</table>\n<p class=\"small\">Wall times make this page differ between runs; "
       "summary.json, summary.csv, findings.json and the figures' CSV files do not.</p>\n";
  return h;
}

}  // namespace

ReportResult WriteReport(const fs::path& dir, const ReportOptions& options) {
  QPOLE_CHECK(!options.report_config.empty());
  QPOLE_CHECK(!options.claims.empty());
  const ReportConfig config = LoadReportConfig(options.report_config);
  std::vector<Claim> claims = LoadClaims(options.claims);
  std::vector<std::string> order;
  for (const StudySpec& s : config.studies) order.push_back(s.name);
  const std::vector<fs::path> dirs = FindStudyDirectories(dir, order);

  // 1. Load every study and check the claims against it, then draw.
  std::vector<StudySection> sections = LoadSections(dirs, claims);
  std::vector<StudySpec> defaults;
  defaults.reserve(sections.size());
  ReportResult result;
  for (StudySection& s : sections) PrepareSection(s, config, defaults, options, result);
  result.studies = sections.size();
  // The report of one study directory judges only that study's claims.
  if (IsStudyDirectory(dir)) {
    std::erase_if(claims, [&](const Claim& c) { return c.study != sections[0].data.name; });
  }

  // 2. Judge the claims: findings.json.
  Json findings_json = Json::array();
  const std::vector<Finding> findings = JudgeSections(claims, sections, findings_json, result);
  result.findings = dir / "findings.json";
  WriteFileAtomic(result.findings,
                  FindingsFile(claims, sections, std::move(findings_json)).dump(2) + "\n");

  // 3. The page: its top, the findings, the studies, this run.
  const std::optional<Json> reproduce = ReadJsonIfExists(dir / "reproduce.json");
  // A reproduction's own timing.json (a study directory's is its sweep's).
  const std::optional<Json> reproduce_timing =
      reproduce ? ReadJsonIfExists(dir / "timing.json") : std::nullopt;
  const bool seed = IsSeedReproduction(reproduce);
  std::string h = PageTop(sections, result.figures, seed, reproduce, reproduce_timing);
  h += FindingsHtml(claims, findings, sections, seed, options);
  h += "<h2>Studies</h2>\n<ul>\n";
  for (const StudySection& s : sections) {
    h += "<li><a href=\"#" + Esc(StudyAnchor(s.data.name)) + "\">" +
         Esc(s.spec->title.empty() ? s.data.name : s.spec->title) + "</a> <span class=\"small\">(" +
         Esc(s.data.name) + ")</span></li>\n";
  }
  h += "</ul>\n";
  const std::vector<std::vector<std::string>> labels = PageFigureLabels(sections);
  if (HasReportFigure(sections)) {
    h += "<p>Figures are numbered as the seed report's: where several of qpole's figures show "
         "one of the report's, letters tell them apart (Fig. 3a, 3b, ...; the panels of one "
         "figure 3c.1, 3c.2, ...), and qpole's figures beyond the report are Fig. Q1, Q2, "
         "Q3 and so on.</p>\n";
  }
  if (seed) h += SeedSetupHtml();
  for (size_t i = 0; i < sections.size(); ++i) h += StudySectionHtml(sections[i], labels[i], dir);
  h += ThisRunHtml(sections, reproduce_timing);
  h += "</body>\n</html>\n";

  result.html = dir / "report.html";
  WriteFileAtomic(result.html, h);
  return result;
}

}  // namespace qpole
