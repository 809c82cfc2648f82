// The report job: `qpole report`. The report of a study or reproduction
// directory (report/study_report.h) with the project's report config and
// claims unless others are given, each study aggregated first where runs
// have finished since its summary.
#ifndef QPOLE_JOBS_REPORT_JOB_H_
#define QPOLE_JOBS_REPORT_JOB_H_

#include <filesystem>

#include "report/study_report.h"

namespace qpole {

struct ReportRequest {
  std::filesystem::path dir;            // a study directory or a directory of them
  std::filesystem::path report_config;  // empty: the project's configs/report.toml
  std::filesystem::path claims;         // empty: the project's configs/claims.toml
  bool progress = true;                 // a line per study on stderr
};

// Throws Error as ProjectReportOptions and WriteReport do.
ReportResult Report(const ReportRequest& request);

// WriteReport(dir, options) after aggregating (studies/aggregate.h) each
// study directory of `dir` whose summary.json is stale (SummaryIsStale):
// what every job that ends in a report calls.
ReportResult AggregateAndReport(const std::filesystem::path& dir, const ReportOptions& options);

}  // namespace qpole

#endif  // QPOLE_JOBS_REPORT_JOB_H_
