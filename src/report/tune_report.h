// The tuning's report page: report.html and figures/ of a tuning directory
// (tuning/tune.h), the trial table and the objective against each
// searched key, one series per rung.
#ifndef QPOLE_REPORT_TUNE_REPORT_H_
#define QPOLE_REPORT_TUNE_REPORT_H_

#include <filesystem>

#include "tuning/tune.h"

namespace qpole {

// Writes dir/report.html (atomically) and dir/figures/ (gnuplot) for the
// finished tuning `r` of `space`. Throws Error for a gnuplot failure or a
// write error.
void WriteTuneReport(const TuneSpace& space, const TuneResult& r,
                     const std::filesystem::path& dir);

}  // namespace qpole

#endif  // QPOLE_REPORT_TUNE_REPORT_H_
