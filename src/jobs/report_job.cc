#include "jobs/report_job.h"

#include "studies/aggregate.h"
#include "studies/study_data.h"

namespace qpole {

ReportResult AggregateAndReport(const std::filesystem::path& dir, const ReportOptions& options) {
  for (const std::filesystem::path& d : FindStudyDirectories(dir)) {
    if (SummaryIsStale(d)) AggregateStudy(d);
  }
  return WriteReport(dir, options);
}

ReportResult Report(const ReportRequest& r) {
  ReportOptions o = ProjectReportOptions(r.report_config.string(), r.claims.string());
  o.progress = r.progress;
  return AggregateAndReport(r.dir, o);
}

}  // namespace qpole
