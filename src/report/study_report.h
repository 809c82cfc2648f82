// The report of a study directory or of a reproduction directory
// (jobs/reproduce.h): one self-contained HTML file.
//
// `dir` is either a study directory (holds study.json) or a directory whose
// immediate subdirectories are study directories, each with a current
// summary.json (studies/aggregate.h: the jobs aggregate first, through
// jobs/report_job.h's AggregateAndReport). For each study the report
//   * draws its figures (configs/report.toml; report/study_figures.h) into
//     <study dir>/figures/ (emptied first: the directory is the report's),
// then judges every claim (configs/claims.toml; verdicts/findings.h; for a
// single study directory only the claims about that study) and writes
//   dir/findings.json  per claim: id, text, figure, study, metric, kind,
//                      verdict, reason, measured lines, comparisons (the
//                      probability of improvement with its interval) and the
//                      ratio interval; deterministic
//   dir/report.html    the title: the seed report's recheck only when `dir`
//                      is a reproduction of the project's configs/studies
//                      (qpole reproduce); else its studies' names
//                      ("tabular_alpha: findings"). Then the findings table
//                      (each claim with its source), the verdict rules, a section per study
//                      (description, figures inline as base64 PNG, summary
//                      table, the command and configs that produced it), and
//                      the machine, qpole version (git commit) and wall
//                      times. Not deterministic (it shows timings).
// Both are written atomically (findings.json's entries and the table's rows:
// report/findings_html.h). report.html loads nothing from outside
// itself: no network, no other file.
#ifndef QPOLE_REPORT_STUDY_REPORT_H_
#define QPOLE_REPORT_STUDY_REPORT_H_

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "plot/figure.h"
#include "report/html.h"
#include "verdicts/claims.h"
#include "verdicts/findings.h"

namespace qpole {

struct ReportOptions {
  std::filesystem::path report_config;  // configs/report.toml; REQUIRES: non-empty
  std::filesystem::path claims;         // configs/claims.toml; REQUIRES: non-empty
  FigureOptions figure;                 // gnuplot and figure size
  bool progress = false;                // a line per study on stderr
};

// ReportOptions for the project's own report: `report_config` and `claims`
// as given, or, when empty, configs/report.toml and configs/claims.toml
// resolved by ResolveProjectPath (studies/project_paths.h). Throws Error when
// a default file is found in neither place. Used by `qpole report`,
// `qpole reproduce` and Python's qpole.reproduce().
ReportOptions ProjectReportOptions(const std::string& report_config, const std::string& claims);

struct ReportResult {
  std::filesystem::path html;
  std::filesystem::path findings;  // findings.json
  size_t studies = 0;
  size_t figures = 0;              // figures drawn (panels counted one by one)
  struct Verdict {
    std::string claim_id;
    std::string text;
    qpole::Verdict verdict;
    size_t seeds = 0;  // seeds per point the verdict took (0: not measured)
  };
  std::vector<Verdict> verdicts;   // in claims file order
};

// Writes the report of `dir` (see the file comment). Throws Error for a
// directory without studies, an unreadable or malformed file (study,
// summary, report config, claims), a claim that does not fit its study
// (CheckClaimsFitStudy; before any figure is drawn or file written), a
// study whose summary.json is missing or stale (SummaryIsStale; also
// before anything is written), a gnuplot failure, or a write error.
ReportResult WriteReport(const std::filesystem::path& dir, const ReportOptions& options);

// The qpole version shown in reports: "0.1.0 (git abc1234)", the commit
// taken at configure time ("unknown" outside a git checkout).
std::string QpoleVersion();

// Standard base64 (RFC 4648, with padding).
std::string Base64(std::string_view data);

// The page's style sheet (the contents of its <style> element), which
// `qpole judge`'s page reuses (report/judge_values.h).
std::string_view ReportCss();

}  // namespace qpole

#endif  // QPOLE_REPORT_STUDY_REPORT_H_
