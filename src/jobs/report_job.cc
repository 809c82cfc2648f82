#include "jobs/report_job.h"

namespace qpole {

ReportResult Report(const ReportRequest& r) {
  ReportOptions o = ProjectReportOptions(r.report_config.string(), r.claims.string());
  o.progress = r.progress;
  return WriteReport(r.dir, o);
}

}  // namespace qpole
